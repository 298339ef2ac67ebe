//! The band advisor: the smallest band limit `L` that represents a lobe to a given relative
//! L2 accuracy, as `const fn`s so `L` can be chosen at compile time.
//!
//! For a zonal lobe with eigenvalues `λ_l` (see [`crate::zonal`]), Parseval gives the energy
//! of band `l` as `(2l+1)λ_l²/4π`, so truncating after band `L` leaves the relative L2 error
//! `ε(L) = √(Σ_{l>L} (2l+1)λ_l² / Σ_l (2l+1)λ_l²)`; the total is known in closed form
//! (`4π∫k²`), and the advisor returns the smallest `L ≤ 64` with `ε(L) ≤ tol`, or `None` if
//! none is. Everything is `f64` arithmetic (no libm), so it runs in `const` context:
//!
//! ```
//! use shkernel::advisor::{band_for_clamped_cosine, band_for_cone, band_for_phong};
//! use shkernel::{coeff_count, Sh};
//!
//! const L: usize = match band_for_phong(32.0, 0.1) { Some(l) => l, None => 64 };
//! type Probe = Sh<f32, { coeff_count(L) }>;
//! assert_eq!(L, 12);
//! assert_eq!(band_for_clamped_cosine(0.1), Some(2));
//! assert_eq!(band_for_cone(90.0, 0.2), Some(7));
//! assert_eq!(band_for_cone(10.0, 0.2), None); // a hard-edged small disk needs > 64 bands
//! # let _ = Probe::zero();
//! ```
//!
//! Answers (relative L2 error `tol` → smallest `L`):
//!
//! | lobe | tol 0.2 | tol 0.1 | tol 0.05 | tol 0.01 |
//! |---|---|---|---|---|
//! | clamped cosine | 2 | 2 | 4 | 14 |
//! | Phong `s = 1` (normalised) | 2 | 2 | 4 | 14 |
//! | Phong `s = 8` | 5 | 6 | 6 | 8 |
//! | Phong `s = 32` | 10 | 12 | 13 | 17 |
//! | Phong `s = 128` | 20 | 24 | 27 | 34 |
//! | Phong `s = 512` | 40 | 48 | 55 | — |
//! | cone 90° | 7 | 31 | — | — |
//! | cone 60° | 14 | 55 | — | — |
//! | cone 30° | 29 | — | — | — |
//! | cone 10° | — | — | — | — |
//!
//! (`—`: more than 64 bands. A cone's hard edge makes its coefficients decay only like
//! `l^{-3/2}` (its band energies like `1/l²`), so its relative error falls only like `1/√L`: sharp-edged lights need soft edges or
//! windowing, not more bands.)

use crate::zonal::{eigenvalues, energy_times_4pi, Profile, BANDS};

/// The smallest `L` with relative truncation error `≤ tol` for `profile`, or `None`.
const fn smallest_band(profile: Profile, tol: f64) -> Option<usize> {
    if tol.is_nan() || tol <= 0.0 {
        return None;
    }
    let total = energy_times_4pi(profile);
    let lambda = eigenvalues(profile);
    let mut kept = 0.0;
    let mut l = 0;
    while l < BANDS {
        kept += (2 * l + 1) as f64 * lambda[l] * lambda[l];
        let tail = total - kept;
        if tail <= tol * tol * total {
            return Some(l);
        }
        l += 1;
    }
    None
}

/// The smallest `L` representing the clamped cosine `max(cos θ, 0)` with relative L2 error
/// `≤ tol` (`Some(2)` for `tol ≥ 0.0884`: the classic 9-coefficient irradiance keeps 127/128
/// of the kernel's energy), or `None`
/// beyond 64 bands or for `tol ≤ 0`.
pub const fn band_for_clamped_cosine(tol: f64) -> Option<usize> {
    smallest_band(Profile::Phong { exponent: 1.0 }, tol)
}

/// The smallest `L` for the normalised Phong lobe `(s+1)/(2π)·max(cos θ, 0)^s` (`s ≥ 0`)
/// with relative L2 error `≤ tol`, or `None` (also for a negative or NaN `s`).
pub const fn band_for_phong(s: f64, tol: f64) -> Option<usize> {
    if s.is_nan() || s < 0.0 || s == f64::INFINITY {
        return None;
    }
    smallest_band(Profile::Phong { exponent: s }, tol)
}

/// The smallest `L` for a uniform cone (disk) light of half-angle `alpha_degrees ∈ (0, 180]`
/// with relative L2 error `≤ tol`, or `None`. The cone's eigenvalues follow from the Legendre
/// recurrence in `cos α`; `cos α` is evaluated here by its Taylor series (arithmetic only, to
/// `f64` precision on `[0, π]`).
pub const fn band_for_cone(alpha_degrees: f64, tol: f64) -> Option<usize> {
    if alpha_degrees.is_nan() || alpha_degrees <= 0.0 || alpha_degrees > 180.0 {
        return None;
    }
    let a = alpha_degrees * (core::f64::consts::PI / 180.0);
    band_for_cone_cos(cos_series(a), tol)
}

/// [`band_for_cone`] from `cos α ∈ [−1, 1)` directly.
pub const fn band_for_cone_cos(cos_alpha: f64, tol: f64) -> Option<usize> {
    if cos_alpha.is_nan() || cos_alpha < -1.0 || cos_alpha >= 1.0 {
        return None;
    }
    smallest_band(Profile::Cone { cos_alpha }, tol)
}

/// `cos x` for `x ∈ [0, π]`: the Taylor series of `cos(x/2)`, then `cos x = 2cos²(x/2) − 1`
/// (the half angle keeps the series short and its terms small).
const fn cos_series(x: f64) -> f64 {
    let h = 0.5 * x;
    let h2 = h * h;
    let (mut term, mut sum, mut k) = (1.0, 1.0, 1);
    while k < 30 {
        term *= -h2 / ((2 * k - 1) * (2 * k)) as f64;
        sum += term;
        k += 1;
    }
    2.0 * sum * sum - 1.0
}

#[cfg(all(test, feature = "libm"))]
mod tests {
    use super::*;

    #[test]
    fn cos_series_matches_libm() {
        for k in 0..=180 {
            let x = k as f64 * core::f64::consts::PI / 180.0;
            // The doubling 2c² − 1 can add ~4 ulp of c: 1e-15 absolute.
            assert!((cos_series(x) - libm::cos(x)).abs() < 1e-15, "{k}");
        }
    }
}
