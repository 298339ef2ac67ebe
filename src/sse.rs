//! The lane helpers the x86-64 SSE kernels share (`eval/sse.rs`, `rotation/zxzxz_sse.rs`).
//!
//! Safe functions with `#[target_feature(enable = "sse2")]`; the module is compiled only where
//! SSE2 is enabled, so every caller inside the kernels may call them.

use core::arch::x86_64::{__m128, _mm_cvtss_f32, _mm_movehl_ps, _mm_setr_ps, _mm_shuffle_ps};

/// The register `[a0, a1, a2, a3]` (a constant folds to one load).
#[inline]
#[target_feature(enable = "sse2")]
pub(crate) fn vector(a: [f32; 4]) -> __m128 {
    _mm_setr_ps(a[0], a[1], a[2], a[3])
}

/// The four lanes of `v`; written to consecutive memory they merge into one `movups`.
#[inline]
#[target_feature(enable = "sse2")]
pub(crate) fn lanes(v: __m128) -> [f32; 4] {
    [
        _mm_cvtss_f32(v),
        _mm_cvtss_f32(_mm_shuffle_ps::<0b01>(v, v)),
        _mm_cvtss_f32(_mm_movehl_ps(v, v)),
        _mm_cvtss_f32(_mm_shuffle_ps::<0b11>(v, v)),
    ]
}

/// The `_mm_shuffle_ps` selector taking lanes `a, b` of the first operand and `c, d` of the
/// second into lanes 0–3.
pub(crate) const fn pick(a: i32, b: i32, c: i32, d: i32) -> i32 {
    a | (b << 2) | (c << 4) | (d << 6)
}
