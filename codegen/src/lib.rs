//! Generators for shkernel's generated sources. Each generator is a pure function returning the
//! file's text, so `cargo test` (tests/generated.rs in the main crate) can regenerate every file
//! and compare it with the committed one; `cargo run -p shkernel-codegen` rewrites them.
//!
//! Determinism: the generators use only IEEE-754 arithmetic and `f64::sqrt` (correctly
//! rounded on every platform) and format numbers with Rust's shortest round-trip printing, so
//! the output is bit-identical on every machine.

pub mod dd;
pub mod eval;
pub mod rotation;
pub mod zxzxz;

/// Every generated file: (path relative to the repository root, contents).
pub fn outputs() -> Vec<(&'static str, String)> {
    vec![
        ("src/generated/eval.rs", eval::source(eval::MAX_UNROLLED_L)),
        ("src/generated/rotation.rs", rotation::source()),
        ("src/generated/zxzxz.rs", zxzxz::source()),
    ]
}
