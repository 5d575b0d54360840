# What the adapters share: the scene's spring and drag forces, options.
add_library(stepbench_adapter_common STATIC adapter_common.c)
target_include_directories(stepbench_adapter_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stepbench_adapter_common PUBLIC stepbench_core)
set_target_properties(stepbench_adapter_common PROPERTIES C_VISIBILITY_PRESET hidden)

# add_stepbench_plugin(name sources...): a MODULE in the plugin directory,
# installed beside the command.
function(add_stepbench_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE stepbench_adapter_common)
  set_target_properties(${name} PROPERTIES
    PREFIX "" OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${STEPBENCH_PLUGIN_DIR}
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden)
  install(TARGETS ${name} LIBRARY DESTINATION ${STEPBENCH_PLUGIN_SUBDIR})
endfunction()
