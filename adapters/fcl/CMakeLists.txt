# FCL 0.7: C++ (Eigen), double; collision only (pair and mesh queries).
add_stepbench_plugin(sb_engine_fcl fcl_adapter.cpp)
target_link_libraries(sb_engine_fcl PRIVATE fcl)
