//! The scalar types the kernel is generic over: `f32` and `f64` (`f64` with the `libm` feature).
//!
//! [`Real`] carries only what `core` offers without a math library (arithmetic, comparisons,
//! bit manipulation). Anything that needs `sqrt`, trigonometry or `exp` goes through a
//! [`Math`](crate::Math) backend, so the precision of a result never depends on what else is
//! linked into the binary.

use core::fmt::{Debug, Display};
use core::iter::Sum;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A floating-point scalar: implemented for `f32` and `f64` only (sealed).
///
/// Constants taken from `f64` sources (tables, closed forms) are converted with
/// [`Real::from_f64`], which rounds to nearest, so every constant is correct to the last bit of
/// the target type.
pub trait Real:
    sealed::Sealed
    + Copy
    + Default
    + PartialEq
    + PartialOrd
    + Debug
    + Display
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Sum
{
    /// `0`.
    const ZERO: Self;
    /// `1`.
    const ONE: Self;
    /// `2`.
    const TWO: Self;
    /// `0.5`.
    const HALF: Self;
    /// π, correctly rounded.
    const PI: Self;
    /// Machine epsilon (the gap between 1 and the next larger number).
    const EPSILON: Self;
    /// The largest finite value.
    const MAX: Self;
    /// The smallest positive normal value.
    const MIN_POSITIVE: Self;
    /// The largest band limit `L` this precision supports (checked at compile time by
    /// [`Sh`](crate::Sh)). The bound is where the evaluation, projection and rotation tests have
    /// shown the documented accuracy, not where the arithmetic breaks.
    const MAX_L: usize;
    /// Mantissa digits including the implicit bit (24 or 53).
    const MANTISSA_DIGITS: u32;
    /// A short name for reports: `"f32"` or `"f64"`.
    const NAME: &'static str;
    /// The backend the shorthand APIs use for this type: `Libm` when the `libm`
    /// feature is on; for `f32` with only `micromath`, `Micromath`.
    /// (`f64` always uses libm, so `f64` is a `Real` only with the `libm` feature.)
    type DefaultMath: crate::Math<Self>;

    /// Round an `f64` to this type (round to nearest).
    fn from_f64(x: f64) -> Self;
    /// Widen to `f64` (exact).
    fn to_f64(self) -> f64;
    /// Convert an integer, rounding to nearest.
    fn from_usize(n: usize) -> Self {
        Self::from_f64(n as f64)
    }
    /// `|self|`.
    fn abs(self) -> Self;
    /// Neither infinite nor NaN.
    fn is_finite(self) -> bool;
    /// Is NaN.
    fn is_nan(self) -> bool;
    /// The larger of two numbers (NaN-ignoring, as `f32::max`).
    fn max(self, other: Self) -> Self;
    /// The smaller of two numbers (NaN-ignoring, as `f32::min`).
    fn min(self, other: Self) -> Self;
    /// `self · 2^e`, exact whenever the result is a normal number (done in steps so that
    /// neither the factor nor an intermediate overflows).
    fn scale_pow2(self, e: i32) -> Self;
    /// `2^k`, exact, for `k` in the normal exponent range (`−126 ≤ k ≤ 127` in `f32`,
    /// `−1022 ≤ k ≤ 1023` in `f64`); outside it the bits are meaningless (no panic).
    fn pow2(k: i32) -> Self;
    /// The binary exponent `e` with `2^e ≤ |self| < 2^(e+1)`, for any finite non-zero value
    /// including subnormals.
    fn exponent(self) -> i32;
    /// Select the table of this precision from a pair generated in both precisions: the
    /// unused one is dropped by the optimiser, so a binary carries only the tables it reads.
    fn pick<'a, const K: usize>(f32s: &'a [f32; K], f64s: &'a [f64; K]) -> &'a [Self; K];
    /// `Some(s)` when `Self` is `f32`, else `None`: the entry to kernels written for `f32`
    /// lanes only (the x86-64 ZXZXZ kernel); folds to a constant.
    fn as_f32s(s: &[Self]) -> Option<&[f32]>;
    /// [`Real::as_f32s`] for a mutable slice.
    fn as_f32s_mut(s: &mut [Self]) -> Option<&mut [f32]>;
}

/// Whether every value is finite, by one comparison: `v − v` is `+0` for a finite `v` and NaN
/// for ±inf or NaN, and NaN survives the sum. Cheaper than a bit test per value where each test
/// costs a branch (a Cortex-M4F spends about 14 bytes of code per `is_finite`).
#[inline(always)]
#[allow(clippy::eq_op)] // `v − v` is the point: zero, or NaN for a non-finite `v`.
pub(crate) fn all_finite<T: Real>(values: impl IntoIterator<Item = T>) -> bool {
    values.into_iter().fold(T::ZERO, |s, v| s + (v - v)) == T::ZERO
}

macro_rules! choose {
    (first, $a:tt, $b:tt) => {
        $a
    };
    (second, $a:tt, $b:tt) => {
        $b
    };
}

macro_rules! impl_real {
    ($t:ident, $dm:ty, $bits:ty, $mant:expr, $max_l:expr, $bias:expr, $min_exp:expr, $pick:ident) => {
        impl Real for $t {
            type DefaultMath = $dm;
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const HALF: Self = 0.5;
            const PI: Self = core::$t::consts::PI;
            const EPSILON: Self = $t::EPSILON;
            const MAX: Self = $t::MAX;
            const MIN_POSITIVE: Self = $t::MIN_POSITIVE;
            const MAX_L: usize = $max_l;
            const MANTISSA_DIGITS: u32 = $t::MANTISSA_DIGITS;
            const NAME: &'static str = stringify!($t);

            #[inline(always)]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn abs(self) -> Self {
                $t::abs(self)
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                $t::is_finite(self)
            }
            #[inline(always)]
            fn is_nan(self) -> bool {
                $t::is_nan(self)
            }
            // Compare-and-select with `f32::max`'s NaN rule (a NaN argument yields the other)
            // rather than `f32::max` itself, which is a library call (`fmaxf`, `fminf`) on cores
            // without a min/max instruction such as the Cortex-M4F.
            #[inline(always)]
            fn max(self, other: Self) -> Self {
                if self > other || other.is_nan() {
                    self
                } else {
                    other
                }
            }
            #[inline(always)]
            fn min(self, other: Self) -> Self {
                if self < other || other.is_nan() {
                    self
                } else {
                    other
                }
            }
            #[inline]
            fn scale_pow2(self, e: i32) -> Self {
                // 2^k is exact for k in the normal exponent range; larger |e| in two or three
                // steps so no factor overflows or underflows on its own.
                let max_step: i32 = $bias;
                let mut v = self;
                let mut e = e;
                while e != 0 {
                    let step = if e > max_step {
                        max_step
                    } else if e < 1 - max_step {
                        1 - max_step
                    } else {
                        e
                    };
                    v *= Self::pow2(step);
                    e -= step;
                }
                v
            }
            #[inline(always)]
            fn pow2(k: i32) -> Self {
                $t::from_bits(((k + $bias) as $bits) << ($mant - 1))
            }
            #[inline]
            fn exponent(self) -> i32 {
                let bits = self.abs().to_bits();
                let biased = (bits >> ($mant - 1)) as i32;
                if biased != 0 {
                    biased - $bias
                } else {
                    // Subnormal: value = frac · 2^(min_exp − mant + 1); locate its top bit.
                    let frac = bits & ((1 << ($mant - 1)) - 1);
                    let top = (<$bits>::BITS - 1 - frac.leading_zeros()) as i32;
                    $min_exp - ($mant - 1) + top
                }
            }
            #[inline(always)]
            fn pick<'a, const K: usize>(f32s: &'a [f32; K], f64s: &'a [f64; K]) -> &'a [Self; K] {
                let _ = (f32s, f64s);
                choose!($pick, f32s, f64s)
            }
            #[inline(always)]
            fn as_f32s(s: &[Self]) -> Option<&[f32]> {
                choose!($pick, { Some(s) }, {
                    {
                        let _ = s;
                        None
                    }
                })
            }
            #[inline(always)]
            fn as_f32s_mut(s: &mut [Self]) -> Option<&mut [f32]> {
                choose!($pick, { Some(s) }, {
                    {
                        let _ = s;
                        None
                    }
                })
            }
        }
    };
}

impl_real!(f32, crate::DefaultMath, u32, 24, 64, 127, -126, first);
#[cfg(feature = "libm")]
impl_real!(f64, crate::Libm, u64, 53, 64, 1023, -1022, second);

/// Whether the target has 128-bit SIMD floats (SSE2, NEON, WebAssembly SIMD): 4 `f32` lanes per
/// register. Kernels that compute whole 4-lane chunks (and discard unused lanes) choose their
/// form by it; without SIMD (Cortex-M, RISC-V) every lane is an instruction.
pub(crate) const SIMD_FLOATS: bool = cfg!(any(
    target_feature = "sse2",
    target_feature = "neon",
    target_feature = "simd128"
));

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponent_matches_definition_across_range() {
        for &v in &[
            1.0f32,
            1.5,
            2.0,
            3.0e38,
            f32::MAX,
            1e-38,
            f32::MIN_POSITIVE,
            1e-45,
            1e-40,
        ] {
            let e = v.exponent();
            let lo = 1.0f64 * 2f64.powi(e);
            assert!(lo <= v as f64 && (v as f64) < 2.0 * lo, "{v} {e}");
        }
        for &v in &[1.0f64, f64::MAX, f64::MIN_POSITIVE, 5e-324, 1e-310, 1e300] {
            let e = v.exponent();
            let lo = 2f64.powi(e.max(-1022)) * if e < -1022 { 2f64.powi(e + 1022) } else { 1.0 };
            assert!(lo <= v && v < 2.0 * lo, "{v} {e}");
        }
    }

    #[test]
    fn scale_pow2_is_exact_over_the_range() {
        assert_eq!(1e-45f32.scale_pow2(149), 1.0);
        assert_eq!(f32::MAX.scale_pow2(-127), f32::MAX / 2f32.powi(127));
        assert_eq!(5e-324f64.scale_pow2(1074), 1.0);
        assert_eq!(1.0f64.scale_pow2(-1074), 5e-324);
        assert_eq!(3.0f64.scale_pow2(-1000).scale_pow2(1000), 3.0);
        assert_eq!(3.0f32.scale_pow2(200), f32::INFINITY);
    }

    #[test]
    fn pow2_is_exact_over_the_normal_range() {
        // powi of 2 is exact in f64 over this range, and every 2^k here is an f32 / f64 normal.
        for k in -126..=127 {
            assert_eq!(<f32 as Real>::pow2(k) as f64, 2f64.powi(k), "{k}");
        }
        for k in -1022..=1023 {
            assert_eq!(<f64 as Real>::pow2(k), 2f64.powi(k), "{k}");
        }
    }

    #[test]
    fn all_finite_is_the_conjunction_of_is_finite() {
        let specials = [
            0.0f32,
            -0.0,
            1.0,
            f32::MAX,
            -f32::MAX,
            1e-45,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        for &a in &specials {
            for &b in &specials {
                let v = [a, 0.5, b];
                assert_eq!(
                    super::all_finite(v),
                    v.iter().all(|x| x.is_finite()),
                    "{a} {b}"
                );
                let w = v.map(f64::from);
                assert_eq!(super::all_finite(w), w.iter().all(|x| x.is_finite()));
            }
        }
        assert!(super::all_finite::<f32>([]));
    }

    #[test]
    fn max_min_follow_the_std_nan_rule() {
        // Equal, or both NaN (the rule: a NaN argument yields the other one).
        fn same<T: Real>(a: T, b: T) -> bool {
            a == b || (a.is_nan() && b.is_nan())
        }
        let vals = [
            -2.0f32,
            -0.5,
            0.0,
            1.0,
            3.5,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        for &a in &vals {
            for &b in &vals {
                assert!(same(Real::max(a, b), a.max(b)), "max {a} {b}");
                assert!(same(Real::min(a, b), a.min(b)), "min {a} {b}");
                let (a, b) = (a as f64, b as f64);
                assert!(same(Real::max(a, b), a.max(b)), "max {a} {b}");
                assert!(same(Real::min(a, b), a.min(b)), "min {a} {b}");
            }
        }
    }
}
