# The C++ shim of the Jolt plugin, built by build.rs through the cmake
# crate. Jolt's own build is configured here only to read its usage
# requirements: EXCLUDE_FROM_ALL builds none of it (joltc-sys builds and
# links Jolt); the shim compiles with exactly the Jolt target's include
# directories, definitions (JPH_DOUBLE_PRECISION, JPH_USE_AVX2, ...) and
# options (-mavx2 -mfma ...), configured as joltc-sys configures it.
cmake_minimum_required(VERSION 3.16)
project(sb_jolt_shim LANGUAGES CXX)

if(NOT JOLTC_DIR)
  message(FATAL_ERROR "JOLTC_DIR (joltc-sys's JoltC folder) is not set; build.rs sets it")
endif()
add_subdirectory(${JOLTC_DIR}/JoltPhysics/Build jolt EXCLUDE_FROM_ALL)

add_library(sb_jolt_shim STATIC jolt_world.cpp jolt_pairs.cpp jolt_bodies.cpp)
target_compile_features(sb_jolt_shim PRIVATE cxx_std_17)
set_target_properties(sb_jolt_shim PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(sb_jolt_shim PRIVATE $<TARGET_PROPERTY:Jolt,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(sb_jolt_shim PRIVATE $<TARGET_PROPERTY:Jolt,INTERFACE_COMPILE_DEFINITIONS>)
target_compile_options(sb_jolt_shim PRIVATE $<TARGET_PROPERTY:Jolt,INTERFACE_COMPILE_OPTIONS>)
install(TARGETS sb_jolt_shim ARCHIVE DESTINATION lib)
