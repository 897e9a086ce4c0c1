# Cross-check of saltus against an independent Simbody model of the same four-body chain.
# Optional: skipped (with a status message) when Simbody is not installed. Wired in from the
# top-level CMakeLists.txt (add_subdirectory(crosscheck)).
find_package(Simbody CONFIG QUIET)
if(NOT Simbody_FOUND OR NOT TARGET SimTKsimbody)
  message(STATUS "saltus: Simbody not found; the Simbody cross-check (crosscheck/) is skipped")
  return()
endif()
message(STATUS "saltus: Simbody ${Simbody_VERSION} found; building the cross-check (crosscheck/)")

# The Simbody side, C++17: Simbody 3.7's headers do not compile as C++20 (ambiguous reversed
# operator== of SimTK_DEFINE_UNIQUE_INDEX_TYPE), so this library links no saltus target (whose
# cxx_std_20 would propagate) and exposes only Eigen types (simbody_model.hpp).
add_library(saltus_simbody STATIC simbody_model.cpp)
set_target_properties(saltus_simbody PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                                CXX_EXTENSIONS OFF)
target_include_directories(saltus_simbody PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(saltus_simbody PUBLIC Eigen3::Eigen
                                     PRIVATE SimTKsimbody SimTKmath SimTKcommon
                                             $<BUILD_INTERFACE:saltus_warnings>)
if(SALTUS_NATIVE)  # the Eigen types it exposes must have saltus's layout
  target_compile_options(saltus_simbody PUBLIC -march=native)
endif()

if(SALTUS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(${PROJECT_SOURCE_DIR}/cmake/SaltusTesting.cmake)
  saltus_add_test(NAME crosscheck_test SOURCES crosscheck_test.cpp LABELS crosscheck TIMEOUT 600)
  target_link_libraries(crosscheck_test PRIVATE saltus::saltus saltus_simbody)  # order: see below
endif()

# Timing and accuracy of both engines on the paper jump segment: build/crosscheck/simbody_bench.
# (bench/CMakeLists.txt builds a fixed list of Google Benchmark targets, so this lives here.)
# saltus::saltus first: libSimTKmath exports its own, older copy of SUNDIALS' N_Vector and dense
# routines (N_VNew_Serial, ...), which interpose on the system SUNDIALS that saltus's CVODE uses
# if the SimTK libraries come first in an executable's DT_NEEDED list (CVODE then fails with
# "out of memory (dense linear solver)"); with saltus first, Simbody's CPodesIntegrator gets the
# system's routines and asserts. So simbody_bench runs saltus and links no Simbody, and the
# Simbody runs are in simbody_worker, which links the SimTK libraries first and never runs CVODE.
add_executable(simbody_worker simbody_worker.cpp)
target_link_libraries(simbody_worker PRIVATE saltus_simbody SimTKsimbody SimTKmath SimTKcommon
                                             saltus::saltus $<BUILD_INTERFACE:saltus_warnings>)
add_executable(simbody_bench simbody_bench.cpp)
target_link_libraries(simbody_bench PRIVATE saltus::saltus $<BUILD_INTERFACE:saltus_warnings>)
add_dependencies(simbody_bench simbody_worker)  # it runs the worker beside it

if(SALTUS_BUILD_TESTS)
  # The tool runs both engines (one round, the 61 ms grid, a tolerance a decade), every setting
  # succeeds, and the worker reports both Simbody integrators. (The times are not tested: see
  # docs/performance.md.)
  add_test(NAME simbody_bench_runs COMMAND simbody_bench 1 0.061 1)
  set_tests_properties(simbody_bench_runs PROPERTIES
    LABELS crosscheck TIMEOUT 600
    PASS_REGULAR_EXPRESSION "CVODE A/BDF +1e-08.*RK Merson +1e-08.*CPodes BDF +1e-08.*Simbody/saltus"
    FAIL_REGULAR_EXPRESSION " failed|simbody_bench:|simbody_worker:")
  saltus_label_targets(crosscheck TARGETS simbody_bench)
endif()
