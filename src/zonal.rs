//! Zonal harmonics (functions symmetric about an axis), their rotation to a direction, and
//! Funk–Hecke convolution, including irradiance from radiance.
//!
//! A zonal function `k(ω) = k(ω·a)` about the axis `a` has, by the Funk–Hecke theorem,
//! coefficients `k_lm = λ_l Y_lm(a)` with the **eigenvalues**
//! `λ_l = 2π ∫₋₁¹ k(t) P_l(t) dt`, and convolving any `f` with it scales each band:
//! `(k ⋆ f)_lm = λ_l f_lm`. About `+z` its only non-zero coefficients are the zonal ones,
//! `z_l = k_l0 = √((2l+1)/4π)·λ_l`, which [`Zonal`] stores.
//!
//! All eigenvalue sequences here come from three-term recurrences or ratio recurrences with
//! arithmetic only (no factorials, no `Γ`, no backend), evaluated in `f64` and rounded once to
//! `T`; they are `const fn` so the band advisor can run at compile time.

use crate::recurrence::{sqrt_ratio, Y00};
use crate::{DefaultMath, Direction, Error, Math, Real, Sh};

/// Bands any eigenvalue table needs: `MAX_L + 1`.
pub(crate) const BANDS: usize = 65;

/// The shapes with closed-form eigenvalues, each normalised as documented on its constructor.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub(crate) enum Profile {
    /// `δ(ω, a)`: `λ_l = 1`.
    Delta,
    /// Unit power spread uniformly over the cap `ω·a ≥ cos α`:
    /// `λ_l = (P_{l−1}(x) − P_{l+1}(x)) / ((2l+1)(1 − x))`, `x = cos α`.
    Cone { cos_alpha: f64 },
    /// The normalised Phong lobe `(s+1)/(2π)·max(ω·a, 0)^s`: `λ_l = (s+1)·I_l(s)`.
    Phong { exponent: f64 },
    /// The constant 1: `λ_0 = 4π`, all others 0.
    Constant,
}

/// `λ_l` for `l = 0..BANDS` of `profile`.
///
/// Cone: with `S_l = Σ_{k≤l} (2k+1) P_k(x)` the Christoffel–Darboux identity gives
/// `(P_l − P_{l+1})/(1 − x) = S_l/(l+1)`, so `λ_l = (S_{l−1}/l + S_l/(l+1))/(2l+1)`: no division
/// by `1 − x`, exact 1 at `x = 1` (the delta) and exact 0 for `l ≥ 1` at `x = −1` (the
/// constant), and accurate for every `α` in between.
///
/// Phong: `I_l(s) = ∫₀¹ t^s P_l(t) dt` satisfies `I_0 = 1/(s+1)`, `I_1 = 1/(s+2)`,
/// `I_{l+2} = I_l·(s − l)/(s + l + 3)` (the ratio of the Gamma-function closed form
/// `√π 2^{−s−1} Γ(s+1)/(Γ(1 + (s−l)/2) Γ((s+l+3)/2))`), a product of ratios that neither
/// overflows nor cancels.
pub(crate) const fn eigenvalues(profile: Profile) -> [f64; BANDS] {
    let mut out = [0.0; BANDS];
    match profile {
        Profile::Delta => {
            let mut l = 0;
            while l < BANDS {
                out[l] = 1.0;
                l += 1;
            }
        }
        Profile::Constant => out[0] = 4.0 * core::f64::consts::PI,
        Profile::Cone { cos_alpha: x } => {
            out[0] = 1.0;
            let (mut p_prev, mut p) = (1.0, x); // P_{l−1}, P_l at l = 1
            let (mut s_prev, mut s) = (1.0, 1.0 + 3.0 * x); // S_0, S_1
            let mut l = 1;
            while l < BANDS {
                let lf = l as f64;
                out[l] = (s_prev / lf + s / (lf + 1.0)) / (2.0 * lf + 1.0);
                let p_next = ((2.0 * lf + 1.0) * x * p - lf * p_prev) / (lf + 1.0);
                (p_prev, p) = (p, p_next);
                (s_prev, s) = (s, s + (2.0 * lf + 3.0) * p);
                l += 1;
            }
        }
        Profile::Phong { exponent: s } => {
            let mut i = [1.0 / (s + 1.0), 1.0 / (s + 2.0)];
            let mut l = 0;
            while l < BANDS {
                out[l] = (s + 1.0) * i[l % 2];
                let lf = l as f64;
                i[l % 2] *= (s - lf) / (s + lf + 3.0);
                l += 1;
            }
        }
    }
    out
}

/// `Σ_l (2l+1) λ_l² = 4π ∫ k² dω` in closed form, the energy the band advisor measures
/// truncation against (`+∞` for the delta).
pub(crate) const fn energy_times_4pi(profile: Profile) -> f64 {
    match profile {
        Profile::Delta => f64::INFINITY,
        Profile::Constant => 16.0 * core::f64::consts::PI * core::f64::consts::PI,
        // R = 1/(2π(1−x)) over a cap of area 2π(1−x).
        Profile::Cone { cos_alpha: x } => 2.0 / (1.0 - x),
        // ((s+1)/2π)² ∫ t^{2s} over the hemisphere = (s+1)²/(2π(2s+1)).
        Profile::Phong { exponent: s } => 2.0 * (s + 1.0) * (s + 1.0) / (2.0 * s + 1.0),
    }
}

/// `√(4π/(2l+1))`, the factor between a zonal coefficient and its eigenvalue.
#[inline]
fn zonal_to_eigen(l: usize) -> f64 {
    sqrt_ratio(1, 2 * l as u64 + 1) / Y00
}

/// The Ramamoorthi–Hanrahan clamped-cosine eigenvalue `Â_l = 2π ∫₀¹ t P_l(t) dt`, the factor
/// that turns radiance coefficients into irradiance ones (`E_lm = Â_l L_lm`), for every `l`:
/// `Â_0 = π`, `Â_1 = 2π/3`, `Â_2 = π/4`, `Â_l = 0` for odd `l ≥ 3`, and for even `l`
/// `Â_l = 2π (−1)^{l/2+1} / ((l+2)(l−1)) · l! / (2^l ((l/2)!)²)`, evaluated without factorials
/// by `Â_{l+2} = Â_l·(1 − l)/(l + 4)` (a product of ratios: a few ulp for any `l`).
pub const fn clamped_cosine_eigenvalue(l: usize) -> f64 {
    const { assert!(BANDS % 2 == 1) };
    let pi = core::f64::consts::PI;
    let table = eigenvalues(Profile::Phong { exponent: 1.0 });
    if l < BANDS {
        return pi * table[l];
    }
    if l % 2 == 1 {
        return 0.0;
    }
    // Beyond the table, continue the same ratio recurrence from its last (even) entry.
    let mut k = BANDS - 1;
    let mut a = pi * table[k];
    while k < l {
        a *= (1.0 - k as f64) / (k as f64 + 4.0);
        k += 2;
    }
    a
}

/// Zonal harmonic coefficients `z_l` (`l = 0..L1`, band limit `L1 − 1`) of a function
/// symmetric about `+z`: `k(θ) = Σ_l z_l Y_l0(θ) = Σ_l z_l √((2l+1)/4π) P_l(cos θ)`.
///
/// The eigenvalues `λ_l = √(4π/(2l+1))·z_l` ([`Zonal::eigenvalue`]) rotate it to any axis `d`
/// ([`Zonal::rotate_to`]: `f_lm = λ_l Y_lm(d)`) and convolve ([`Sh::convolve`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Zonal<T, const L1: usize> {
    /// `z_l`, the coefficient of `Y_l0`.
    pub coeffs: [T; L1],
}

impl<T: Real, const L1: usize> Zonal<T, L1> {
    const CHECK: () = assert!(L1 >= 1 && L1 <= BANDS, "Zonal<T, L1>: need 1 <= L1 <= 65");

    /// Wrap zonal coefficients `z_l`.
    #[inline]
    pub const fn from_array(coeffs: [T; L1]) -> Self {
        let () = Self::CHECK;
        Self { coeffs }
    }

    /// From eigenvalues `λ_l` (`z_l = √((2l+1)/4π)·λ_l`).
    pub fn from_eigenvalues(lambda: [T; L1]) -> Self {
        let () = Self::CHECK;
        let mut coeffs = lambda;
        for (l, z) in coeffs.iter_mut().enumerate() {
            *z *= T::from_f64(1.0 / zonal_to_eigen(l));
        }
        Self { coeffs }
    }

    fn from_profile(profile: Profile, scale: f64) -> Self {
        let () = Self::CHECK;
        let lambda = eigenvalues(profile);
        Self {
            coeffs: core::array::from_fn(|l| T::from_f64(scale * lambda[l] / zonal_to_eigen(l))),
        }
    }

    /// The band limit `L1 − 1`.
    #[inline]
    pub const fn band_limit(&self) -> usize {
        L1 - 1
    }

    /// The Funk–Hecke eigenvalue `λ_l = √(4π/(2l+1))·z_l` (zero beyond the band limit).
    #[inline]
    pub fn eigenvalue(&self, l: usize) -> T {
        match self.coeffs.get(l) {
            Some(&z) => z * T::from_f64(zonal_to_eigen(l)),
            None => T::ZERO,
        }
    }

    /// The clamped cosine `max(cos θ, 0)`: eigenvalues [`clamped_cosine_eigenvalue`].
    pub fn clamped_cosine() -> Self {
        Self::from_profile(Profile::Phong { exponent: 1.0 }, core::f64::consts::PI)
    }

    /// The normalised Phong lobe `(s+1)/(2π)·max(cos θ, 0)^s` (integral 1), `s ≥ 0`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfDomain`] unless `s` is finite and `≥ 0`.
    pub fn phong(s: T) -> Result<Self, Error> {
        let s = check_nonneg(s)?;
        Ok(Self::from_profile(Profile::Phong { exponent: s }, 1.0))
    }

    /// Unit power spread uniformly over the cap `θ ≤ α` (radiance `1/(2π(1 − cos α))`),
    /// `α ∈ [0, π]`; `α = 0` is the delta, `α = π` the constant `1/4π`. Backend `M` for
    /// `cos α`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfDomain`] unless `α` is finite and in `[0, π]`.
    pub fn cone_with<M: Math<T>>(alpha: T) -> Result<Self, Error> {
        let x = cos_half_angle::<T, M>(alpha)?;
        Ok(Self::from_profile(Profile::Cone { cos_alpha: x }, 1.0))
    }

    /// [`Zonal::cone_with`] with [`DefaultMath`].
    ///
    /// # Errors
    /// As [`Zonal::cone_with`].
    pub fn cone(alpha: T) -> Result<Self, Error>
    where
        DefaultMath: Math<T>,
    {
        Self::cone_with::<DefaultMath>(alpha)
    }

    /// The unit delta at `+z`: `z_l = √((2l+1)/4π)` (`λ_l = 1`).
    pub fn delta() -> Self {
        Self::from_profile(Profile::Delta, 1.0)
    }

    /// The function's value at polar angle `θ`, given `t = cos θ`:
    /// `Σ_l z_l √((2l+1)/4π) P_l(t)` (Legendre three-term recurrence).
    pub fn eval(&self, t: T) -> T {
        let (mut p_prev, mut p) = (T::ZERO, T::ONE);
        let mut s = T::ZERO;
        for (l, &z) in self.coeffs.iter().enumerate() {
            s += z * T::from_f64(1.0 / zonal_to_eigen(l)) * p;
            let lt = T::from_usize(l);
            let p_next = ((lt + lt + T::ONE) * t * p - lt * p_prev) / (lt + T::ONE);
            (p_prev, p) = (p, p_next);
        }
        s
    }

    /// The function rotated so its axis `+z` points along `d`:
    /// `f_lm = √(4π/(2l+1))·z_l·Y_lm(d)` for `l < L1`, zero for the bands of `N` beyond.
    pub fn rotate_to<const N: usize>(&self, d: Direction<T>) -> Sh<T, N> {
        let mut f = Sh::<T, N>::basis(d);
        for (l, band) in f.bands_mut() {
            let lambda = self.eigenvalue(l);
            for a in band {
                *a *= lambda;
            }
        }
        f
    }
}

pub(crate) fn check_nonneg<T: Real>(s: T) -> Result<f64, Error> {
    if !s.is_finite() {
        return Err(Error::NonFinite);
    }
    if s < T::ZERO {
        return Err(Error::OutOfDomain);
    }
    Ok(s.to_f64())
}

/// `cos α` for a checked half-angle `α ∈ [0, π]`.
pub(crate) fn cos_half_angle<T: Real, M: Math<T>>(alpha: T) -> Result<f64, Error> {
    if !alpha.is_finite() {
        return Err(Error::NonFinite);
    }
    if alpha < T::ZERO || alpha > T::PI {
        return Err(Error::OutOfDomain);
    }
    Ok(M::sin_cos(alpha).1.to_f64().clamp(-1.0, 1.0))
}

impl<T: Real, const N: usize> Sh<T, N> {
    /// Funk–Hecke convolution with the zonal kernel `k`: `(k ⋆ f)_lm = λ_l f_lm`, `λ_l` the
    /// kernel's eigenvalues (bands beyond the kernel's band limit become zero).
    pub fn convolve<const L1: usize>(&self, k: &Zonal<T, L1>) -> Self {
        let mut out = *self;
        for (l, band) in out.bands_mut() {
            let lambda = k.eigenvalue(l);
            for a in band {
                *a *= lambda;
            }
        }
        out
    }

    /// Irradiance `E(n) = ∫ L(ω) max(n·ω, 0) dω` from radiance `L`, as coefficients:
    /// `E_lm = Â_l L_lm` with the clamped-cosine eigenvalues of every band
    /// ([`clamped_cosine_eigenvalue`]; Ramamoorthi & Hanrahan 2001). Divide by π for the exit
    /// radiance of a white Lambertian surface.
    pub fn irradiance(&self) -> Self {
        let mut out = *self;
        for (l, band) in out.bands_mut() {
            let a = T::from_f64(clamped_cosine_eigenvalue(l));
            for c in band {
                *c *= a;
            }
        }
        out
    }
}
