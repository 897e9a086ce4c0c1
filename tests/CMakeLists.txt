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
# Add dynamics tests here, one saltus_add_test() per test executable, e.g.
#   saltus_add_test(NAME kinematics_test SOURCES kinematics_test.cpp LABELS core)
#   saltus_add_test(NAME jump_test SOURCES jump_test.cpp LABELS core slow TIMEOUT 900)

# --- end core tests -----------------------------------------------------------
