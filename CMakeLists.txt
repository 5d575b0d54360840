cmake_minimum_required(VERSION 3.25)
project(stepbench VERSION 0.1.0 LANGUAGES C CXX)

# ---- build settings ---------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the core is linked into plugin modules

# -ffp-contract=off: no fused multiply-add unless written, so results are
# the same whatever the compiler decides to fuse.
add_compile_options(-Wall -Wextra -pedantic -ffp-contract=off)
# Messages are cut to their buffers on purpose.
add_compile_options($<$<AND:$<COMPILE_LANGUAGE:C>,$<C_COMPILER_ID:GNU>>:-Wno-format-truncation>)

option(STEPBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(STEPBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(SB_KEEP_PLUGINS_LOADED)
endif()
# libFuzzer targets for the loaders (tests/fuzz); needs clang. Everything is
# instrumented for coverage and built with ASan and UBSan.
option(STEPBENCH_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(STEPBENCH_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "STEPBENCH_FUZZ needs clang (CC=clang CXX=clang++), not ${CMAKE_C_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where things land: the build tree has the installed tree's layout
# (benchmarks/harness/install_layout.h), so the command finds plugins,
# scenes, suites and the report script relative to itself in both.
set(STEPBENCH_PLUGIN_SUBDIR lib/stepbench/plugins)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(STEPBENCH_PLUGIN_DIR ${CMAKE_BINARY_DIR}/${STEPBENCH_PLUGIN_SUBDIR})
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/stepbench)
foreach(link IN ITEMS scenes:benchmarks/scenes suites:benchmarks/suites reports:reports venv:.venv)
  string(REPLACE ":" ";" link ${link})
  list(GET link 0 name)
  list(GET link 1 source)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${source} ${CMAKE_BINARY_DIR}/share/stepbench/${name} SYMBOLIC)
endforeach()
add_compile_definitions(STEPBENCH_VERSION="${PROJECT_VERSION}")

# ---- dependencies (Debian packages; see setup.sh) ---------------------------
# A developer's build leaves out, with one status line, an engine whose
# library is missing, the Rust plugins without a new enough cargo, and the
# test tools (valgrind, Slurm, Google Benchmark) it lacks. CI turns that
# into a configure error, so a package setup.sh forgot fails CI instead of
# silently shrinking the test count (issue 22). Every such line goes
# through stepbench_missing; SEND_ERROR lets the configure list them all.
option(STEPBENCH_REQUIRE_ENGINES
       "Fail the configure when an engine, the Rust toolchain or a test tool is missing (CI)" OFF)
function(stepbench_missing what why)
  if(STEPBENCH_REQUIRE_ENGINES)
    message(SEND_ERROR "stepbench: ${what} is missing: ${why} (STEPBENCH_REQUIRE_ENGINES=ON)")
  else()
    message(STATUS "stepbench: ${what} left out: ${why}")
  endif()
endfunction()

find_package(PkgConfig REQUIRED)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)

# Each engine adapter is an option that defaults to ON when its library is
# found; a missing library leaves the adapter out with a status line.
pkg_check_modules(BULLET QUIET IMPORTED_TARGET bullet-float64)  # double precision
pkg_check_modules(ODE QUIET IMPORTED_TARGET ode)
find_package(box2d CONFIG QUIET)
find_library(CHIPMUNK_LIBRARY chipmunk)
find_path(CHIPMUNK_INCLUDE_DIR chipmunk/chipmunk.h)
if(CHIPMUNK_LIBRARY AND CHIPMUNK_INCLUDE_DIR)
  set(STEPBENCH_HAVE_CHIPMUNK TRUE)
else()
  set(STEPBENCH_HAVE_CHIPMUNK FALSE)
endif()
find_package(fcl CONFIG QUIET)  # needs Eigen3, found by the core
set(STEPBENCH_HAVE_FCL ${fcl_FOUND})
# mujoco's CMake package needs libqhull-dev's to generate (setup.sh installs both)
find_package(mujoco CONFIG QUIET)
set(STEPBENCH_HAVE_MUJOCO ${mujoco_FOUND})
pkg_check_modules(SIMBODY QUIET IMPORTED_TARGET simbody)
set(STEPBENCH_HAVE_SIMBODY ${SIMBODY_FOUND})
set(STEPBENCH_HAVE_BULLET ${BULLET_FOUND})
set(STEPBENCH_HAVE_ODE ${ODE_FOUND})
set(STEPBENCH_HAVE_BOX2D ${box2d_FOUND})
option(STEPBENCH_ADAPTER_BULLET "Build the Bullet adapter" ${STEPBENCH_HAVE_BULLET})
option(STEPBENCH_ADAPTER_ODE "Build the ODE adapter" ${STEPBENCH_HAVE_ODE})
option(STEPBENCH_ADAPTER_BOX2D "Build the Box2D adapter" ${STEPBENCH_HAVE_BOX2D})
option(STEPBENCH_ADAPTER_CHIPMUNK "Build the Chipmunk2D adapter" ${STEPBENCH_HAVE_CHIPMUNK})
option(STEPBENCH_ADAPTER_FCL "Build the FCL adapter (collision only)" ${STEPBENCH_HAVE_FCL})
option(STEPBENCH_ADAPTER_MUJOCO "Build the MuJoCo adapter" ${STEPBENCH_HAVE_MUJOCO})
option(STEPBENCH_ADAPTER_SIMBODY "Build the Simbody adapter" ${STEPBENCH_HAVE_SIMBODY})

find_package(benchmark QUIET)
option(STEPBENCH_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ${benchmark_FOUND})
if(NOT benchmark_FOUND)
  stepbench_missing("the micro-benchmarks" "Google Benchmark not found (Debian package libbenchmark-dev)")
endif()

# Every adapter of the project; a suite may name one this machine left out.
# The Rust ones are crates of the cargo workspace in adapters/ (sb_engine_NAME).
set(STEPBENCH_ALL_ADAPTERS bullet ode box2d chipmunk fcl mujoco simbody)
# The Debian package each one's library comes in, for the "missing" line.
set(STEPBENCH_PACKAGE_bullet libbullet-dev)
set(STEPBENCH_PACKAGE_ode libode-dev)
set(STEPBENCH_PACKAGE_box2d libbox2d-dev)
set(STEPBENCH_PACKAGE_chipmunk libchipmunk-dev)
set(STEPBENCH_PACKAGE_fcl libfcl-dev)
set(STEPBENCH_PACKAGE_mujoco "libmujoco-dev and libqhull-dev")
set(STEPBENCH_PACKAGE_simbody libsimbody-dev)
set(STEPBENCH_RUST_ENGINES rapier box2d3 physx jolt)

# ---- the project ------------------------------------------------------------
add_subdirectory(core)
add_subdirectory(adapters)
add_subdirectory(benchmarks)
add_subdirectory(adapters/sdk)  # the installed plugin SDK: CMake package, pkg-config
install(FILES reports/make_report.py reports/verdict.py reports/contact_section.py DESTINATION share/stepbench/reports)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
