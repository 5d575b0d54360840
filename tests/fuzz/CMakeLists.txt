# Fuzz targets for the scene and suite loaders.
#
# In every build each target is linked with replay_main.c and CTest runs it
# over the seed corpus (the shipped scenes and suites) and over regressions/
# (every input the fuzzer crashed on, kept for good). With
# -DSTEPBENCH_FUZZ=ON (clang; .ci/run does this in build-fuzz) the same
# targets are also linked with libFuzzer as fuzz_scene_loader and
# fuzz_suite_loader.
set(SEEDS_SCENE ${PROJECT_SOURCE_DIR}/benchmarks/scenes ${PROJECT_SOURCE_DIR}/tests/scenes
    ${CMAKE_CURRENT_SOURCE_DIR}/regressions/scene)
set(SEEDS_SUITE ${PROJECT_SOURCE_DIR}/benchmarks/suites ${CMAKE_CURRENT_SOURCE_DIR}/regressions/suite)

foreach(target IN ITEMS scene suite)
  add_executable(replay_${target}_loader replay_main.c fuzz_${target}_loader.c)
  target_link_libraries(replay_${target}_loader PRIVATE stepbench_harness)
  target_compile_definitions(replay_${target}_loader PRIVATE
    STEPBENCH_PLUGIN_DIR="${STEPBENCH_PLUGIN_DIR}" STEPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(replay_${target}_loader stepbench_engine_core)
  string(TOUPPER ${target} upper)
  add_test(NAME fuzz.replay_${target}_loader COMMAND replay_${target}_loader ${SEEDS_${upper}})
  if(STEPBENCH_FUZZ)
    add_executable(fuzz_${target}_loader fuzz_${target}_loader.c)
    target_link_libraries(fuzz_${target}_loader PRIVATE stepbench_harness)
    target_compile_definitions(fuzz_${target}_loader PRIVATE
      STEPBENCH_PLUGIN_DIR="${STEPBENCH_PLUGIN_DIR}" STEPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${target}_loader PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_${target}_loader stepbench_engine_core)
  endif()
endforeach()
