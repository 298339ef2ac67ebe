//! Picks the memory map of the board each target runs on and links the runtime's script.
//! The map goes to `OUT_DIR` (never the crate root, where the linker would find a stale one
//! first).
use std::{env, fs, path::PathBuf};

fn main() {
    let target = env::var("TARGET").unwrap();
    let map = match target.as_str() {
        "thumbv7em-none-eabihf" => "mps2-an386.x",
        "thumbv6m-none-eabi" => "microbit.x",
        t if t.starts_with("riscv32") => "sifive_e.x",
        _ => return, // host builds (clippy, fmt) need no linker script
    };
    let out = PathBuf::from(env::var("OUT_DIR").unwrap());
    fs::copy(PathBuf::from("memory").join(map), out.join("memory.x")).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    if target.starts_with("riscv") {
        // riscv-rt's link.x expects the map (with its REGION_* aliases) as a separate script.
        println!("cargo:rustc-link-arg=-Tmemory.x");
    }
    println!("cargo:rustc-link-arg=-Tlink.x");
    if target.starts_with("thumb") {
        // defmt's sections and symbols; harmless in binaries that log nothing.
        println!("cargo:rustc-link-arg-tests=-Tdefmt.x");
    }
    println!("cargo:rerun-if-changed=memory");
    println!("cargo:rerun-if-changed=build.rs");
}
