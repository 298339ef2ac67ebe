//! Generated sources (see `codegen/`); `tests/generated.rs` checks they are up to date.
//! Generated text is compared byte for byte with the generator's output: keep rustfmt off it.
#[rustfmt::skip]
pub(crate) mod eval;
#[rustfmt::skip]
pub(crate) mod rotation;
#[rustfmt::skip]
pub(crate) mod zxzxz;
