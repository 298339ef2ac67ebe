//! Conversions between this crate's basis and the other real and complex conventions.
//!
//! This crate: orthonormal real SH **without** the Condon–Shortley phase (Wikipedia's table,
//! three.js, sphericart, Ramamoorthi–Hanrahan): `Y_1,−1 = +√(3/4π)·y`, `Y_1,0 = +√(3/4π)·z`,
//! `Y_1,1 = +√(3/4π)·x`.
//!
//! google/spherical-harmonics, DirectXMath and Filament include the phase:
//! `Y_lm(CS) = (−1)^|m|·Y_lm(ours)` for both the `m` and the `−m` functions, so converting a
//! coefficient vector either way flips the sign of every odd-`|m|` coefficient (an involution).

use crate::{Real, Sh};

impl<T: Real, const N: usize> Sh<T, N> {
    /// Coefficients in the real Condon–Shortley basis of google/spherical-harmonics,
    /// DirectXMath (`XMSH*`) and Filament: `a_lm(CS) = (−1)^|m| a_lm`. Exact (sign flips only).
    #[inline]
    pub fn to_condon_shortley(&self) -> Self {
        let mut out = *self;
        for (l, band) in out.bands_mut() {
            for (j, a) in band.iter_mut().enumerate() {
                // j = m + l, so |m| is odd exactly when j + l is odd.
                if (j + l) % 2 == 1 {
                    *a = -*a;
                }
            }
        }
        out
    }

    /// Coefficients given in the Condon–Shortley real basis, converted to this crate's basis
    /// (the same sign flips; exact).
    #[inline]
    pub fn from_condon_shortley(cs: &Self) -> Self {
        cs.to_condon_shortley()
    }
}
