//! The sampling (precomputed-`A⁻¹`) method: for band `l`, fixed directions `p_i`
//! (`i < 2l+1`) and `A_in = Y_ln(p_i)`. The rotated function `g(ω) = f(Rᵀω)` has, at `p_i`,
//! the band-`l` value `c_i = Σ_m f_lm Y_lm(Rᵀp_i)`, so `g_l = A⁻¹ c`; the explicit band matrix is
//! `D_l = A⁻¹ C` with `C_im = Y_lm(Rᵀp_i)`.

use super::{dot, Rotation};
use crate::generated::rotation as tables;
use crate::recurrence::basis_lanes;
use crate::{Real, Sh};

/// A visitor over the stored bands, called once per band `L` with `W = 2L+1` directions
/// (`W3 = 3W` flat components), `A⁻¹` (`WW = W²`, row-major), `NL = (L+1)²`, the basis
/// size that contains band `L`, and `PW ≥ W`, the lane count the directions are evaluated in
/// (`W` rounded up to a multiple of 4 where that pays, see the generator).
pub(crate) trait Band<T: Real> {
    fn band<
        const L: usize,
        const W: usize,
        const W3: usize,
        const WW: usize,
        const NL: usize,
        const PW: usize,
    >(
        &mut self,
        dirs: &[T; W3],
        ainv: &[T; WW],
    );
}

/// Band `L` of the basis at the `W` inverse-rotated directions `q_i = Rᵀ p_i`, all directions
/// at once (lane `i` is direction `i`, so the recurrence runs on vectors of `PW ≥ W` lanes;
/// the padding lanes evaluate `+z` and are dropped): `cols[n][i] = Y_{L, n−L}(q_i)`.
#[inline(always)]
fn rotated_band<
    T: Real,
    const L: usize,
    const W: usize,
    const W3: usize,
    const NL: usize,
    const PW: usize,
>(
    r: &[[T; 3]; 3],
    dirs: &[T; W3],
    cols: &mut [[T; W]; W],
) {
    // Lanes `0..W` from the directions (`W3 = 3W`: `chunks_exact(3)` yields exactly `W`
    // chunks, and the zip stops there), the padding lanes `W..PW` `+z`. Iterating the two
    // exact-size arrays together keeps every access in range without an index check.
    let q = |a: usize| -> [T; PW] {
        let mut out = [if a == 2 { T::ONE } else { T::ZERO }; PW];
        for (o, p) in out.iter_mut().zip(dirs.chunks_exact(3)) {
            *o = r[0][a] * p[0] + r[1][a] * p[1] + r[2][a] * p[2];
        }
        out
    };
    let off = L * L;
    basis_lanes::<T, NL, PW>(q(0), q(1), q(2), |i, v| {
        if let Some(col) = i.checked_sub(off).and_then(|n| cols.get_mut(n)) {
            // The first `W ≤ PW` lanes: the zip over `[T; W]` and `[T; PW]` stops at `W`.
            for (c, &y) in col.iter_mut().zip(&v) {
                *c = y;
            }
        }
    });
}

/// Rotate `C` coefficient vectors sharing the rotated evaluations.
pub(crate) struct Direct<'a, T, const N: usize, const C: usize> {
    pub r: &'a [[T; 3]; 3],
    pub src: &'a [Sh<T, N>; C],
    pub dst: &'a mut [Sh<T, N>; C],
}

impl<T: Real, const N: usize, const C: usize> Band<T> for Direct<'_, T, N, C> {
    #[inline(always)]
    fn band<
        const L: usize,
        const W: usize,
        const W3: usize,
        const WW: usize,
        const NL: usize,
        const PW: usize,
    >(
        &mut self,
        dirs: &[T; W3],
        ainv: &[T; WW],
    ) {
        let off = L * L;
        // cols[n][i] = Y_{L,n−L}(q_i), evaluated once and shared by every channel.
        let mut cols = [[T::ZERO; W]; W];
        rotated_band::<T, L, W, W3, NL, PW>(self.r, dirs, &mut cols);
        for (src, dst) in self.src.iter().zip(self.dst.iter_mut()) {
            // c_i = Σ_n f_n Y_n(q_i): the band at the rotated directions.
            let mut c = [T::ZERO; W];
            for (&a, col) in src.coeffs[off..off + W].iter().zip(&cols) {
                for (s, &y) in c.iter_mut().zip(col) {
                    *s += a * y;
                }
            }
            let g = &mut dst.coeffs[off..off + W];
            for (gn, row) in g.iter_mut().zip(ainv.chunks_exact(W)) {
                *gn = dot(row, &c);
            }
        }
    }
}

/// Write the explicit band matrices `D_l = A⁻¹ C` into `blocks` (band `l` at offset
/// `block_offset(l)`, row-major).
pub(crate) struct Matrix<'a, T> {
    pub r: &'a [[T; 3]; 3],
    pub blocks: &'a mut [T],
}

impl<T: Real> Band<T> for Matrix<'_, T> {
    #[inline(always)]
    fn band<
        const L: usize,
        const W: usize,
        const W3: usize,
        const WW: usize,
        const NL: usize,
        const PW: usize,
    >(
        &mut self,
        dirs: &[T; W3],
        ainv: &[T; WW],
    ) {
        // cols[m][i] = C_im = Y_{L,m−L}(q_i).
        let mut cols = [[T::ZERO; W]; W];
        rotated_band::<T, L, W, W3, NL, PW>(self.r, dirs, &mut cols);
        let off = super::block_offset(L);
        let Some(d) = self.blocks.get_mut(off..off + W * W) else {
            return;
        };
        for (arow, drow) in ainv.chunks_exact(W).zip(d.chunks_exact_mut(W)) {
            for (dm, col) in drow.iter_mut().zip(&cols) {
                *dm = dot(arow, col);
            }
        }
    }
}

impl<T: Real> Rotation<T> {
    /// Run a visitor over the stored bands `2..=min(lmax, MAX_TABLE_L)`.
    #[inline(always)]
    pub(crate) fn for_each_sampled_band<K: Band<T>>(lmax: usize, k: &mut K) {
        tables::for_each_band::<T, K>(lmax, k);
    }
}
