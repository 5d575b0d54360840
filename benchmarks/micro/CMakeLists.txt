# Google Benchmark micro-benchmarks of the core.
add_executable(bench_steppers bench_steppers.cpp)
target_link_libraries(bench_steppers PRIVATE stepbench_core benchmark::benchmark)

add_executable(bench_implicit bench_implicit.cpp)
target_link_libraries(bench_implicit PRIVATE stepbench_core stepbench_eigen_solvers benchmark::benchmark)

add_executable(bench_pairs bench_pairs.cpp)
target_link_libraries(bench_pairs PRIVATE stepbench_core benchmark::benchmark)
