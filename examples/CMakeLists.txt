# saltus_add_example(<name> <source>)
# Builds ${PROJECT_BINARY_DIR}/examples/<name> linked to saltus::saltus with warnings enabled.
function(saltus_add_example name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE saltus::saltus $<BUILD_INTERFACE:saltus_warnings>)
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
endfunction()

saltus_add_example(impulse_case2 impulse_case2.cpp)
saltus_add_example(jump jump.cpp)
saltus_add_example(arm_swing arm_swing.cpp)
saltus_add_example(ground_convergence ground_convergence.cpp)
saltus_add_example(custom_controller custom_controller.cpp)
