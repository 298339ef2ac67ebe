//! The memory map of the Arm board the probe is built for (the probes are measured, not run);
//! the band limit comes from `PROBE_L`.
use std::{env, fs, path::PathBuf};

fn main() {
    let target = env::var("TARGET").unwrap();
    let map = match target.as_str() {
        "thumbv7em-none-eabihf" => "mps2-an386.x",
        "thumbv6m-none-eabi" => "microbit.x",
        _ => return,
    };
    let out = PathBuf::from(env::var("OUT_DIR").unwrap());
    fs::copy(PathBuf::from("../memory").join(map), out.join("memory.x")).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-link-arg=-Tlink.x");
    println!("cargo:rerun-if-changed=../memory");
    println!("cargo:rerun-if-env-changed=PROBE_L");
}
