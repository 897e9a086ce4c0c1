# Google Benchmark micro- and macro-benchmarks (configure with -DSALTUS_BUILD_BENCHMARKS=ON).
# Run them through scripts/bench.sh, which builds Release and writes build-bench/bench.json.
find_package(benchmark REQUIRED)

foreach(_b bench_dynamics bench_jump bench_contact)
  add_executable(${_b} ${_b}.cpp)
  target_link_libraries(${_b} PRIVATE saltus::saltus benchmark::benchmark
                                      $<BUILD_INTERFACE:saltus_warnings>)
  set_target_properties(${_b} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
