add_subdirectory(common)

# Engine adapters, one plugin module each. An adapter whose library is
# missing (or whose sources are not written yet) is left out with a status
# line; everything else still builds and runs.
foreach(engine IN LISTS STEPBENCH_ALL_ADAPTERS)
  string(TOUPPER ${engine} ENGINE)
  if(NOT STEPBENCH_HAVE_${ENGINE})
    stepbench_missing("adapter ${engine}" "its library was not found (Debian package ${STEPBENCH_PACKAGE_${engine}})")
  elseif(NOT STEPBENCH_ADAPTER_${ENGINE})
    message(STATUS "stepbench: adapter ${engine} left out: STEPBENCH_ADAPTER_${ENGINE}=OFF")
  elseif(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${engine}/CMakeLists.txt)
    message(STATUS "stepbench: adapter ${engine} left out: library found, adapter not written yet")
  else()
    message(STATUS "stepbench: adapter ${engine} enabled")
    add_subdirectory(${engine})
  endif()
endforeach()

# ---- Rust plugins ------------------------------------------------------------
# Engines Debian lacks come as crates from crates.io, pinned by Cargo.lock
# (issue 16): one cargo workspace (Cargo.toml here) built by cargo into
# build/cargo, each cdylib copied into the plugin directory. Left out, with
# the reason, when no cargo new enough is found.
set(STEPBENCH_RUST_MIN_VERSION 1.95)
find_program(STEPBENCH_CARGO cargo HINTS $ENV{CARGO_HOME}/bin $ENV{HOME}/.cargo/bin)
set(STEPBENCH_RUST OFF)
if(NOT STEPBENCH_CARGO)
  stepbench_missing("the Rust plugins (${STEPBENCH_RUST_ENGINES})" "cargo not found (rustup installs it)")
else()
  execute_process(COMMAND ${STEPBENCH_CARGO} --version OUTPUT_VARIABLE cargo_version ERROR_QUIET)
  string(REGEX MATCH "[0-9]+\\.[0-9]+(\\.[0-9]+)?" cargo_version "${cargo_version}")
  if(cargo_version VERSION_LESS STEPBENCH_RUST_MIN_VERSION)
    stepbench_missing("the Rust plugins (${STEPBENCH_RUST_ENGINES})"
                      "cargo ${cargo_version} is older than ${STEPBENCH_RUST_MIN_VERSION}")
  else()
    set(STEPBENCH_RUST ON)
  endif()
endif()
option(STEPBENCH_RUST_PLUGINS "Build the Rust plugins (cargo)" ${STEPBENCH_RUST})
if(STEPBENCH_RUST AND NOT STEPBENCH_RUST_PLUGINS)
  message(STATUS "stepbench: Rust plugins left out: STEPBENCH_RUST_PLUGINS=OFF")
  set(STEPBENCH_RUST OFF)
endif()
set(STEPBENCH_RUST ${STEPBENCH_RUST} PARENT_SCOPE)
if(STEPBENCH_RUST)
  set(cargo_dir ${CMAKE_BINARY_DIR}/cargo)
  set(STEPBENCH_RUST_ABI_LAYOUT ${cargo_dir}/release/abi_layout PARENT_SCOPE)
  set(copies "")
  set(modules "")
  foreach(engine IN LISTS STEPBENCH_RUST_ENGINES)
    set(module ${STEPBENCH_PLUGIN_DIR}/sb_engine_${engine}.so)
    list(APPEND copies COMMAND ${CMAKE_COMMAND} -E copy_if_different
                               ${cargo_dir}/release/libsb_engine_${engine}.so ${module})
    list(APPEND modules ${module})
    message(STATUS "stepbench: adapter ${engine} enabled (Rust, cargo ${cargo_version})")
  endforeach()
  # --locked: exactly the versions of Cargo.lock; cargo decides what to rebuild.
  add_custom_target(stepbench_rust ALL
    COMMAND ${STEPBENCH_CARGO} build --release --locked --workspace
            --manifest-path ${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml --target-dir ${cargo_dir}
    ${copies}
    BYPRODUCTS ${cargo_dir}/release/abi_layout ${modules}
    COMMENT "cargo: the Rust plugins"
    USES_TERMINAL VERBATIM)
  install(FILES ${modules} DESTINATION ${STEPBENCH_PLUGIN_SUBDIR})
endif()
