//! Math backends: the few transcendental functions the kernel needs, chosen per use at the type
//! level.
//!
//! Evaluating SH from a unit direction needs no math function at all (real SH are polynomials
//! in x, y, z). A backend is needed only to normalise a direction, to build one from angles,
//! for Z rotations, for the closed forms of analytic lights, and for windows.
//!
//! | backend | feature | precision | types |
//! |---|---|---|---|
//! | `Libm` | `libm` (default) | correctly rounded `sqrt`, ≤ 1 ulp elsewhere | `f32`, `f64` |
//! | `Micromath<NEWTON>` | `micromath` | `sqrt`/`inv_sqrt`: about 5 % raw, each Newton step squares the error; `sin`/`cos` ≈ 2e-3 | `f32` (its `f64` delegates to libm) |
//!
//! Both can be enabled at once and used side by side in one binary: every function that needs
//! a backend takes it as a type parameter `M: Math<T>`, with [`DefaultMath`] (libm when enabled)
//! for the shorthand forms. The backends call their crates' functions explicitly (never the
//! `F32Ext` methods, which `std` would silently shadow), so precision never depends on what
//! else is linked.

#[cfg(not(any(feature = "libm", feature = "micromath")))]
compile_error!("shkernel needs a math backend: enable the `libm` feature (default) or `micromath`");

use crate::Real;

/// A math backend for the scalar type `T`.
///
/// Every function takes and returns `T`; domains follow IEEE conventions (`sqrt` of a negative
/// number is NaN). The kernel only calls these with arguments it has checked.
pub trait Math<T: Real>: 'static {
    /// A short name for reports.
    const NAME: &'static str;
    /// `√x`.
    fn sqrt(x: T) -> T;
    /// `1/√x`.
    fn inv_sqrt(x: T) -> T {
        T::ONE / Self::sqrt(x)
    }
    /// `(sin x, cos x)`.
    fn sin_cos(x: T) -> (T, T);
    /// `atan2(y, x)` in `(−π, π]`.
    fn atan2(y: T, x: T) -> T;
    /// `acos x` for `x ∈ [−1, 1]`.
    fn acos(x: T) -> T;
    /// `eˣ`.
    fn exp(x: T) -> T;
    /// `ln x`.
    fn ln(x: T) -> T;
}

/// The accurate backend: the `libm` crate (a port of musl's libm).
#[cfg(feature = "libm")]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Libm;

#[cfg(feature = "libm")]
impl Math<f32> for Libm {
    const NAME: &'static str = "libm";
    #[inline]
    fn sqrt(x: f32) -> f32 {
        libm::sqrtf(x)
    }
    #[inline]
    fn sin_cos(x: f32) -> (f32, f32) {
        libm::sincosf(x)
    }
    #[inline]
    fn atan2(y: f32, x: f32) -> f32 {
        libm::atan2f(y, x)
    }
    #[inline]
    fn acos(x: f32) -> f32 {
        libm::acosf(x)
    }
    #[inline]
    fn exp(x: f32) -> f32 {
        libm::expf(x)
    }
    #[inline]
    fn ln(x: f32) -> f32 {
        libm::logf(x)
    }
}

#[cfg(feature = "libm")]
impl Math<f64> for Libm {
    const NAME: &'static str = "libm";
    #[inline]
    fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }
    #[inline]
    fn sin_cos(x: f64) -> (f64, f64) {
        libm::sincos(x)
    }
    #[inline]
    fn atan2(y: f64, x: f64) -> f64 {
        libm::atan2(y, x)
    }
    #[inline]
    fn acos(x: f64) -> f64 {
        libm::acos(x)
    }
    #[inline]
    fn exp(x: f64) -> f64 {
        libm::exp(x)
    }
    #[inline]
    fn ln(x: f64) -> f64 {
        libm::log(x)
    }
}

/// The fast approximate backend: the `micromath` crate, with `NEWTON` Newton–Raphson steps on
/// its inverse square root.
///
/// micromath's `inv_sqrt` is a bit-trick estimate good to about 5 %; each Newton step
/// `y ← y·(3 − x·y²)/2` roughly squares the relative error (5 % → 0.4 % → 2e-5 → f32 rounding),
/// so `NEWTON` is the speed/accuracy dial: `Micromath<0>` is the raw crate, `Micromath<2>`
/// (the default) is good to about 2e-5, `Micromath<3>` to a few ulp. `sqrt(x)` is `x·inv_sqrt(x)`.
/// Trigonometry is micromath's (about 2e-3 absolute).
///
/// For `f64` this backend delegates to libm (`f64` always uses libm), so it is available for
/// `f64` only when the `libm` feature is on as well.
#[cfg(feature = "micromath")]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Micromath<const NEWTON: u32 = 2>;

#[cfg(feature = "micromath")]
impl<const NEWTON: u32> Math<f32> for Micromath<NEWTON> {
    const NAME: &'static str = match NEWTON {
        0 => "micromath",
        1 => "micromath+1N",
        2 => "micromath+2N",
        3 => "micromath+3N",
        _ => "micromath+nN",
    };
    #[inline]
    fn sqrt(x: f32) -> f32 {
        if x == 0.0 || x == f32::INFINITY {
            return x;
        }
        x * Self::inv_sqrt(x)
    }
    #[inline]
    fn inv_sqrt(x: f32) -> f32 {
        let mut y = micromath::F32(x).invsqrt().0;
        let mut k = 0;
        while k < NEWTON {
            y = y * (1.5 - 0.5 * x * y * y);
            k += 1;
        }
        y
    }
    #[inline]
    fn sin_cos(x: f32) -> (f32, f32) {
        // micromath reduces x/2π with `t − (0.25 + floor(t + 0.25))`: once the ulp of t passes
        // 0.25 (|x| ≳ 2^21·2π ≈ 1.3e7) the 0.25 is lost and both results collapse to 0 (so a
        // direction from angles became a zero vector), and once `floor`'s `as i32` saturates
        // (|x| ≳ 1.3e10) they leave [−1, 1] and reach ±inf/NaN. Reducing to one turn first
        // with micromath's exact `fract` of the same x/2π changes nothing else: that rounding
        // is micromath's own, and at |x| ≥ 1e6 the f32 angle is itself uncertain by ≥ 0.03 rad.
        let x = if x.abs() >= 1.0e6 {
            micromath::F32(x * (0.5 / core::f32::consts::PI)).fract().0
                * (2.0 * core::f32::consts::PI)
        } else {
            x
        };
        let (s, c) = micromath::F32(x).sin_cos();
        (s.0, c.0)
    }
    #[inline]
    fn atan2(y: f32, x: f32) -> f32 {
        micromath::F32(y).atan2(micromath::F32(x)).0
    }
    #[inline]
    fn acos(x: f32) -> f32 {
        // `F32::acos` is crate-private; the trait function, called by path, is the same code.
        <f32 as micromath::F32Ext>::acos(x)
    }
    #[inline]
    fn exp(x: f32) -> f32 {
        micromath::F32(x).exp().0
    }
    #[inline]
    fn ln(x: f32) -> f32 {
        micromath::F32(x).ln().0
    }
}

#[cfg(all(feature = "micromath", feature = "libm"))]
impl<const NEWTON: u32> Math<f64> for Micromath<NEWTON> {
    const NAME: &'static str = "libm";
    #[inline]
    fn sqrt(x: f64) -> f64 {
        <Libm as Math<f64>>::sqrt(x)
    }
    #[inline]
    fn sin_cos(x: f64) -> (f64, f64) {
        <Libm as Math<f64>>::sin_cos(x)
    }
    #[inline]
    fn atan2(y: f64, x: f64) -> f64 {
        <Libm as Math<f64>>::atan2(y, x)
    }
    #[inline]
    fn acos(x: f64) -> f64 {
        <Libm as Math<f64>>::acos(x)
    }
    #[inline]
    fn exp(x: f64) -> f64 {
        <Libm as Math<f64>>::exp(x)
    }
    #[inline]
    fn ln(x: f64) -> f64 {
        <Libm as Math<f64>>::ln(x)
    }
}

/// The `f32` backend used by the shorthand APIs: [`Libm`] when the `libm` feature is on,
/// otherwise `Micromath` with its default two Newton steps. Generic code names it
/// [`Real::DefaultMath`].
#[cfg(feature = "libm")]
pub type DefaultMath = Libm;
/// The `f32` backend used by the shorthand APIs: `Libm` when the `libm` feature is on,
/// otherwise `Micromath` with its default two Newton steps. Generic code names it
/// [`Real::DefaultMath`].
#[cfg(all(feature = "micromath", not(feature = "libm")))]
pub type DefaultMath = Micromath;

#[cfg(test)]
mod tests {
    #[allow(unused_imports)]
    use super::*;

    #[cfg(feature = "micromath")]
    #[test]
    fn newton_steps_tighten_micromath_inv_sqrt() {
        // Measure the max relative error of inv_sqrt over [1e-30, 1e30] for 0..=3 steps and
        // check each step improves it, ending near f32 rounding (3 steps: 2 ulp budget).
        fn worst<M: Math<f32>>() -> f64 {
            let mut w = 0.0f64;
            let mut x = 1e-30f32;
            while x < 1e30 {
                let exact = 1.0 / (x as f64).sqrt();
                w = w.max(((M::inv_sqrt(x) as f64) - exact).abs() / exact);
                x *= 1.0137;
            }
            w
        }
        let e = [
            worst::<Micromath<0>>(),
            worst::<Micromath<1>>(),
            worst::<Micromath<2>>(),
            worst::<Micromath<3>>(),
        ];
        assert!(e[0] < 0.05 && e[0] > 1e-3, "{e:?}");
        assert!(e[1] < 0.6 * e[0] && e[1] < 6e-3, "{e:?}");
        assert!(e[2] < 1e-4, "{e:?}");
        assert!(e[3] < 2.5e-7, "{e:?}");
    }
}
