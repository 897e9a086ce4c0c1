# Compiled part of saltus. Add new translation units to SALTUS_SOURCES.
set(SALTUS_SOURCES
  version.cpp
  core/compiled.cpp
  io/scenario_yaml.cpp
  io/resolved_scenario.cpp
  io/columns.cpp
  io/output.cpp
  io/gnuplot.cpp
  io/output_readers.cpp
  io/run_figures.cpp
  io/sweep_figure.cpp
  jump/result.cpp
  jump/cvode_session.cpp
  jump/scenario_rules.cpp
  jump/simulator.cpp
  jump/jump_controller.cpp
  jump/validate.cpp
  jump/sampling.cpp
  jump/sweep.cpp
  jump/analysis.cpp
  jump/plausibility.cpp
)

# The jump run, one translation unit per body count (from jump/jump_run_instance.cpp.in), and
# the list for the library's code (jump/compiled_body_counts.hpp, from its .in).
foreach(bodies IN LISTS SALTUS_COMPILED_BODY_COUNTS)
  set(SALTUS_BODIES ${bodies})
  configure_file(jump/jump_run_instance.cpp.in jump_run_${bodies}.cpp @ONLY)
  list(APPEND SALTUS_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/jump_run_${bodies}.cpp)
endforeach()
list(JOIN SALTUS_COMPILED_BODY_COUNTS ", " SALTUS_BODY_COUNTS_LIST)
configure_file(jump/compiled_body_counts.hpp.in jump/compiled_body_counts.hpp @ONLY)

# Static unless BUILD_SHARED_LIBS is on.
add_library(saltus ${SALTUS_SOURCES})
add_library(saltus::saltus ALIAS saltus)
target_include_directories(saltus PRIVATE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                          $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
set_target_properties(saltus PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME saltus
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(saltus
  PUBLIC
    saltus_core
    SUNDIALS::cvode
    SUNDIALS::nvecserial
    SUNDIALS::sunmatrixdense
  PRIVATE
    ${SALTUS_YAML_TARGET})
# The warning flags as compile options: linked, even as $<BUILD_INTERFACE:saltus_warnings>, the
# target would leave an empty $<LINK_ONLY:> in the static library's exported link interface.
target_compile_options(saltus PRIVATE $<TARGET_PROPERTY:saltus_warnings,INTERFACE_COMPILE_OPTIONS>)
# The hot paths' runtime dispatch (src/dispatch.hpp) is pointless when everything is
# compiled for this machine's CPU. The tests that include the internal headers see the same
# setting.
if(SALTUS_NATIVE OR NOT SALTUS_RUNTIME_DISPATCH)
  target_compile_definitions(saltus PUBLIC $<BUILD_INTERFACE:SALTUS_NO_RUNTIME_DISPATCH>)
endif()

# Command-line tool: build/saltus
add_executable(saltus_cli cli/main.cpp cli/args.cpp cli/commands.cpp cli/plot_command.cpp
  cli/sweep_command.cpp)
target_include_directories(saltus_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(saltus_cli PROPERTIES
  OUTPUT_NAME saltus
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(saltus_cli PRIVATE saltus::saltus $<BUILD_INTERFACE:saltus_warnings>)
