find_package(GTest REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/SaltusTesting.cmake)

# --- infrastructure tests ---------------------------------------------------

saltus_add_test(NAME version_test SOURCES version_test.cpp LABELS unit NO_PCH)
target_compile_definitions(version_test PRIVATE
  SALTUS_EXPECTED_VERSION="${PROJECT_VERSION}")

# Install the (already built) tree into a prefix inside the build dir and build downstream
# projects against it with find_package(saltus): one on saltus::saltus, one on saltus::core alone
# with SUNDIALS and yaml-cpp hidden (tests/consumer/run_consumer.cmake). Runs `cmake --install`,
# so the whole tree must be built first (`cmake --build build` before `ctest`).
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
    -DLIBRARY_TYPE=$<TARGET_PROPERTY:saltus,TYPE>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600
  RESOURCE_LOCK saltus_install_prefix)
# The library alone (no tests, examples or command) built shared in a tree of its own from these
# sources, installed, and a consumer built and run against it. Plain flags: no sanitizers, no
# runtime dispatch (the install_consumer test above links the dispatching build) and no
# optimisation. Only the
# paper's body count: the consumer runs no other (tests/consumer/main.cpp).
add_test(NAME install_consumer_shared
  COMMAND ${CMAKE_COMMAND}
    -DSHARED_FROM=${PROJECT_SOURCE_DIR}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DSALTUS_WERROR=${SALTUS_WERROR}
    -DSALTUS_NATIVE=${SALTUS_NATIVE}
    -DSALTUS_RUNTIME_DISPATCH=OFF
    -DSALTUS_BODY_COUNTS=4
    -DSALTUS_BUILD_DIR=${PROJECT_BINARY_DIR}/consumer-test-shared/saltus
    -DSALTUS_PREFIX=${PROJECT_BINARY_DIR}/consumer-test-shared/prefix
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BINARY_DIR=${PROJECT_BINARY_DIR}/consumer-test-shared/build
    -DEXPECTED_VERSION=${PROJECT_VERSION}
    -DBUILD_TYPE=$<CONFIG>
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(install_consumer_shared PROPERTIES LABELS install TIMEOUT 900)

# --- core tests ---------------------------------------------------------------
# One saltus_add_test() per test executable (sources in tests/core/, helpers in test_util.hpp).
# Physics invariants carry the label `invariants` (ctest -L invariants). NO_SANITIZERS: built
# and run in the release build only (cmake/SaltusTesting.cmake).
saltus_add_test(NAME attitude_test SOURCES core/attitude_test.cpp LABELS invariants)
saltus_add_test(NAME kinematics_test SOURCES core/kinematics_test.cpp LABELS invariants)
saltus_add_test(NAME mass_matrix_test SOURCES core/mass_matrix_test.cpp LABELS invariants)
saltus_add_test(NAME contact_dynamics_test SOURCES core/contact_dynamics_test.cpp
                LABELS invariants)
saltus_add_test(NAME energy_contact_test SOURCES core/energy_contact_test.cpp LABELS invariants)
saltus_add_test(NAME flight_test SOURCES core/flight_test.cpp LABELS invariants)
saltus_add_test(NAME impulse_test SOURCES core/impulse_test.cpp LABELS invariants)
saltus_add_test(NAME chain_test SOURCES core/chain_test.cpp LABELS invariants NO_SANITIZERS)
saltus_add_test(NAME rigid_contact_test SOURCES core/rigid_contact_test.cpp
                LABELS invariants NO_SANITIZERS)
saltus_add_test(NAME contact_impact_test SOURCES core/contact_impact_test.cpp
                LABELS invariants NO_SANITIZERS)
saltus_add_test(NAME compliant_ground_test SOURCES core/compliant_ground_test.cpp LABELS invariants)
saltus_add_test(NAME tree_test SOURCES core/tree_test.cpp LABELS invariants NO_SANITIZERS)
saltus_add_test(NAME autodiff_test SOURCES core/autodiff_test.cpp LABELS invariants NO_SANITIZERS)
saltus_add_test(NAME allocation_test SOURCES core/allocation_test.cpp
                LABELS invariants NO_SANITIZERS NO_PCH)
saltus_add_test(NAME model_test SOURCES core/model_test.cpp LABELS unit)
saltus_add_test(NAME compiled_test SOURCES core/compiled_test.cpp LABELS unit)
saltus_add_test(NAME musculotendon_test SOURCES core/musculotendon_test.cpp LABELS unit)

# --- end core tests -----------------------------------------------------------

saltus_add_test(NAME controller_test SOURCES control/controller_test.cpp LABELS unit)
saltus_add_test(NAME joint_limits_test SOURCES control/joint_limits_test.cpp LABELS unit)
saltus_add_test(NAME muscles_test SOURCES control/muscles_test.cpp LABELS unit)
saltus_add_test(NAME joint_muscles_test SOURCES control/joint_muscles_test.cpp LABELS unit)
saltus_add_test(NAME jacobian_test SOURCES control/jacobian_test.cpp
                LABELS invariants NO_SANITIZERS)
saltus_add_test(NAME tree_controller_test SOURCES control/tree_controller_test.cpp
                LABELS invariants NO_SANITIZERS)

# --- jump tests ---------------------------------------------------------------
saltus_add_test(NAME jump_regression_test SOURCES jump/jump_regression_test.cpp LABELS regression)
saltus_add_test(NAME jump_invariants_test SOURCES jump/jump_invariants_test.cpp
                jump/muscle_jump_test.cpp LABELS invariants)
saltus_add_test(NAME jump_events_test SOURCES jump/jump_events_test.cpp LABELS regression)
saltus_add_test(NAME ground_test SOURCES jump/ground_test.cpp LABELS invariants)
saltus_add_test(NAME landing_test SOURCES jump/landing_test.cpp LABELS invariants)
saltus_add_test(NAME user_controller_test SOURCES jump/user_controller_test.cpp
                LABELS invariants NO_SANITIZERS)
saltus_add_test(NAME compliant_test SOURCES jump/compliant_test.cpp LABELS invariants
                NO_SANITIZERS)
saltus_add_test(NAME tree_jump_test SOURCES jump/tree_jump_test.cpp LABELS invariants)
saltus_add_test(NAME summary_test SOURCES jump/summary_test.cpp LABELS regression)
saltus_add_test(NAME analysis_test SOURCES jump/analysis_test.cpp LABELS unit)
saltus_add_test(NAME simulate_options_test SOURCES jump/simulate_options_test.cpp
                LABELS regression)
saltus_add_test(NAME cvode_adapters_test SOURCES jump/cvode_adapters_test.cpp LABELS unit)
# The body counts the library compiles, against the checked list (SALTUS_BODY_COUNTS_CSV,
# "4,6,8"; cli_test has it too).
list(JOIN SALTUS_COMPILED_BODY_COUNTS "," _saltus_counts_csv)
saltus_add_test(NAME body_counts_test SOURCES jump/body_counts_test.cpp LABELS unit)
target_compile_definitions(body_counts_test PRIVATE
  SALTUS_BODY_COUNTS_CSV="${_saltus_counts_csv}")
saltus_add_test(NAME cli_test SOURCES cli/cli_test.cpp LABELS cli NO_PCH)
target_compile_definitions(cli_test PRIVATE SALTUS_CLI="$<TARGET_FILE:saltus_cli>"
  SALTUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SALTUS_BODY_COUNTS_CSV="${_saltus_counts_csv}")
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

# --- robustness tests ---------------------------------------------------------
saltus_add_test(NAME mutation_test SOURCES robust/mutation_test.cpp LABELS fuzz TIMEOUT 240)
target_compile_definitions(mutation_test PRIVATE
  SALTUS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  SALTUS_CLI="$<TARGET_FILE:saltus_cli>")
add_dependencies(mutation_test saltus_cli)
if(SALTUS_SANITIZE)
  # The instrumented build runs about ten times slower: 150 of the 4000 mutations keep the
  # sanitizer run of scripts/test.sh short.
  set_tests_properties(mutation_test PROPERTIES ENVIRONMENT SALTUS_MUTATION_COUNT=150)
endif()
saltus_add_test(NAME determinism_test SOURCES robust/determinism_test.cpp LABELS invariants)
saltus_add_test(NAME drift_test SOURCES robust/drift_test.cpp LABELS invariants)
saltus_add_test(NAME preconditions_test SOURCES robust/preconditions_test.cpp LABELS unit)
target_compile_definitions(drift_test PRIVATE SALTUS_SWAY_RATE=0.2)

# valgrind and the sanitizers do not mix: no memcheck test in a SALTUS_SANITIZE build. Nor in a
# SALTUS_NATIVE one: -march=native may emit AVX-512, which valgrind does not decode (SIGILL).
find_program(SALTUS_VALGRIND valgrind)
if(SALTUS_VALGRIND AND NOT SALTUS_SANITIZE AND NOT SALTUS_NATIVE)
  add_test(NAME memcheck_cli_run
    COMMAND ${SALTUS_VALGRIND} --error-exitcode=1 --leak-check=full
            --errors-for-leak-kinds=definite
            $<TARGET_FILE:saltus_cli> run ${PROJECT_SOURCE_DIR}/scenarios/paper-impulse.yaml
            --out ${PROJECT_BINARY_DIR}/memcheck-out)
  set_tests_properties(memcheck_cli_run PROPERTIES LABELS memcheck TIMEOUT 600)
  saltus_label_targets(memcheck TARGETS saltus_cli)
endif()
# A scenario file starting with ',' once made yaml-cpp 0.7 hand back the same document forever
# (jbeder/yaml-cpp#1040): `saltus check` must end, with an error.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/leading-comma.yaml ",model")
add_test(NAME parser_leading_comma_terminates
  COMMAND timeout 10 $<TARGET_FILE:saltus_cli> check ${CMAKE_CURRENT_BINARY_DIR}/leading-comma.yaml)
set_tests_properties(parser_leading_comma_terminates PROPERTIES LABELS fuzz
  PASS_REGULAR_EXPRESSION ": error: ")
saltus_label_targets(fuzz TARGETS saltus_cli)
# --- end robustness tests -----------------------------------------------------

# --- sweep tests ---
saltus_add_test(NAME sampling_test SOURCES sweep/sampling_test.cpp LABELS unit)
saltus_add_test(NAME sweep_test SOURCES sweep/sweep_test.cpp LABELS unit)
target_compile_definitions(sweep_test PRIVATE SALTUS_CLI="$<TARGET_FILE:saltus_cli>"
  SALTUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(sweep_test saltus_cli)

# --- README examples ------------------------------------------------------------
# The README's C++ examples, compiled as they are printed and run against the output printed
# after each (cmake/SaltusReadmeExamples.cmake).
add_executable(compare_output readme/compare_output.cpp)
target_link_libraries(compare_output PRIVATE $<BUILD_INTERFACE:saltus_warnings>)
include(${PROJECT_SOURCE_DIR}/cmake/SaltusReadmeExamples.cmake)
saltus_readme_examples(README ${PROJECT_SOURCE_DIR}/README.md COMPARE $<TARGET_FILE:compare_output>
                       LABELS unit)
saltus_label_targets(unit TARGETS compare_output)

# --- formatting ---------------------------------------------------------------
# The sources follow .clang-format: a file that clang-format would change fails this test.
find_program(SALTUS_CLANG_FORMAT clang-format)
if(SALTUS_CLANG_FORMAT)
  file(GLOB_RECURSE SALTUS_FORMATTED_SOURCES CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/include/*.hpp ${PROJECT_SOURCE_DIR}/src/*.cpp
    ${PROJECT_SOURCE_DIR}/src/*.hpp ${PROJECT_SOURCE_DIR}/tests/*.cpp
    ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/examples/*.cpp
    ${PROJECT_SOURCE_DIR}/bench/*.cpp ${PROJECT_SOURCE_DIR}/crosscheck/*.cpp
    ${PROJECT_SOURCE_DIR}/crosscheck/*.hpp ${PROJECT_SOURCE_DIR}/fuzz/*.cpp)
  add_test(NAME clang_format_check
    COMMAND ${SALTUS_CLANG_FORMAT} --dry-run --Werror ${SALTUS_FORMATTED_SOURCES})
  set_tests_properties(clang_format_check PROPERTIES LABELS unit)
endif()

# scenarios/pulse-joint-limits.yaml, as the README gives it: a squat jump within joint limits.
add_test(NAME pulse_joint_limits_scenario
  COMMAND saltus_cli run ${PROJECT_SOURCE_DIR}/scenarios/pulse-joint-limits.yaml
          --out ${PROJECT_BINARY_DIR}/pulse-joint-limits-out)
set_tests_properties(pulse_joint_limits_scenario PROPERTIES LABELS regression
  PASS_REGULAR_EXPRESSION "apex \\(apex reached at t = 0\\.6883[0-9]* s.*lift-off at \\(s\\) +0\\.5201.*peak contact force \\|x\\|, \\|z\\| \\(N\\) +216\\.2, 1388\\.1")
# scenarios/pulse-table.yaml, as the README gives it: a table of joint torques, hip first.
add_test(NAME pulse_table_scenario
  COMMAND saltus_cli run ${PROJECT_SOURCE_DIR}/scenarios/pulse-table.yaml
          --out ${PROJECT_BINARY_DIR}/pulse-table-out)
set_tests_properties(pulse_table_scenario PROPERTIES LABELS regression
  PASS_REGULAR_EXPRESSION "apex \\(apex reached at t = 0\\.6580[0-9]* s.*lift-off at \\(s\\) +0\\.4938.*peak contact force \\|x\\|, \\|z\\| \\(N\\) +187\\.1, 1485\\.1")
saltus_label_targets(regression TARGETS saltus_cli)

# scenarios/muscle-jump.yaml, as the README gives it: a squat jump of Hill-type muscles.
add_test(NAME muscle_jump_scenario
  COMMAND saltus_cli run ${PROJECT_SOURCE_DIR}/scenarios/muscle-jump.yaml
          --out ${PROJECT_BINARY_DIR}/muscle-jump-out)
set_tests_properties(muscle_jump_scenario PROPERTIES LABELS regression
  PASS_REGULAR_EXPRESSION "apex \\(apex reached at t = 0\\.5776[0-9]* s.*lift-off at \\(s\\) +0\\.3610.*peak contact force \\|x\\|, \\|z\\| \\(N\\) +122\\.2, 1496\\.0")

# The custom-controller example: a PD law of one's own after the paper's squat jumps to its apex.
if(TARGET custom_controller)
  add_test(NAME custom_controller_example COMMAND custom_controller)
  set_tests_properties(custom_controller_example PROPERTIES LABELS regression
    PASS_REGULAR_EXPRESSION "status: apex.*lift-off at 0\\.37[0-9]+ s.*jump height 0\\.5[0-9]+ m")
endif()

# --- the arm-swing study ----------------------------------------------------------
# The README's table: the example's rows for the arms held and swung.
if(TARGET arm_swing)
  add_test(NAME arm_swing_example
           COMMAND arm_swing ${PROJECT_SOURCE_DIR}/scenarios/arm-swing.yaml)
  set_tests_properties(arm_swing_example PROPERTIES LABELS regression
    PASS_REGULAR_EXPRESSION "arms held +1\\.0507 +3\\.3334 +0\\.5663 +0\\.6053.*arm swing +1\\.0569 +3\\.3803 +0\\.5824 +0\\.6275.*gain \\+0\\.0222 m: \\+0\\.0061 m \\(28%\\) from the take-off height, \\+0\\.0161 m \\(72%\\)")
  # A build without the arms preset's 6 bodies refuses the scenario: skipped, saying so.
  if(NOT 6 IN_LIST SALTUS_COMPILED_BODY_COUNTS)
    set_tests_properties(arm_swing_example PROPERTIES
      SKIP_REGULAR_EXPRESSION "a model of 6 bodies needs a build that includes 6")
  endif()
endif()
