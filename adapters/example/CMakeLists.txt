# An outside engine's plugin, built against an installed stepbench:
#   cmake -S adapters/example -B build-example -DCMAKE_PREFIX_PATH=<stepbench prefix>
#   cmake --build build-example
#   <prefix>/bin/stepbench run adapters/example/suite.json --plugin build-example/sb_engine_example.so
# Not part of stepbench's own build; CTest builds it against a temporary install.
cmake_minimum_required(VERSION 3.16)
project(stepbench_example_engine LANGUAGES C)

find_package(stepbench 0.1 REQUIRED)
stepbench_add_plugin(sb_engine_example example_engine.c)
find_library(MATH_LIBRARY m REQUIRED)
target_link_libraries(sb_engine_example PRIVATE ${MATH_LIBRARY})
