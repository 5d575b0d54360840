# ODE (double precision only; never define dSINGLE).
add_stepbench_plugin(sb_engine_ode ode_adapter.c ode_bodies.c)
target_link_libraries(sb_engine_ode PRIVATE PkgConfig::ODE)
