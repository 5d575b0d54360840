# CTest: unit, validation (closed forms), ABI and CLI tests.
find_package(GTest REQUIRED)
include(GoogleTest)

# Deliberately broken plugin modules, kept out of the real plugin directory.
set(STEPBENCH_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins)
foreach(broken IN ITEMS wrong_major no_entry truncated create_error step_error crash_step hang_step
                       nondeterministic wrong_claims chatty runaway)
  add_library(${broken} MODULE broken_plugins/${broken}.c)
  target_link_libraries(${broken} PRIVATE stepbench_core)
  set_target_properties(${broken} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${STEPBENCH_TEST_PLUGIN_DIR}
                                             C_VISIBILITY_PRESET hidden)
  list(APPEND STEPBENCH_BROKEN_PLUGINS ${broken})
endforeach()

# The core made 20 % slower on rk4 (the A/B check of benchmarks/README.md):
# it loads the real core plugin and steps a shadow copy every fifth step;
# "wrapped" is the same forwarding with nothing slowed, its baseline.
foreach(variant IN ITEMS slowed wrapped)
  add_library(${variant}_core MODULE broken_plugins/slowed_core.c)
  target_include_directories(${variant}_core PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
  target_compile_definitions(${variant}_core PRIVATE SB_CORE_PLUGIN="$<TARGET_FILE:stepbench_engine_core>"
                             $<$<STREQUAL:${variant},wrapped>:SLOWED_METHOD="">)
  target_link_libraries(${variant}_core PRIVATE ${CMAKE_DL_LIBS})
  set_target_properties(${variant}_core PROPERTIES PREFIX "" OUTPUT_NAME sb_engine_core
                        LIBRARY_OUTPUT_DIRECTORY ${STEPBENCH_TEST_PLUGIN_DIR}/${variant} C_VISIBILITY_PRESET hidden)
  add_dependencies(${variant}_core stepbench_engine_core)
endforeach()

set(STEPBENCH_TEST_DEFS
  STEPBENCH_TEST_PLUGIN_DIR="${STEPBENCH_TEST_PLUGIN_DIR}"
  STEPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STEPBENCH_PLUGIN_DIR="${STEPBENCH_PLUGIN_DIR}"
  STEPBENCH_BUILD_DIR="${CMAKE_BINARY_DIR}"
  STEPBENCH_CMAKE="${CMAKE_COMMAND}"
  STEPBENCH_BINARY="$<TARGET_FILE:stepbench>")

add_executable(stepbench_tests
  test_forces.cpp
  test_rigid.cpp
  test_body_reference.cpp
  test_rigid_harness.cpp
  test_rigid_contacts.cpp
  test_reference.cpp
  test_converged_reference.cpp
  test_scene_load.cpp
  test_generators.cpp
  test_fit.cpp
  test_convergence.cpp
  test_energy.cpp
  test_stability.cpp
  test_abi.cpp
  test_cli.cpp
  test_implicit.cpp
  test_plugins.cpp
  test_engines.cpp
  test_contacts.cpp
  test_sphere_tree.cpp
  test_pair_engines.cpp
  test_mesh.cpp
  test_run.cpp
  test_refused_input.cpp
  test_report.cpp
  test_timing.cpp
  test_compare.cpp
  test_determinism.cpp
  test_sdk.cpp
  test_conformance.cpp)
# An adapter's own tests are built with the adapter: a machine without its
# library builds neither.
foreach(engine IN ITEMS chipmunk fcl mujoco simbody)
  if(TARGET sb_engine_${engine})
    target_sources(stepbench_tests PRIVATE test_${engine}.cpp)
    add_dependencies(stepbench_tests sb_engine_${engine})
  endif()
endforeach()
# The reference of jointed bodies is Simbody checked by MuJoCo, compared with
# ODE's maximal coordinates: all three, or no test.
if(TARGET sb_engine_simbody AND TARGET sb_engine_mujoco AND TARGET sb_engine_ode)
  target_sources(stepbench_tests PRIVATE test_joint_reference.cpp)
endif()
# Each engine's rigid bodies and joints (rigid_checks.h), beside its other tests.
foreach(engine IN ITEMS ode bullet box2d chipmunk mujoco simbody)
  if(TARGET sb_engine_${engine})
    target_sources(stepbench_tests PRIVATE rigid/test_rigid_${engine}.cpp)
    add_dependencies(stepbench_tests sb_engine_${engine})
  endif()
endforeach()
if(STEPBENCH_RUST)
  foreach(engine IN LISTS STEPBENCH_RUST_ENGINES)
    target_sources(stepbench_tests PRIVATE test_${engine}.cpp rigid/test_rigid_${engine}.cpp)
  endforeach()
  add_dependencies(stepbench_tests stepbench_rust)
endif()
target_include_directories(stepbench_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(stepbench_tests PRIVATE ${STEPBENCH_TEST_DEFS})
target_link_libraries(stepbench_tests PRIVATE stepbench_harness stepbench_eigen_solvers GTest::gtest_main)
add_dependencies(stepbench_tests stepbench stepbench_engine_core ${STEPBENCH_BROKEN_PLUGINS})
gtest_discover_tests(stepbench_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# A host compiled against a different ABI minor version must still load the
# core plugin (minor versions only ever append fields).
# plugin_host.c is compiled into it again so the host side really is 1.7.
add_executable(abi_minor_host abi_minor_host.c
  ${PROJECT_SOURCE_DIR}/benchmarks/harness/plugin_host.c ${PROJECT_SOURCE_DIR}/benchmarks/harness/dir_list.c
  ${PROJECT_SOURCE_DIR}/benchmarks/harness/install_layout.c)
target_include_directories(abi_minor_host PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/harness)
target_compile_definitions(abi_minor_host PRIVATE SB_ABI_MINOR=7 _POSIX_C_SOURCE=200809L)
target_link_libraries(abi_minor_host PRIVATE stepbench_core ${CMAKE_DL_LIBS})
add_test(NAME abi.host_with_other_minor_loads_core
         COMMAND abi_minor_host ${STEPBENCH_PLUGIN_DIR}/sb_engine_core.so)

# Memcheck: a short simulate on every engine, and a pair query, under
# valgrind (label "valgrind", run apart by .ci/run: `ctest -L valgrind`).
# Leaks count when definite; Debian's libraries' one-time allocations are
# "still reachable" and do not. Not in sanitizer builds (ASan and valgrind
# do not mix).
find_program(VALGRIND valgrind)
if(NOT VALGRIND)
  stepbench_missing("the memcheck tests" "valgrind not found (Debian package valgrind)")
endif()
if(VALGRIND AND NOT STEPBENCH_SANITIZE)
  set(SCENES ${PROJECT_SOURCE_DIR}/benchmarks/scenes)
  set(MEMCHECK ${VALGRIND} --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite
      --show-leak-kinds=definite --quiet)
  set(MEMCHECK_CASES
    "core|rk4|spring_oscillator|0.01"
    "core|implicit_euler|cloth|0.01"
    "core|implicit_euler_1step|stiff_chain|0.001"
    "core|rk4|sphere_rain|0.01"
    "ode|forces|chain|0.01"
    "ode|dball|chain|0.01"
    "ode|forces|bouncing_ball|0.01"
    "bullet|forces|chain|0.01"
    "bullet|spring6dof|chain|0.01"
    "bullet|forces|bouncing_ball|0.01"
    "box2d|forces|chain_2d|0.01"
    "box2d|distance_joint|chain_2d|0.01"
    "box2d|forces|bouncing_ball_2d|0.01"
    "chipmunk|forces|chain_2d|0.01"
    "chipmunk|damped_spring|chain_2d|0.01"
    "chipmunk|forces|bouncing_ball_2d|0.01"
    "mujoco|rk4|chain|0.01"
    "mujoco|rk4_forces|chain|0.01"
    "simbody|rk_merson|chain|0.01")
  foreach(spec IN LISTS MEMCHECK_CASES)
    string(REPLACE "|" ";" parts "${spec}")
    list(GET parts 0 engine)
    list(GET parts 1 method)
    list(GET parts 2 scene)
    list(GET parts 3 dt)
    if(engine STREQUAL "core" OR TARGET sb_engine_${engine})
      add_test(NAME memcheck.simulate.${engine}.${method}.${scene}
               COMMAND ${MEMCHECK} $<TARGET_FILE:stepbench> simulate ${SCENES}/${scene}.json
                       --engine ${engine} --method ${method} --dt ${dt} --duration 0.2 --samples 3)
      set_tests_properties(memcheck.simulate.${engine}.${method}.${scene} PROPERTIES LABELS valgrind TIMEOUT 600)
    endif()
  endforeach()
  if(TARGET sb_engine_fcl)
    foreach(method IN ITEMS dynamic_aabb_tree spatial_hashing)
      add_test(NAME memcheck.pairs.fcl.${method}
               COMMAND ${MEMCHECK} $<TARGET_FILE:stepbench> pairs ${SCENES}/sphere_cloud_1e4.json --engine fcl
                       --method ${method})
      set_tests_properties(memcheck.pairs.fcl.${method} PROPERTIES LABELS valgrind TIMEOUT 600)
    endforeach()
  endif()
  add_test(NAME memcheck.pairs.core.sphere_tree
           COMMAND ${MEMCHECK} $<TARGET_FILE:stepbench> pairs ${SCENES}/sphere_cloud_1e4.json --engine core
                   --method sphere_tree)
  set_tests_properties(memcheck.pairs.core.sphere_tree PROPERTIES LABELS valgrind TIMEOUT 600)
endif()

# The Rust mirror of the ABI (adapters/rust_abi) against plugin.h as C
# compiles it: every struct's size and field offsets, and the versions.
if(STEPBENCH_RUST)
  add_executable(abi_layout abi_layout.c)
  target_include_directories(abi_layout PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
  add_test(NAME abi.rust_layout
           COMMAND bash -c "diff -u <(\"$0\") <(\"$1\") || { echo 'adapters/rust_abi differs from plugin.h' >&2; exit 1; }"
                   $<TARGET_FILE:abi_layout> ${STEPBENCH_RUST_ABI_LAYOUT})
endif()

# Every shipped plugin passes its own conformance check (label conformance);
# its leak check runs under valgrind, except in sanitizer builds.
if(STEPBENCH_RUST)
  set(rust_engines ${STEPBENCH_RUST_ENGINES})
endif()
foreach(engine IN ITEMS core ${STEPBENCH_ALL_ADAPTERS} ${rust_engines})
  if(engine STREQUAL "core" OR TARGET sb_engine_${engine} OR engine IN_LIST rust_engines)
    add_test(NAME conformance.${engine} COMMAND stepbench conformance ${engine})
    set_tests_properties(conformance.${engine} PROPERTIES LABELS conformance TIMEOUT 900)
  endif()
endforeach()

add_subdirectory(fuzz)

# The Slurm scripts on a real one-node cluster on loopback (label slurm):
# needs root and Debian's Slurm and munge, which setup.sh installs.
find_program(STEPBENCH_SLURMCTLD slurmctld)
find_program(STEPBENCH_MUNGED munged PATHS /usr/sbin)
if(NOT STEPBENCH_SLURMCTLD OR NOT STEPBENCH_MUNGED)
  stepbench_missing("the Slurm test" "slurmctld or munged not found (Debian packages slurmctld and munge)")
else()
  add_test(NAME slurm.smoke_suite_as_a_4_task_array
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/smoke_array.sh $<TARGET_FILE:stepbench> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm.smoke_suite_as_a_4_task_array PROPERTIES LABELS slurm TIMEOUT 600)
endif()
