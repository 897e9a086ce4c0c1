find_package(GTest REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/SaltusTesting.cmake)

# --- infrastructure tests ---------------------------------------------------

saltus_add_test(NAME version_test SOURCES version_test.cpp LABELS unit)
target_compile_definitions(version_test PRIVATE
  SALTUS_EXPECTED_VERSION="${PROJECT_VERSION}")

# Install the (already built) tree into a prefix inside the build dir and build a downstream
# project against it with find_package(saltus). Runs `cmake --install`, so the whole tree must
# be built first (`cmake --build build` before `ctest`).
set(SALTUS_CONSUMER_PREFIX ${PROJECT_BINARY_DIR}/consumer-test/prefix)
set(SALTUS_CONSUMER_BUILD ${PROJECT_BINARY_DIR}/consumer-test/build)
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DSALTUS_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DSALTUS_PREFIX=${SALTUS_CONSUMER_PREFIX}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BINARY_DIR=${SALTUS_CONSUMER_BUILD}
    -DEXPECTED_VERSION=${PROJECT_VERSION}
    -DBUILD_TYPE=$<CONFIG>
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DSALTUS_SANITIZE=${SALTUS_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600
  RESOURCE_LOCK saltus_install_prefix)

# --- core tests ---------------------------------------------------------------
# One saltus_add_test() per test executable (sources in tests/core/, helpers in test_util.hpp).
saltus_add_test(NAME attitude_test SOURCES core/attitude_test.cpp LABELS invariants)
saltus_add_test(NAME kinematics_test SOURCES core/kinematics_test.cpp LABELS invariants)

# --- end core tests -----------------------------------------------------------

# --- jump tests ---------------------------------------------------------------
saltus_add_test(NAME jump_regression_test SOURCES jump/jump_regression_test.cpp LABELS regression)
saltus_add_test(NAME jump_invariants_test SOURCES jump/jump_invariants_test.cpp LABELS invariants)
saltus_add_test(NAME jump_events_test SOURCES jump/jump_events_test.cpp LABELS regression)
saltus_add_test(NAME cli_test SOURCES cli/cli_test.cpp LABELS cli)
target_compile_definitions(cli_test PRIVATE SALTUS_CLI="$<TARGET_FILE:saltus_cli>"
  SALTUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_test saltus_cli)
# --- end jump tests -----------------------------------------------------------

# --- io tests -----------------------------------------------------------------
saltus_add_test(NAME scenario_yaml_test SOURCES io/scenario_yaml_test.cpp LABELS unit)
target_compile_definitions(scenario_yaml_test PRIVATE
  SALTUS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
# --- end io tests -------------------------------------------------------------

# --- output tests -------------------------------------------------------------

saltus_add_test(NAME output_test SOURCES io/output_test.cpp LABELS unit)

# --- plot tests ---------------------------------------------------------------
saltus_add_test(NAME plot_test SOURCES io/plot_test.cpp LABELS unit)
