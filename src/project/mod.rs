//! Projection: turning a function on the sphere into SH coefficients,
//! `a_lm = ∫ f(ω) Y_lm(ω) dω`.
//!
//! Every projection here is a weighted sum over sample directions fed to one streaming
//! [`Accumulator`]; the modules differ in where the samples and weights come from:
//!
//! | source | type | weights | error |
//! |---|---|---|---|
//! | your own samples | [`Accumulator::add`] | yours | — |
//! | Monte-Carlo | [`UniformSphere`] (seeded [`SplitMix64`]) | `4π/n` | `O(n^{-1/2})` |
//! | low-discrepancy | [`Fibonacci`] | `4π/n` | close to `O(n^{-1})` for smooth `f` |
//! | exact rule | [`GaussLegendre`] | Gauss × uniform | exact for band-limited `f` |
//! | cube map | [`CubeMap`] | exact texel solid angle | `O(h²)`, `h` the texel size |
//! | lat-long map | [`EquirectMap`] | exact row solid angle | `O(h²)` |
//! | scattered samples | [`LeastSquares`] | least squares | exact for band-limited data |
//!
//! ```
//! use shkernel::project::{Accumulator, CubeLayout, CubeMap, Summation};
//! use shkernel::{coeff_count, Direction};
//! const N: usize = coeff_count(2);
//!
//! // Project one RGB sample at a time (direction, value, solid angle).
//! let mut acc = Accumulator::<f32, N, 3>::new(Summation::Compensated);
//! acc.add(Direction::Z, [1.0, 0.5, 0.25], 0.01)?;
//! let [r, _g, _b] = acc.finish();
//! assert!((r[2] - 0.01 * 0.488_602_5).abs() < 1e-8); // w·v·Y_10(+z)
//!
//! // Project a cube map of six borrowed 4×4 faces (no copies).
//! let face = [[1.0f32; 3]; 16];
//! let cube = CubeMap::new([&face[..]; 6], CubeLayout::OpenGl)?;
//! let rgb = cube.project::<N>()?;
//! assert!((rgb[0][0] - (4.0 * core::f32::consts::PI).sqrt()).abs() < 1e-5); // a_00 of 1
//! # Ok::<(), shkernel::Error>(())
//! ```
//!
//! Results are one [`Sh`] per channel (`[Sh<T, N>; C]`, `C = 1` for a scalar, 3 for RGB). The
//! orthonormal projection is the best L2 approximation with `L` bands; Parseval
//! ([`Sh::truncation_error_squared`]) gives what truncation loses.

mod accumulator;
mod cubemap;
mod equirect;
mod fit;
mod quadrature;
mod samples;

pub use accumulator::{Accumulator, CompensatedSum, PlainSum, Sample, SumMode, Summation};
pub use cubemap::{texel_direction, texel_solid_angle, CubeLayout, CubeMap, Face};
pub use equirect::{equirect_row_solid_angle, EquirectMap};
pub use fit::LeastSquares;
pub use quadrature::{GaussLegendre, GaussPoints, MAX_QUADRATURE_DEGREE};
pub use samples::{Fibonacci, SplitMix64, UniformSphere};

use crate::{DefaultMath, Direction, Error, Math, Real, Sh};

/// Project `f` with the weighted points `points` (any of this module's sample sets, or your
/// own): `a_lm[c] = Σ_k w_k f_c(d_k) Y_lm(d_k)`.
///
/// # Errors
/// [`Error::NonFinite`] / [`Error::OutOfDomain`] if `f` returns a non-finite value or a point
/// has a non-finite or negative weight; nothing is returned then.
pub fn project_points<T: Real, const N: usize, const C: usize>(
    points: impl IntoIterator<Item = (Direction<T>, T)>,
    mut f: impl FnMut(Direction<T>) -> [T; C],
    summation: Summation,
) -> Result<[Sh<T, N>; C], Error> {
    let mut acc = Accumulator::<T, N, C>::new(summation);
    for (d, w) in points {
        acc.add(d, f(d), w)?;
    }
    Ok(acc.finish())
}

/// Project `f` exactly up to band `L` (`N = (L+1)²`) when `f` itself has band ≤ `L`, with the
/// [`GaussLegendre`] rule of degree `L` and backend `M`: `(L+1)(2L+1)` evaluations of `f`.
/// For a function that is not band-limited use [`project_points`] with a rule of higher degree
/// (degree `l` integrates `f·Y_lm` exactly when `band(f) ≤ 2l − L`).
///
/// # Errors
/// As [`project_points`].
pub fn project_exact_with<T: Real, M: Math<T>, const N: usize, const C: usize>(
    f: impl FnMut(Direction<T>) -> [T; C],
) -> Result<[Sh<T, N>; C], Error> {
    let rule = GaussLegendre::<T, M>::new(Sh::<T, N>::L)?;
    project_points(rule.points(), f, Summation::Compensated)
}

/// [`project_exact_with`] with the [`DefaultMath`] backend.
///
/// # Errors
/// As [`project_points`].
pub fn project_exact<T: Real, const N: usize, const C: usize>(
    f: impl FnMut(Direction<T>) -> [T; C],
) -> Result<[Sh<T, N>; C], Error>
where
    DefaultMath: Math<T>,
{
    project_exact_with::<T, DefaultMath, N, C>(f)
}
