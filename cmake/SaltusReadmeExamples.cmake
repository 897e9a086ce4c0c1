# saltus_readme_examples(README <file> COMPARE <target> [LABELS <label>...])
#
# Every ```cpp block of <file> becomes an executable readme_example_<k> (k = 1, 2, ... in the
# order of the blocks), built with the project's warnings, and a ctest test of the same name that
# runs it through <target> (tests/readme/compare_output.cpp) against the plain ``` block right
# after it, its printed output. A block that includes a header of the compiled library
# (saltus/jump/, saltus/io/) links saltus::saltus; any other, saltus::core alone, as the README
# says the header-only core needs nothing else. The blocks are read when CMake configures, and
# editing the file configures again. The examples join their labels' tests_<label> targets
# (cmake/SaltusTesting.cmake).
include_guard(GLOBAL)
include(${CMAKE_CURRENT_LIST_DIR}/SaltusTesting.cmake)

# Sets <out> to the text of variable <var> up to the next closing fence line and removes both
# from <var>; <what> names the block for the error when there is no closing fence.
function(_saltus_readme_take_block var out readme what)
  string(FIND "${${var}}" "```\n" stop)
  if(stop EQUAL -1)
    message(FATAL_ERROR "${readme}: ${what} is not closed")
  endif()
  string(SUBSTRING "${${var}}" 0 ${stop} block)
  math(EXPR stop "${stop} + 4")
  string(SUBSTRING "${${var}}" ${stop} -1 rest)
  set(${out} "${block}" PARENT_SCOPE)
  set(${var} "${rest}" PARENT_SCOPE)
endfunction()

function(saltus_readme_examples)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "README;COMPARE" "LABELS")
  if(ARG_UNPARSED_ARGUMENTS OR NOT ARG_README OR NOT ARG_COMPARE)
    message(FATAL_ERROR "saltus_readme_examples(README <file> COMPARE <target> [LABELS ...])")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ARG_README})
  file(READ ${ARG_README} text)
  set(fence "```")
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/readme)
  set(count 0)
  while(TRUE)
    string(FIND "${text}" "${fence}cpp\n" start)
    if(start EQUAL -1)
      break()
    endif()
    math(EXPR start "${start} + 7")
    string(SUBSTRING "${text}" ${start} -1 text)
    _saltus_readme_take_block(text code ${ARG_README} "a ${fence}cpp block")
    # The expected output: the next block, which must follow with only blank lines between.
    string(REGEX MATCH "^\n*${fence}\n" open "${text}")
    if(NOT open)
      message(FATAL_ERROR "${ARG_README}: a ${fence}cpp block is not followed by its output")
    endif()
    string(LENGTH "${open}" skip)
    string(SUBSTRING "${text}" ${skip} -1 text)
    _saltus_readme_take_block(text expected ${ARG_README} "an output block")

    math(EXPR count "${count} + 1")
    set(name readme_example_${count})
    file(CONFIGURE OUTPUT ${dir}/${name}.cpp CONTENT "${code}" @ONLY)
    file(CONFIGURE OUTPUT ${dir}/${name}.expected CONTENT "${expected}" @ONLY)
    add_executable(${name} ${dir}/${name}.cpp)
    if(code MATCHES "#include <saltus/(jump|io)/")
      target_link_libraries(${name} PRIVATE saltus::saltus)
    else()
      target_link_libraries(${name} PRIVATE saltus::core)
    endif()
    target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:saltus_warnings>)
    add_test(NAME ${name} COMMAND ${ARG_COMPARE} ${dir}/${name}.expected $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES TIMEOUT 120)
    if(ARG_LABELS)
      set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
      saltus_label_targets(${ARG_LABELS} TARGETS ${name})
    endif()
  endwhile()
  if(count EQUAL 0)
    message(FATAL_ERROR "${ARG_README}: no ${fence}cpp block")
  endif()
endfunction()
