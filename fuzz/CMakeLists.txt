# libFuzzer target for the scenario parser (only with -DSALTUS_FUZZ=ON and clang):
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DSALTUS_FUZZ=ON \
#         -DSALTUS_BUILD_TESTS=OFF -DSALTUS_BUILD_EXAMPLES=OFF
#   cmake --build build-fuzz --target scenario_fuzzer
#   build-fuzz/fuzz/scenario_fuzzer -max_total_time=60 build-fuzz/fuzz/corpus
# The parser source is compiled into the fuzzer itself with coverage + ASan/UBSan, so the rest of
# the tree keeps its normal flags.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SALTUS_FUZZ=ON needs clang (libFuzzer); CMAKE_CXX_COMPILER is "
                      "${CMAKE_CXX_COMPILER_ID}. Configure with -DCMAKE_CXX_COMPILER=clang++.")
endif()

add_executable(scenario_fuzzer scenario_fuzzer.cpp ${PROJECT_SOURCE_DIR}/src/io/scenario_yaml.cpp)
target_link_libraries(scenario_fuzzer PRIVATE saltus_core ${SALTUS_YAML_TARGET}
                                              $<BUILD_INTERFACE:saltus_warnings>)
target_compile_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined
                                               -fno-omit-frame-pointer)
target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

# Seed corpus: the shipped scenarios.
file(GLOB _saltus_fuzz_seeds ${PROJECT_SOURCE_DIR}/scenarios/*.yaml
                             ${PROJECT_SOURCE_DIR}/scenarios/tests/*.yaml)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus)
file(COPY ${_saltus_fuzz_seeds} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/corpus)
