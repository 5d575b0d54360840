# Google Benchmark micro-benchmarks of the core.
add_executable(bench_steppers bench_steppers.cpp)
target_link_libraries(bench_steppers PRIVATE stepbench_core benchmark::benchmark)

add_executable(bench_implicit bench_implicit.cpp)
target_link_libraries(bench_implicit PRIVATE stepbench_core stepbench_eigen_solvers benchmark::benchmark)

add_executable(bench_pairs bench_pairs.cpp)
target_link_libraries(bench_pairs PRIVATE stepbench_core benchmark::benchmark)

# Every engine's pair queries through the plugin ABI.
add_executable(bench_engine_pairs bench_engine_pairs.cpp)
target_compile_definitions(bench_engine_pairs PRIVATE STEPBENCH_PLUGIN_DIR="${STEPBENCH_PLUGIN_DIR}")
target_link_libraries(bench_engine_pairs PRIVATE stepbench_harness benchmark::benchmark)

# Small systems stepped through the plugin ABI: the core against ODE.
add_executable(bench_engine_steps bench_engine_steps.cpp)
target_compile_definitions(bench_engine_steps PRIVATE STEPBENCH_PLUGIN_DIR="${STEPBENCH_PLUGIN_DIR}")
target_link_libraries(bench_engine_steps PRIVATE stepbench_harness benchmark::benchmark)
