# The C core: particle system, forces, steppers, scenes, references.
find_library(MATH_LIBRARY m REQUIRED)

add_library(stepbench_core STATIC
  src/system.c
  src/spring.c
  src/steppers_explicit.c
  src/steppers_implicit.c
  src/stepper_table.c
  src/block_matrix.c
  src/colliders.c
  src/contacts.c
  src/sphere_tree.c
  src/mesh.c
  src/scene.c
  src/scene_load.c
  src/scene_fields.c
  src/generators.c
  src/reference.c
  src/text_number.c
  src/one_line.c
  src/json_check.c
  src/rigid/quaternion.c
  src/rigid/elliptic.c
  src/rigid/torque_free.c
  src/rigid/rigid_steppers.c
  src/rigid/body_state.c
  src/rigid/body_reference.c
  src/rigid/symmetric_eigen.c
  src/rigid/body_load.c
  src/rigid/rigid_world.c
  src/rigid/sphere_contacts.c
  src/rigid/contact_reference.c
  src/rigid/body_generators.c)
target_include_directories(stepbench_core PUBLIC include PRIVATE src)
target_compile_definitions(stepbench_core PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(stepbench_core PUBLIC PkgConfig::JANSSON ${MATH_LIBRARY})
# Keep the core's symbols out of the plugin modules' dynamic symbol tables.
set_target_properties(stepbench_core PROPERTIES C_VISIBILITY_PRESET hidden)

# Eigen's solvers behind a C interface: the one C++ file, kept apart so the
# C core stays C.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(stepbench_eigen_solvers STATIC src/eigen_solvers.cpp)
target_include_directories(stepbench_eigen_solvers PUBLIC include)
target_link_libraries(stepbench_eigen_solvers PRIVATE Eigen3::Eigen)
set_target_properties(stepbench_eigen_solvers PROPERTIES CXX_VISIBILITY_PRESET hidden)

# The core registered as the engine "core" through the plugin ABI.
add_library(stepbench_engine_core MODULE src/core_plugin.c)
target_link_libraries(stepbench_engine_core PRIVATE stepbench_core stepbench_eigen_solvers)
target_compile_definitions(stepbench_engine_core PRIVATE _POSIX_C_SOURCE=200809L)
set_target_properties(stepbench_engine_core PROPERTIES
  PREFIX "" OUTPUT_NAME "sb_engine_core"
  LIBRARY_OUTPUT_DIRECTORY ${STEPBENCH_PLUGIN_DIR}
  C_VISIBILITY_PRESET hidden)
install(TARGETS stepbench_engine_core LIBRARY DESTINATION ${STEPBENCH_PLUGIN_SUBDIR})
# The plugin ABI, the public headers of the SDK (adapters/sdk): a plugin
# needs these two and nothing to link.
install(FILES include/stepbench/plugin.h include/stepbench/scene.h DESTINATION include/stepbench)
