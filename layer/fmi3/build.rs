//! Writes the C declarations of `src/abi.rs` (the standard's function types as Rust sees
//! them) with cbindgen, so tests can compile them against the standard's own headers.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap());
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap());
    println!("cargo:rerun-if-changed=src/abi.rs");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    let mut config = cbindgen::Config::from_file(manifest.join("cbindgen.toml"))
        .unwrap_or_else(|e| panic!("cbindgen.toml: {e}"));
    // cbindgen writes only what exported functions reach; the function types are the point
    // of this header, so every `pub type …Fn` of abi.rs is named explicitly.
    let abi = std::fs::read_to_string(manifest.join("src/abi.rs")).expect("read src/abi.rs");
    config.export.include = abi
        .lines()
        .filter_map(|l| l.strip_prefix("pub type "))
        .filter_map(|l| l.split([' ', '=']).next())
        .filter(|name| name.ends_with("Fn"))
        .map(str::to_string)
        .collect();
    cbindgen::Builder::new()
        .with_config(config)
        .with_src(manifest.join("src/abi.rs"))
        .generate()
        .unwrap_or_else(|e| panic!("cbindgen on src/abi.rs: {e}"))
        .write_to_file(out.join("fmi3_abi.h"));
}
