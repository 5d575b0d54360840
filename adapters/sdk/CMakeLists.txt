# The plugin SDK an outside engine builds against (cmake --install):
#   include/stepbench/{plugin,scene}.h          the ABI (installed by core/)
#   lib/cmake/stepbench/                        find_package(stepbench) -> stepbench::plugin
#   lib/pkgconfig/stepbench-plugin.pc           pkg-config --cflags stepbench-plugin
# Both files find the prefix relative to themselves, so the tree may be
# installed anywhere (--prefix at install time) and moved.
include(CMakePackageConfigHelpers)
# The ABI version, read from the header that defines it.
foreach(part IN ITEMS MAJOR MINOR)
  file(STRINGS ${PROJECT_SOURCE_DIR}/core/include/stepbench/plugin.h line REGEX "^#define SB_ABI_${part} ")
  string(REGEX REPLACE ".* ([0-9]+).*" "\\1" STEPBENCH_ABI_${part} "${line}")
endforeach()
configure_file(stepbenchConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/stepbenchConfig.cmake @ONLY)
# The ABI's major version is what a plugin must match; minors only add.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/stepbenchConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
configure_file(stepbench-plugin.pc.in ${CMAKE_CURRENT_BINARY_DIR}/stepbench-plugin.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stepbenchConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/stepbenchConfigVersion.cmake
        DESTINATION lib/cmake/stepbench)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stepbench-plugin.pc DESTINATION lib/pkgconfig)
