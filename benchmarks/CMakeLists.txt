# The harness library, the stepbench command and the micro-benchmarks.
add_library(stepbench_harness STATIC
  harness/plugin_host.c
  harness/simulate.c
  harness/body_measures.c
  harness/contact_measures.c
  harness/fit.c
  harness/convergence.c
  harness/converged_reference.c
  harness/reference_check.c
  harness/joint_reference.c
  harness/json_writer.c
  harness/run_json.c
  harness/atomic_file.c
  harness/dir_list.c
  harness/install_layout.c
  harness/mesh_io.cpp
  harness/suite.c
  harness/case_run.c
  harness/case_common.c
  harness/case_converged.c
  harness/case_kinds.c
  harness/case_accuracy.c
  harness/case_convergence.c
  harness/case_self_convergence.c
  harness/case_stand_limit.c
  harness/case_stability.c
  harness/case_pairs.c
  harness/case_extreme.c
  harness/case_determinism.c
  harness/state_hash.c
  harness/machine_record.c
  harness/results_file.c
  harness/ratio_interval.c
  harness/compare.c
  harness/conformance.c
  harness/stability_theory.c
  harness/perturbation.c
  harness/spectral_radius.cpp)
target_include_directories(stepbench_harness PUBLIC harness)
string(REPLACE ";" "," STEPBENCH_ADAPTER_NAMES "${STEPBENCH_ALL_ADAPTERS};${STEPBENCH_RUST_ENGINES}")
target_compile_definitions(stepbench_harness PRIVATE _POSIX_C_SOURCE=200809L
                           STEPBENCH_ADAPTERS="${STEPBENCH_ADAPTER_NAMES}")
find_package(tinyobjloader CONFIG REQUIRED)
target_link_libraries(stepbench_harness PUBLIC stepbench_core ${CMAKE_DL_LIBS}
                      PRIVATE tinyobjloader::tinyobjloader_double Eigen3::Eigen)

add_executable(stepbench
  cli/main.c
  cli/cli.c
  cli/options.c
  cli/cmd_list.c
  cli/cmd_simulate.c
  cli/cmd_convergence.c
  cli/cmd_identify.c
  cli/cmd_pairs.c
  cli/cmd_mesh_query.c
  cli/cmd_run.c
  cli/run_pool.c
  cli/cmd_report.c
  cli/cmd_compare.c
  cli/cmd_conformance.c)
target_compile_definitions(stepbench PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(stepbench PRIVATE stepbench_harness)
# The commit the command is built from, for the machine record: rewritten
# at every build, touched only when it changed.
set(STEPBENCH_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/stepbench_commit.h)
add_custom_target(stepbench_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${STEPBENCH_COMMIT_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/write_commit.cmake
  BYPRODUCTS ${STEPBENCH_COMMIT_HEADER} VERBATIM)
add_dependencies(stepbench stepbench_commit)
target_include_directories(stepbench PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
install(TARGETS stepbench RUNTIME DESTINATION bin)
install(DIRECTORY scenes suites DESTINATION share/stepbench)
# The command finds plugins in lib/stepbench/plugins; build the engines with it.
add_dependencies(stepbench stepbench_engine_core)
foreach(engine IN LISTS STEPBENCH_ALL_ADAPTERS)
  if(TARGET sb_engine_${engine})
    add_dependencies(stepbench sb_engine_${engine})
  endif()
endforeach()
if(TARGET stepbench_rust)
  add_dependencies(stepbench stepbench_rust)
endif()

if(STEPBENCH_BENCHMARKS)
  add_subdirectory(micro)
endif()
