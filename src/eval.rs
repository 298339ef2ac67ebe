//! Evaluation of the real SH basis and of coefficient vectors at a direction.

mod sse;

use crate::generated::eval as unrolled;
use crate::{recurrence, Direction, Real, Sh};

/// Write every `Y_lm(d)`, `l ≤ L`, into `out` (`N = (L+1)²`, index `l(l+1)+m`).
///
/// Cartesian and trigonometry-free: `Y_l^{±m}(d) = Q̄_l^m(z)·(Re, Im)(x + i y)^m` with the fully
/// normalised recurrence of the crate docs. `L ≤ 8` is homogeneous: generated straight-line
/// code, each polynomial written homogeneously in `z²` and `ρ² = x² + y²` (no cancellation
/// near the poles, and a rounding of `|d|` only scales `Y_lm` by `(1+δ)^l`) — in `f32` on
/// x86-64 at `L = 4` the same polynomials by an SSE kernel that builds the outputs four a
/// register in their own order (`eval/sse.rs`; 0.66–0.69× the generated code's time), and in
/// `f32` on targets with 4-lane vectors, from `L = 5`, by the banded recurrence below with its
/// `Q̄_{l−2}` term carried on `x² + y² + z²` (on x86-64 processors with AVX2 by the 8-column
/// copy named below, picked at run time: the same bits wherever `x² + y² + z²` is finite, in
/// about 0.8× the time); larger `L` run the recurrence as a loop over a table computed at
/// compile time for that `L`, each band one vector step over `m` (in `f32` on x86-64
/// processors with AVX2, for `9 ≤ L ≤ 24`, a copy written for 8-column registers, picked at
/// run time: the same bits in about half the time). Values at the poles are exact zeros for
/// every `m ≠ 0`.
///
/// Accuracy (tested against an independent 60-digit reference at the exact input): at most
/// `ε·(l+1)²·√((2l+1)/4π)` per band for every supported `l`, and in absolute terms ≤ 2e-13 in
/// `f64` for `L ≤ 32` and ≤ 4e-7 in `f32` for `L ≤ 4` (see the README's accuracy table).
#[inline]
pub fn basis_into<T: Real, const N: usize>(d: Direction<T>, out: &mut [T; N]) {
    let _ = Sh::<T, N>::L;
    let (x, y, z) = (d.x(), d.y(), d.z());
    macro_rules! unrolled {
        ($($l:literal => $f:ident),*) => {
            match N {
                $( n if n == ($l + 1) * ($l + 1) => {
                    if let Ok(o) = <&mut [T; ($l + 1) * ($l + 1)]>::try_from(&mut out[..]) {
                        unrolled::$f(x, y, z, o);
                    }
                } )*
                _ => recurrence::basis(x, y, z, out),
            }
        };
    }
    // `f32`, `L = 4`, x86-64: the SSE kernel of `sse.rs` (73 instructions against the
    // generated code's 129; see there). `as_f32s_mut` folds to a constant.
    if N == 25 {
        if let Some(o) = T::as_f32s_mut(out).and_then(|o| <&mut [f32; 25]>::try_from(o).ok()) {
            let f = |v: T| v.to_f64() as f32;
            if sse::basis_l4(f(x), f(y), f(z), o) {
                return;
            }
        }
    }
    // `f32`, `5 ≤ L ≤ 8`, on targets with 4-lane `f32` vectors: the banded recurrence with
    // the `Q̄_{l−2}` term carried on `x² + y² + z²` (homogeneous like the generated code, see
    // `recurrence::basis_homogeneous`): 270 against 645 instructions at `L = 8` on x86-64,
    // 2.5× the floor against 5.8×; f32 error 1.5e-6 at `L = 8` against 8.4e-7, within the
    // per-band bound. At `L ≤ 4` it is no faster and misses the 4e-7 bar (5.3e-7 at `L = 4`).
    // On x86-64 with AVX2 its 8-column copy in `recurrence/avx2.rs` runs instead (155
    // instructions against 268 at `L = 8`, the same bits in about 0.8× the time).
    // Without such vectors (the Cortex-M4F) every lane is an instruction and the chunks compute
    // up to 3 unused lanes per band, so the generated code stays there, and for `f64`.
    if crate::real::SIMD_FLOATS && core::mem::size_of::<T>() == 4 && (36..=81).contains(&N) {
        return recurrence::basis_homogeneous(x, y, z, out);
    }
    unrolled!(0 => basis_l0, 1 => basis_l1, 2 => basis_l2, 3 => basis_l3, 4 => basis_l4,
              5 => basis_l5, 6 => basis_l6, 7 => basis_l7, 8 => basis_l8);
}

impl<T: Real, const N: usize> Sh<T, N> {
    /// The basis at `d`: the coefficient vector whose entries are `Y_lm(d)`.
    ///
    /// This is also the projection of a unit-weight delta at `d`, and
    /// `Sh::basis(a).dot(&Sh::basis(b)) = Σ_l (2l+1)/(4π)·P_l(a·b)` (the addition theorem).
    #[inline]
    pub fn basis(d: Direction<T>) -> Self {
        let mut s = Self::zero();
        basis_into(d, &mut s.coeffs);
        s
    }

    /// Evaluate the function `f(d) = Σ_lm a_lm Y_lm(d)`.
    #[inline]
    pub fn eval(&self, d: Direction<T>) -> T {
        Self::basis(d).dot(self)
    }
}
