# Chipmunk2D 7.0.3: C, double (CP_USE_DOUBLES), 2-D; Debian ships no
# pkg-config or CMake package, so the library and header are found directly.
add_stepbench_plugin(sb_engine_chipmunk chipmunk_adapter.c chipmunk_bodies.c)
target_include_directories(sb_engine_chipmunk PRIVATE ${CHIPMUNK_INCLUDE_DIR})
target_link_libraries(sb_engine_chipmunk PRIVATE ${CHIPMUNK_LIBRARY} ${MATH_LIBRARY})
