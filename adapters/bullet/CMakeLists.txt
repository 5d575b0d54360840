# Bullet through pkg-config bullet-float64 (double precision; its
# BulletConfig.cmake is broken on Debian 12).
add_stepbench_plugin(sb_engine_bullet bullet_adapter.cpp)
target_link_libraries(sb_engine_bullet PRIVATE PkgConfig::BULLET)
