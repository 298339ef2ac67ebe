//! Generated sources (see `codegen/`); `tests/generated.rs` checks they are up to date.
pub(crate) mod eval;
