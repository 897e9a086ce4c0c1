# saltus_add_test(NAME <name> SOURCES <src>... [LABELS <label>...] [TIMEOUT <seconds>]
#                 [NO_SANITIZERS] [NO_PCH])
#
# Builds one GoogleTest executable <name> (linked to GTest::gtest_main, saltus::saltus and the
# warning flags) and registers it as a single ctest test called <name>. TIMEOUT defaults to 300 s.
# NO_SANITIZERS: not part of a SALTUS_SANITIZE build. For the header-only core's heaviest suites
# (typed over body counts, or through automatic differentiation), whose instrumented builds take
# the longest; the jump tests run the same code under the sanitizers.
# The tests share one precompiled header (GoogleTest, Eigen and saltus/core.hpp, which every test
# would otherwise parse for seconds). NO_PCH compiles without it: a test of no saltus header (the
# command's, the version's, whose names the library's would shadow), or one whose sources define
# macros those headers read before including them (EIGEN_RUNTIME_NO_MALLOC).
#
# saltus_label_targets(<label>... TARGETS <target>...)
#
# Adds the targets to `tests_<label>`, one build target per label that builds what its tests
# run (`cmake --build build --target tests_unit`, then `ctest -L unit`). saltus_add_test adds
# its executable to its labels' targets; a test added otherwise adds its targets itself.
include_guard(GLOBAL)

function(saltus_label_targets)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "" "TARGETS")
  foreach(label IN LISTS ARG_UNPARSED_ARGUMENTS)
    if(NOT TARGET tests_${label})
      add_custom_target(tests_${label})
    endif()
    if(ARG_TARGETS)
      add_dependencies(tests_${label} ${ARG_TARGETS})
    endif()
  endforeach()
endfunction()

# The precompiled header the tests reuse, on a target of their compile flags.
function(_saltus_test_pch)
  if(TARGET saltus_test_pch)
    return()
  endif()
  set(source ${PROJECT_BINARY_DIR}/saltus_test_pch.cpp)
  if(NOT EXISTS ${source})
    file(WRITE ${source} "// The tests' precompiled header's own translation unit.\n")
  endif()
  add_executable(saltus_test_pch EXCLUDE_FROM_ALL ${source})
  target_link_libraries(saltus_test_pch PRIVATE GTest::gtest_main saltus::saltus
                                                $<BUILD_INTERFACE:saltus_warnings>)
  target_precompile_headers(saltus_test_pch PRIVATE <gtest/gtest.h> <Eigen/Dense>
                            <saltus/core.hpp>)
endfunction()

function(saltus_add_test)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "NO_SANITIZERS;NO_PCH" "NAME;TIMEOUT" "SOURCES;LABELS")
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "saltus_add_test: unknown arguments: ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT ARG_NAME)
    message(FATAL_ERROR "saltus_add_test: NAME is required")
  endif()
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "saltus_add_test(${ARG_NAME}): SOURCES is required")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(ARG_NO_SANITIZERS AND SALTUS_SANITIZE)
    return()
  endif()

  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE GTest::gtest_main saltus::saltus
                                            $<BUILD_INTERFACE:saltus_warnings>)
  if(NOT ARG_NO_PCH)
    _saltus_test_pch()
    target_precompile_headers(${ARG_NAME} REUSE_FROM saltus_test_pch)
  endif()
  add_test(NAME ${ARG_NAME} COMMAND ${ARG_NAME})
  set_tests_properties(${ARG_NAME} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    set_tests_properties(${ARG_NAME} PROPERTIES LABELS "${ARG_LABELS}")
    saltus_label_targets(${ARG_LABELS} TARGETS ${ARG_NAME})
  endif()
endfunction()
