//! Rotation about the z axis: `O(L)` work, one `sin_cos` call.
//!
//! A rotation by `α` about `+z` maps `φ → φ + α`, so `g(ω) = f(Rᵀω)` shifts every azimuth by
//! `−α`. For `m > 0` and `(a, b) = (f_l,m, f_l,−m)` (the `cos mφ` and `sin mφ` functions):
//! `g_l,m = a cos mα − b sin mα`, `g_l,−m = a sin mα + b cos mα`; `g_l0 = f_l0`.
//! `(cos mα, sin mα)` come from powers of `e^{iα}` (one complex multiply per `m`).

use super::Rotation;
use crate::{Error, Math, Real, Sh};

impl<T: Real> Rotation<T> {
    /// Rotate `sh` by `angle` (radians, counter-clockwise seen from `+z`) about the z axis,
    /// with `(sin, cos)` from backend `M`: the same result as
    /// `Rotation::about_z_with::<M>(angle)?.rotate(sh)`, in `O(L)` instead of `O(L³)`.
    ///
    /// `cos mα, sin mα` follow from `(cos α, sin α)` by the complex-power recurrence, whose
    /// rounding error grows like `m·ε` (measured ≤ 3e-15·m in `f64`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] if `angle` is NaN or infinite.
    pub fn rotate_z_with<M: Math<T>, const N: usize>(
        angle: T,
        sh: &Sh<T, N>,
    ) -> Result<Sh<T, N>, Error> {
        if !angle.is_finite() {
            return Err(Error::NonFinite);
        }
        let (s, c) = M::sin_cos(angle);
        Ok(Self::rotate_z_cos_sin(c, s, sh))
    }

    /// [`Rotation::rotate_z_with`] from `(cos α, sin α)` given directly (no trigonometry).
    /// Unchecked: a pair off the unit circle scales band `m` by `|(c, s)|^m`; NaN propagates.
    pub fn rotate_z_cos_sin<const N: usize>(c: T, s: T, sh: &Sh<T, N>) -> Sh<T, N> {
        let lmax = Sh::<T, N>::L;
        let mut out = *sh;
        let (mut cm, mut sm) = (T::ONE, T::ZERO);
        for m in 1..=lmax {
            (cm, sm) = (cm * c - sm * s, cm * s + sm * c);
            for l in m..=lmax {
                let (ip, im) = (l * (l + 1) + m, l * (l + 1) - m);
                let (a, b) = (sh.coeffs[ip], sh.coeffs[im]);
                out.coeffs[ip] = a * cm - b * sm;
                out.coeffs[im] = a * sm + b * cm;
            }
        }
        out
    }
}
