//! Builds the C++ shim (shim/) against the Jolt that joltc-sys builds, with
//! Jolt's own compile definitions: shim/CMakeLists.txt reads them from the
//! Jolt target of joltc-sys's sources, configured as joltc-sys configures
//! it (Release, double precision, no interprocedural optimisation). Where
//! those sources are comes from `cargo metadata`.
use std::path::PathBuf;
use std::process::Command;

/// joltc-sys's JoltC folder: the manifest cargo resolved for it, not a
/// guess at a registry folder.
fn joltc_dir() -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap()).join("Cargo.toml");
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--offline", "--manifest-path"])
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
