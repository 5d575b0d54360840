# CTest: unit, validation (closed forms), ABI and CLI tests.
find_package(GTest REQUIRED)
include(GoogleTest)

# Deliberately broken plugin modules, kept out of the real plugin directory.
set(STEPBENCH_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins)
foreach(broken IN ITEMS wrong_major no_entry truncated create_error step_error crash_step hang_step)
  add_library(${broken} MODULE broken_plugins/${broken}.c)
  target_link_libraries(${broken} PRIVATE stepbench_core)
  set_target_properties(${broken} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${STEPBENCH_TEST_PLUGIN_DIR}
                                             C_VISIBILITY_PRESET hidden)
  list(APPEND STEPBENCH_BROKEN_PLUGINS ${broken})
endforeach()

set(STEPBENCH_TEST_DEFS
  STEPBENCH_TEST_PLUGIN_DIR="${STEPBENCH_TEST_PLUGIN_DIR}"
  STEPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STEPBENCH_PLUGIN_DIR="${STEPBENCH_PLUGIN_DIR}"
  STEPBENCH_BINARY="$<TARGET_FILE:stepbench>")

add_executable(stepbench_tests
  test_forces.cpp
  test_reference.cpp
  test_converged_reference.cpp
  test_scene_load.cpp
  test_generators.cpp
  test_fit.cpp
  test_convergence.cpp
  test_energy.cpp
  test_stability.cpp
  test_abi.cpp
  test_cli.cpp
  test_implicit.cpp
  test_plugins.cpp
  test_engines.cpp
  test_contacts.cpp
  test_sphere_tree.cpp
  test_pair_engines.cpp
  test_mesh.cpp
  test_run.cpp
  test_report.cpp)
target_compile_definitions(stepbench_tests PRIVATE ${STEPBENCH_TEST_DEFS})
target_link_libraries(stepbench_tests PRIVATE stepbench_harness stepbench_eigen_solvers GTest::gtest_main)
add_dependencies(stepbench_tests stepbench stepbench_engine_core ${STEPBENCH_BROKEN_PLUGINS})
gtest_discover_tests(stepbench_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# A host compiled against a different ABI minor version must still load the
# core plugin (minor versions only ever append fields).
# plugin_host.c is compiled into it again so the host side really is 1.7.
add_executable(abi_minor_host abi_minor_host.c
  ${PROJECT_SOURCE_DIR}/benchmarks/harness/plugin_host.c ${PROJECT_SOURCE_DIR}/benchmarks/harness/dir_list.c)
target_include_directories(abi_minor_host PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/harness)
target_compile_definitions(abi_minor_host PRIVATE SB_ABI_MINOR=7 _POSIX_C_SOURCE=200809L)
target_link_libraries(abi_minor_host PRIVATE stepbench_core ${CMAKE_DL_LIBS})
add_test(NAME abi.host_with_other_minor_loads_core
         COMMAND abi_minor_host ${STEPBENCH_PLUGIN_DIR}/sb_engine_core.so)
