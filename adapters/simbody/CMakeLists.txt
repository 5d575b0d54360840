# Simbody 3.7: C++, double (SimTK::Real).
add_stepbench_plugin(sb_engine_simbody simbody_adapter.cpp simbody_bodies.cpp simbody_contacts.cpp)
target_link_libraries(sb_engine_simbody PRIVATE PkgConfig::SIMBODY)
