# Box2D 2.4.1: C++, float, 2-D.
add_stepbench_plugin(sb_engine_box2d box2d_adapter.cpp box2d_bodies.cpp)
target_link_libraries(sb_engine_box2d PRIVATE box2d::box2d)
