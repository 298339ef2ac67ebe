//! Complex spherical harmonics and real ↔ complex coefficient conversion.
//!
//! Convention (quantum mechanics, mpmath `spherharm`, SciPy): `Y_l^m(θ, φ) = N_l^m
//! P_l^m(cos θ) e^{imφ}`, `N_l^m = √((2l+1)/(4π)·(l−m)!/(l+m)!)`, where `P_l^m` **includes** the
//! Condon–Shortley phase `(−1)^m`; hence `Y_l^{−m} = (−1)^m conj(Y_l^m)`.
//!
//! With this crate's real basis `R_lm` (no phase), for `m > 0`:
//! `Y_l^m = (−1)^m (R_l,m + i R_l,−m)/√2`, `Y_l^{−m} = (R_l,m − i R_l,−m)/√2`, `Y_l^0 = R_l0`.
//! A real function `f = Σ a_lm R_lm = Σ c_lm Y_l^m` then has
//! `c_l^m = (−1)^m (a_l,m − i a_l,−m)/√2`, `c_l^{−m} = (a_l,m + i a_l,−m)/√2`, `c_l^0 = a_l0`,
//! and back `a_l,m = Re((−1)^m c_l^m + c_l^{−m})/√2`, `a_l,−m = Re(i((−1)^m c_l^m − c_l^{−m}))/√2`.

use core::ops::{Add, Mul, Neg, Sub};

use crate::{Direction, Real, Sh};

const FRAC_1_SQRT_2: f64 = core::f64::consts::FRAC_1_SQRT_2;

/// A complex number `re + i·im` (just what the conversions need).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Complex<T> {
    /// Real part.
    pub re: T,
    /// Imaginary part.
    pub im: T,
}

impl<T: Real> Complex<T> {
    /// `re + i·im`.
    #[inline(always)]
    pub const fn new(re: T, im: T) -> Self {
        Self { re, im }
    }
    /// The complex conjugate `re − i·im`.
    #[inline(always)]
    pub fn conj(self) -> Self {
        Self::new(self.re, -self.im)
    }
    /// `|z|²`.
    #[inline(always)]
    pub fn norm_squared(self) -> T {
        self.re * self.re + self.im * self.im
    }
    /// `z·s` for a real `s`.
    #[inline(always)]
    pub fn scale(self, s: T) -> Self {
        Self::new(self.re * s, self.im * s)
    }
}

impl<T: Real> Add for Complex<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
}
impl<T: Real> Sub for Complex<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
}
impl<T: Real> Mul for Complex<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}
impl<T: Real> Neg for Complex<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self::new(-self.re, -self.im)
    }
}

/// Complex SH coefficients `c_l^m` of bands `0..=L` in index order `l(l+1)+m`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ComplexSh<T, const N: usize> {
    /// The coefficients `c_l^m`, `i = l(l+1) + m`.
    pub coeffs: [Complex<T>; N],
}

impl<T: Real, const N: usize> ComplexSh<T, N> {
    /// All zero.
    #[inline]
    pub fn zero() -> Self {
        let _ = Sh::<T, N>::L;
        Self {
            coeffs: [Complex::default(); N],
        }
    }

    /// The complex basis `Y_l^m(d)`, from the real basis by the relations in the module docs.
    #[inline]
    pub fn basis(d: Direction<T>) -> Self {
        let r = Sh::<T, N>::basis(d);
        let h = T::from_f64(FRAC_1_SQRT_2);
        let mut out = Self::zero();
        for l in 0..=Sh::<T, N>::L {
            let c = l * (l + 1);
            out.coeffs[c] = Complex::new(r.coeffs[c], T::ZERO);
            for m in 1..=l {
                let (p, n) = (r.coeffs[c + m], r.coeffs[c - m]);
                let sign = if m % 2 == 1 { -h } else { h };
                out.coeffs[c + m] = Complex::new(p * sign, n * sign);
                out.coeffs[c - m] = Complex::new(p * h, -n * h);
            }
        }
        out
    }

    /// Evaluate `f(d) = Σ c_l^m Y_l^m(d)`.
    #[inline]
    pub fn eval(&self, d: Direction<T>) -> Complex<T> {
        let y = Self::basis(d);
        let mut s = Complex::default();
        for (c, b) in self.coeffs.iter().zip(y.coeffs.iter()) {
            s = s + *c * *b;
        }
        s
    }

    /// The real-basis coefficients of `Re f` (for a real function, of `f` itself).
    #[inline]
    pub fn to_real(&self) -> Sh<T, N> {
        let h = T::from_f64(FRAC_1_SQRT_2);
        let mut out = Sh::<T, N>::zero();
        for l in 0..=Sh::<T, N>::L {
            let c = l * (l + 1);
            out.coeffs[c] = self.coeffs[c].re;
            for m in 1..=l {
                let (p, n) = (self.coeffs[c + m], self.coeffs[c - m]);
                let p = if m % 2 == 1 { -p } else { p };
                // a_{l,m} = Re(±c_m + c_−m)/√2 ; a_{l,−m} = Re(i(±c_m − c_−m))/√2 = −Im(±c_m − c_−m)/√2.
                // Scale before adding: the sum of two values near T::MAX would overflow.
                out.coeffs[c + m] = p.re * h + n.re * h;
                out.coeffs[c - m] = n.im * h - p.im * h;
            }
        }
        out
    }
}

impl<T: Real, const N: usize> Sh<T, N> {
    /// The complex-SH coefficients of the same (real) function; see the module docs.
    #[inline]
    pub fn to_complex(&self) -> ComplexSh<T, N> {
        let h = T::from_f64(FRAC_1_SQRT_2);
        let mut out = ComplexSh::<T, N>::zero();
        for l in 0..=Self::L {
            let c = l * (l + 1);
            out.coeffs[c] = Complex::new(self.coeffs[c], T::ZERO);
            for m in 1..=l {
                let (a, b) = (self.coeffs[c + m] * h, self.coeffs[c - m] * h);
                let pos = Complex::new(a, -b);
                out.coeffs[c + m] = if m % 2 == 1 { -pos } else { pos };
                out.coeffs[c - m] = Complex::new(a, b);
            }
        }
        out
    }
}
