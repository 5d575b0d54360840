# MuJoCo 2.2.2: C API, double (mjtNum), 3-D; models from MJCF in memory.
add_stepbench_plugin(sb_engine_mujoco mujoco_adapter.c mujoco_bodies.c)
target_link_libraries(sb_engine_mujoco PRIVATE mujoco::mujoco)
