//! Evaluation of the real SH basis and of coefficient vectors at a direction.

use crate::generated::eval as unrolled;
use crate::{recurrence, Direction, Real, Sh};

/// Write every `Y_lm(d)`, `l ≤ L`, into `out` (`N = (L+1)²`, index `l(l+1)+m`).
///
/// Cartesian and trigonometry-free: `Y_l^{±m}(d) = Q̄_l^m(z)·(Re, Im)(x + i y)^m` with the fully
/// normalised recurrence of the crate docs. `L ≤ 8` runs generated straight-line code, each polynomial written homogeneously in `z²`
/// and `ρ² = x² + y²` (no cancellation near the poles, and a rounding of `|d|` only scales
/// `Y_lm` by `(1+δ)^l`); larger `L` run the recurrence as a loop over a table computed at
/// compile time for that `L`, each band one vector step over `m`. Values at the poles are exact zeros for every `m ≠ 0`.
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
