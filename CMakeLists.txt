cmake_minimum_required(VERSION 3.22)

project(saltus VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
endif()

option(BUILD_SHARED_LIBS "Build libsaltus as a shared library (default: static)" OFF)
option(SALTUS_BUILD_TESTS "Build the tests" ON)
option(SALTUS_BUILD_EXAMPLES "Build the examples" ON)
option(SALTUS_BUILD_BENCHMARKS "Build the benchmarks (needs bench/CMakeLists.txt)" OFF)
option(SALTUS_WERROR "Treat compiler warnings as errors" OFF)
option(SALTUS_SANITIZE "Build everything with AddressSanitizer + UBSan" OFF)
option(SALTUS_FUZZ "Build the libFuzzer target fuzz/scenario_fuzzer (clang only)" OFF)
option(SALTUS_NATIVE "Compile for this machine's CPU (-march=native), here and in every consumer" OFF)
option(SALTUS_RUNTIME_DISPATCH
       "Compile the integration's hot paths also for x86-64-v3, chosen at run time (GCC, x86-64 Linux)"
       ON)
set(SALTUS_BODY_COUNTS "2;3;4;5;6;7;8;9;10;11;12" CACHE STRING
    "Body counts the library compiles the jump for: a ;-list of 2 to 12 that holds 4 (default: all)")

# SALTUS_BODY_COUNTS, checked: SALTUS_COMPILED_BODY_COUNTS, integers from 2 to 12 (kMaxBodies),
# sorted, without repeats (src/ makes a jump_run_<N>.cpp of each). 4 is required: the paper's
# body, the model of Scenario{} and of every preset scenario but the arms'.
set(SALTUS_COMPILED_BODY_COUNTS)
foreach(n IN LISTS SALTUS_BODY_COUNTS)
  if(NOT n MATCHES "^[0-9]+$" OR n LESS 2 OR n GREATER 12)
    message(FATAL_ERROR "SALTUS_BODY_COUNTS=\"${SALTUS_BODY_COUNTS}\": \"${n}\" is not a body "
                        "count (an integer from 2 to 12)")
  endif()
  math(EXPR n "${n}")  # 04 -> 4
  list(APPEND SALTUS_COMPILED_BODY_COUNTS ${n})
endforeach()
list(REMOVE_DUPLICATES SALTUS_COMPILED_BODY_COUNTS)
list(SORT SALTUS_COMPILED_BODY_COUNTS COMPARE NATURAL)
if(NOT 4 IN_LIST SALTUS_COMPILED_BODY_COUNTS)
  message(FATAL_ERROR "SALTUS_BODY_COUNTS=\"${SALTUS_BODY_COUNTS}\" must hold 4, the paper's "
                      "body (the model of the default scenario)")
endif()
message(STATUS "saltus: body counts = ${SALTUS_COMPILED_BODY_COUNTS}")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---------------------------------------------------------------------------
# Dependencies
# ---------------------------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(yaml-cpp REQUIRED)

# Debian's yaml-cpp 0.7 exports the plain target `yaml-cpp`; newer upstream
# releases export `yaml-cpp::yaml-cpp`. Use whichever exists.
if(TARGET yaml-cpp::yaml-cpp)
  set(SALTUS_YAML_TARGET yaml-cpp::yaml-cpp)
elseif(TARGET yaml-cpp)
  set(SALTUS_YAML_TARGET yaml-cpp)
else()
  message(FATAL_ERROR "find_package(yaml-cpp) succeeded but defined neither "
                      "yaml-cpp::yaml-cpp nor yaml-cpp")
endif()
message(STATUS "saltus: yaml-cpp target = ${SALTUS_YAML_TARGET}")

# ---------------------------------------------------------------------------
# Global sanitizer flags (apply to everything built in this tree)
# ---------------------------------------------------------------------------
if(SALTUS_SANITIZE)
  set(_saltus_san_flags -fsanitize=address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=all)
  add_compile_options(${_saltus_san_flags})
  add_link_options(${_saltus_san_flags})
endif()

# ---------------------------------------------------------------------------
# Warnings (build-tree only; never installed or exported)
# ---------------------------------------------------------------------------
add_library(saltus_warnings INTERFACE)
target_compile_options(saltus_warnings INTERFACE -Wall -Wextra -Wpedantic
                                                 $<$<BOOL:${SALTUS_WERROR}>:-Werror>)
# GCC 12 reports false -Wuninitialized and -Wmaybe-uninitialized inside its own AVX-512
# intrinsics when they are inlined into Eigen 3.4's packet reductions (_mm256_undefined_pd),
# which -march=native enables on CPUs with AVX-512. The portable build keeps both warnings.
if(SALTUS_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(saltus_warnings INTERFACE -Wno-uninitialized -Wno-maybe-uninitialized)
endif()

# ---------------------------------------------------------------------------
# saltus_core: header-only dynamics (include/saltus/**)
# ---------------------------------------------------------------------------
add_library(saltus_core INTERFACE)
add_library(saltus::core ALIAS saltus_core)
set_target_properties(saltus_core PROPERTIES EXPORT_NAME core)
target_include_directories(saltus_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(saltus_core INTERFACE Eigen3::Eigen)
target_compile_features(saltus_core INTERFACE cxx_std_20)
# Eigen's fixed-size types change alignment with the instruction set, so a library built for the
# machine's CPU passes the flag on to whatever links it (the installed package included).
if(SALTUS_NATIVE)
  target_compile_options(saltus_core INTERFACE -march=native)
endif()

# Generated version header
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/saltus/version.hpp @ONLY)

# ---------------------------------------------------------------------------
# Compiled library + CLI
# ---------------------------------------------------------------------------
add_subdirectory(src)

# ---------------------------------------------------------------------------
# Examples / tests / benchmarks
# ---------------------------------------------------------------------------
if(SALTUS_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(SALTUS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SALTUS_FUZZ)
  add_subdirectory(fuzz)
endif()
add_subdirectory(crosscheck)  # optional Simbody cross-check; skips itself without Simbody

if(SALTUS_BUILD_BENCHMARKS AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
elseif(SALTUS_BUILD_BENCHMARKS)
  message(WARNING "SALTUS_BUILD_BENCHMARKS=ON but bench/CMakeLists.txt does not exist")
endif()

# ---------------------------------------------------------------------------
# Install + package config
# ---------------------------------------------------------------------------
# Two export sets, so that a consumer of the header-only core needs Eigen alone
# (cmake/saltusConfig.cmake.in): saltusCoreTargets (saltus::core) and saltusTargets
# (saltus::saltus). Install components: `library` (headers, library, package files) and `cli`.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/saltus
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT library
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.ipp")
install(FILES ${PROJECT_BINARY_DIR}/include/saltus/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/saltus
        COMPONENT library)

install(TARGETS saltus_core EXPORT saltusCoreTargets COMPONENT library)
install(TARGETS saltus
        EXPORT saltusTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT library
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT library
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT library)
# A shared libsaltus: the installed command finds it relative to itself.
get_target_property(SALTUS_LIBRARY_TYPE saltus TYPE)
if(SALTUS_LIBRARY_TYPE STREQUAL "SHARED_LIBRARY")
  file(RELATIVE_PATH _saltus_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  set_target_properties(saltus_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${_saltus_bin_to_lib}")
endif()
install(TARGETS saltus_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)

set(SALTUS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/saltus)
install(EXPORT saltusCoreTargets
        NAMESPACE saltus::
        DESTINATION ${SALTUS_INSTALL_CMAKEDIR}
        COMPONENT library)
install(EXPORT saltusTargets
        NAMESPACE saltus::
        DESTINATION ${SALTUS_INSTALL_CMAKEDIR}
        COMPONENT library)

configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/saltusConfig.cmake.in
  ${PROJECT_BINARY_DIR}/saltusConfig.cmake
  INSTALL_DESTINATION ${SALTUS_INSTALL_CMAKEDIR})
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/saltusConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/saltusConfig.cmake
              ${PROJECT_BINARY_DIR}/saltusConfigVersion.cmake
        DESTINATION ${SALTUS_INSTALL_CMAKEDIR}
        COMPONENT library)
