# Driver for the `install_consumer` and `install_consumer_shared` ctest tests. Run with cmake -P:
#   -DSALTUS_BUILD_DIR=<saltus tree>        -DSALTUS_PREFIX=<install prefix>
#   -DCONSUMER_SOURCE_DIR=<tests/consumer>  -DCONSUMER_BINARY_DIR=<scratch build dir>
#   -DEXPECTED_VERSION=<x.y.z>  [-DBUILD_TYPE=<cfg>] [-DCXX_COMPILER=<path>] [-DSALTUS_SANITIZE=ON]
#   [-DLIBRARY_TYPE=<STATIC_LIBRARY|SHARED_LIBRARY, of the built tree>]
#   [-DSHARED_FROM=<saltus source dir> -DGENERATOR=<gen>
#    -DSALTUS_WERROR=... -DSALTUS_NATIVE=... -DSALTUS_RUNTIME_DISPATCH=...
#    -DSALTUS_BODY_COUNTS=... (for its build)]
# Without SHARED_FROM it installs the already-built SALTUS_BUILD_DIR, then builds and runs the
# consumer against saltus::saltus and, with SUNDIALS and yaml-cpp hidden from it, a consumer of
# saltus::core alone. With SHARED_FROM it first configures and builds the library alone, shared,
# into SALTUS_BUILD_DIR, and runs the saltus::saltus consumer against it without yaml-cpp.
cmake_minimum_required(VERSION 3.22)

foreach(var SALTUS_BUILD_DIR SALTUS_PREFIX CONSUMER_SOURCE_DIR CONSUMER_BINARY_DIR
            EXPECTED_VERSION)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()

function(run_step what)
  execute_process(COMMAND ${ARGN}
                  RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_consumer: ${what} failed (exit ${rc})\n"
                        "command: ${ARGN}\n--- stdout ---\n${out}\n--- stderr ---\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# Configures the consumer in a fresh directory against the prefix only (extra arguments: more
# configure options), builds it, runs its app and checks that it reports the expected version.
function(build_and_run_consumer what)
  set(dir "${CONSUMER_BINARY_DIR}/${what}")
  file(REMOVE_RECURSE "${dir}")
  set(configure_args -S "${CONSUMER_SOURCE_DIR}" -B "${dir}" "-DCMAKE_PREFIX_PATH=${SALTUS_PREFIX}"
                     "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}" ${ARGN})
  if(CXX_COMPILER)
    list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
  endif()
  if(SALTUS_SANITIZE)
    # The library was compiled with sanitizers, so the consumer must link their runtimes.
    set(san "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all")
    list(APPEND configure_args "-DCMAKE_CXX_FLAGS=${san}" "-DCMAKE_EXE_LINKER_FLAGS=${san}")
  endif()
  run_step("${what} consumer configure" "${CMAKE_COMMAND}" ${configure_args})
  run_step("${what} consumer build" "${CMAKE_COMMAND}" --build "${dir}" --config "${BUILD_TYPE}")
  set(app "${dir}/app")
  if(NOT EXISTS "${app}")
    set(app "${dir}/${BUILD_TYPE}/app")
  endif()
  if(NOT EXISTS "${app}")
    message(FATAL_ERROR "install_consumer: ${what} consumer executable not found in ${dir}")
  endif()
  run_step("running the ${what} consumer app" "${app}")
  string(FIND "${step_output}" "${EXPECTED_VERSION}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "install_consumer: ${what} app output does not contain version "
                        "'${EXPECTED_VERSION}':\n${step_output}")
  endif()
  message(STATUS "install_consumer: ${what} OK -- ${step_output}")
endfunction()

# 1. With SHARED_FROM: the library alone, shared, in a fresh tree.
if(SHARED_FROM)
  include(ProcessorCount)
  ProcessorCount(jobs)
  file(REMOVE_RECURSE "${SALTUS_BUILD_DIR}")
  # Without optimisation: this checks the package (a shared library, installed and found), not
  # the code's speed, and -O0 builds it in about half the time.
  string(TOUPPER "${BUILD_TYPE}" config)
  set(args -S "${SHARED_FROM}" -B "${SALTUS_BUILD_DIR}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
           "-DCMAKE_CXX_FLAGS_${config}=-O0 -DNDEBUG"
           -DBUILD_SHARED_LIBS=ON -DSALTUS_BUILD_TESTS=OFF -DSALTUS_BUILD_EXAMPLES=OFF)
  foreach(option SALTUS_WERROR SALTUS_NATIVE SALTUS_RUNTIME_DISPATCH SALTUS_BODY_COUNTS)
    if(DEFINED ${option})
      list(APPEND args "-D${option}=${${option}}")
    endif()
  endforeach()
  if(GENERATOR)
    list(APPEND args -G "${GENERATOR}")
  endif()
  if(CXX_COMPILER)
    list(APPEND args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
  endif()
  run_step("shared library configure" "${CMAKE_COMMAND}" ${args})
  run_step("shared library build" "${CMAKE_COMMAND}" --build "${SALTUS_BUILD_DIR}"
           --config "${BUILD_TYPE}" --target saltus --parallel ${jobs})
endif()

# 2. Install into a fresh prefix (the shared tree: the library alone, the command is not built).
file(REMOVE_RECURSE "${SALTUS_PREFIX}")
set(install_args --install "${SALTUS_BUILD_DIR}" --prefix "${SALTUS_PREFIX}" --config "${BUILD_TYPE}")
if(SHARED_FROM)
  list(APPEND install_args --component library)
endif()
run_step("cmake --install" "${CMAKE_COMMAND}" ${install_args})

# 3. The exported link interfaces name only what a consumer links: no empty $<LINK_ONLY:>.
file(GLOB exports "${SALTUS_PREFIX}/lib*/cmake/saltus/*Targets*.cmake")
if(NOT exports)
  message(FATAL_ERROR "install_consumer: no export files in ${SALTUS_PREFIX}")
endif()
foreach(f IN LISTS exports)
  file(READ "${f}" text)
  string(FIND "${text}" "$<LINK_ONLY:>" pos)
  if(NOT pos EQUAL -1)
    message(FATAL_ERROR "install_consumer: ${f} holds an empty $<LINK_ONLY:>")
  endif()
endforeach()

# 4. The consumers.
if(SHARED_FROM)
  # A shared libsaltus links yaml-cpp itself: its consumers need not find it.
  build_and_run_consumer(shared -DEXPECT_LIBRARY_TYPE=SHARED_LIBRARY
                         -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON)
else()
  build_and_run_consumer(full -DEXPECT_LIBRARY_TYPE=${LIBRARY_TYPE})
  # saltus::core needs Eigen alone: SUNDIALS and yaml-cpp cannot be found.
  build_and_run_consumer(core -DCORE_ONLY=ON -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON
                         -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON)
endif()
