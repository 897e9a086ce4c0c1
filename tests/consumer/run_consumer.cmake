# Driver for the `install_consumer` ctest test. Run with cmake -P and:
#   -DSALTUS_BUILD_DIR=<built saltus tree>   -DSALTUS_PREFIX=<install prefix>
#   -DCONSUMER_SOURCE_DIR=<tests/consumer>   -DCONSUMER_BINARY_DIR=<scratch build dir>
#   -DEXPECTED_VERSION=<x.y.z>  [-DBUILD_TYPE=<cfg>] [-DCXX_COMPILER=<path>] [-DSALTUS_SANITIZE=ON]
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

# 1. Install the already-built tree into a fresh prefix.
file(REMOVE_RECURSE "${SALTUS_PREFIX}")
run_step("cmake --install"
  "${CMAKE_COMMAND}" --install "${SALTUS_BUILD_DIR}" --prefix "${SALTUS_PREFIX}"
  --config "${BUILD_TYPE}")

# 2. Configure the consumer in a fresh directory against that prefix only.
file(REMOVE_RECURSE "${CONSUMER_BINARY_DIR}")
set(configure_args
  -S "${CONSUMER_SOURCE_DIR}" -B "${CONSUMER_BINARY_DIR}"
  "-DCMAKE_PREFIX_PATH=${SALTUS_PREFIX}"
  "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
if(CXX_COMPILER)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
if(SALTUS_SANITIZE)
  # libsaltus.a was compiled with sanitizers, so the consumer must link their runtimes.
  set(san "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all")
  list(APPEND configure_args "-DCMAKE_CXX_FLAGS=${san}" "-DCMAKE_EXE_LINKER_FLAGS=${san}")
endif()
run_step("consumer configure" "${CMAKE_COMMAND}" ${configure_args})

# 3. Build it.
run_step("consumer build"
  "${CMAKE_COMMAND}" --build "${CONSUMER_BINARY_DIR}" --config "${BUILD_TYPE}")

# 4. Run the app and check it reports the expected version.
set(app "${CONSUMER_BINARY_DIR}/app")
if(NOT EXISTS "${app}")
  set(app "${CONSUMER_BINARY_DIR}/${BUILD_TYPE}/app")
endif()
if(NOT EXISTS "${app}")
  message(FATAL_ERROR "install_consumer: consumer executable not found in ${CONSUMER_BINARY_DIR}")
endif()
run_step("running consumer app" "${app}")
string(FIND "${step_output}" "${EXPECTED_VERSION}" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "install_consumer: app output does not contain version "
                      "'${EXPECTED_VERSION}':\n${step_output}")
endif()
message(STATUS "install_consumer: OK -- ${step_output}")
