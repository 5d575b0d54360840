# Bullet through pkg-config bullet-float64 (double precision; its
# BulletConfig.cmake is broken on Debian 12). The rigid bodies' btMultiBody
# is in libBulletDynamics too.
add_stepbench_plugin(sb_engine_bullet bullet_adapter.cpp bullet_bodies.cpp bullet_multibody.cpp)
target_link_libraries(sb_engine_bullet PRIVATE PkgConfig::BULLET)
