//! Builds the C++ shim (shim/) against the Jolt that joltc-sys builds, with
//! Jolt's own compile definitions: shim/CMakeLists.txt reads them from the
//! Jolt target of joltc-sys's sources, configured as joltc-sys configures
//! it (Release, double precision, no interprocedural optimisation). Where
//! those sources are comes from `cargo metadata`, asked for the build's own
//! target platform only.
use std::path::PathBuf;
use std::process::Command;

/// joltc-sys's JoltC folder: the manifest cargo resolved for it, not a
/// guess at a registry folder.
///
/// `--filter-platform TARGET` matters: `cargo build` downloads only the
/// crates of the platform it builds for, while a plain `cargo metadata`
/// resolves every platform's (r-efi, windows-sys, ...) and, `--offline`,
/// fails on the first one never downloaded -- on every machine whose cargo
/// cache is empty (issue 22). Offline, because the outer `cargo build` has
/// fetched everything this platform needs; locked, as that build is.
fn joltc_dir() -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap()).join("Cargo.toml");
    let target = std::env::var("TARGET").expect("cargo sets TARGET for build scripts");
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--offline", "--locked", "--filter-platform"])
        .arg(&target)
        .arg("--manifest-path")
        .arg(&manifest)
        .output()
        .expect("cargo metadata runs");
    assert!(out.status.success(), "cargo metadata failed: {}", String::from_utf8_lossy(&out.stderr));
    let metadata: serde_json::Value = serde_json::from_slice(&out.stdout).expect("cargo metadata's JSON");
    let package = metadata["packages"]
        .as_array()
        .and_then(|packages| packages.iter().find(|p| p["name"] == "joltc-sys"))
        .expect("joltc-sys among the packages cargo metadata lists");
    let manifest_path = PathBuf::from(package["manifest_path"].as_str().expect("its manifest_path"));
    manifest_path.parent().unwrap().join("JoltC")
}

fn main() {
    let joltc = joltc_dir();
    println!("cargo:rerun-if-changed=shim");
    let dst = cmake::Config::new("shim")
        .profile("Release")
        .define("JOLTC_DIR", &joltc)
        .define("DOUBLE_PRECISION", "ON")
        .define("INTERPROCEDURAL_OPTIMIZATION", "OFF")
        .build();
    println!("cargo:rustc-link-search=native={}", dst.join("lib").display());
    println!("cargo:rustc-link-lib=static=sb_jolt_shim");
    println!("cargo:rustc-link-lib=stdc++");
}
