//! # shkernel
//!
//! A `no_std`, allocation-free real spherical-harmonics (SH) kernel for game engines, WASM
//! and microcontrollers. Functions on the unit sphere (radiance, visibility, transfer) are
//! stored as real SH coefficients up to a band limit `L` fixed at compile time: `(L+1)²`
//! numbers in a const-generic array ([`Sh<T, N>`]), never a heap allocation.
//!
//! ```
//! use shkernel::{coeff_count, Direction, Sh};
//!
//! // Band limit L = 2: 9 coefficients.
//! type Sh2 = Sh<f32, { coeff_count(2) }>;
//!
//! let d = Direction::new(0.0f32, 0.6, 0.8)?;          // checked: normalised, finite
//! let y = Sh2::basis(d);                              // all Y_lm(d), l ≤ 2
//! assert!((y[0] - 0.282_094_8).abs() < 1e-7);         // Y_00 = 1/√(4π)
//! assert!((y[1] - 0.488_602_5 * 0.6).abs() < 1e-7);   // Y_1,−1 = √(3/4π)·y
//!
//! // A function is a coefficient vector; evaluate it anywhere.
//! let f = y * 2.0;
//! let at_d = f.eval(d);
//! assert!((at_d - 2.0 * y.norm_squared()).abs() < 1e-6);
//!
//! // Parseval: the energy in each band, and the error of dropping bands.
//! let e1 = f.band_energy(1);
//! assert!((f.truncation_error_squared(0) - e1 - f.band_energy(2)).abs() < 1e-6);
//! # Ok::<(), shkernel::Error>(())
//! ```
//!
//! Projection, lighting and rotation build on the same types:
//!
//! ```
//! use shkernel::{coeff_count, Direction, Light, Rotation, Sh};
//!
//! const N: usize = coeff_count(2);
//! let sun = Direction::new(0.0f32, 0.0, 1.0)?;
//! // A directional light of unit intensity, projected in closed form (one channel).
//! let [radiance] = Light::directional(sun, [1.0])?.project::<N>();
//! // Irradiance by Funk–Hecke with the clamped-cosine kernel (Ramamoorthi–Hanrahan).
//! let e = radiance.irradiance();
//! assert!((e.eval(sun) - 1.0).abs() < 0.07); // exact max(n·d, 0) is 1; L = 2 rings by 1/16
//! // Rotate the lighting a quarter turn about +x: the lobe moves from +z to R·(+z) = −y.
//! let r = Rotation::from_axis_angle(Direction::X, core::f32::consts::FRAC_PI_2)?;
//! let moved = r.rotate(&radiance);
//! let to = r.apply(sun);
//! assert!((moved.eval(to) - radiance.eval(sun)).abs() < 1e-5);
//! # Ok::<(), shkernel::Error>(())
//! ```
//!
//! Modules: [`project`] (the streaming [`Accumulator`], sample sets, the exact Gauss–Legendre
//! rule, cube maps, lat-long maps, least squares), [`light`], [`zonal`] (zonal harmonics,
//! convolution, irradiance), [`window`] (deringing), [`advisor`] (`const fn` band choice),
//! [`rotation`] (the sampling `A⁻¹` method and the Ivanic–Ruedenberg recurrence), [`batch`]
//! (many directions per step, compiled a second time for AVX and picked at run time on x86-64),
//! [`complex`].
//!
//! ## Convention
//!
//! Orthonormal real SH **without** the Condon–Shortley phase, as in Wikipedia's table of real
//! spherical harmonics, with coefficient index `i = l(l+1) + m`:
//!
//! | l | m | `Y_lm(x, y, z)` on the unit sphere |
//! |---|---|---|
//! | 0 | 0 | `1/(2√π)` |
//! | 1 | −1, 0, 1 | `√(3/4π)·y`, `√(3/4π)·z`, `√(3/4π)·x` |
//! | 2 | −2, −1 | `√(15/4π)·xy`, `√(15/4π)·yz` |
//! | 2 | 0 | `√(5/16π)·(3z² − 1)` |
//! | 2 | 1, 2 | `√(15/4π)·xz`, `√(15/16π)·(x² − y²)` |
//!
//! In general `Y_l,m = √2 N_l^m P_l^m(cos θ) cos(mφ)`, `Y_l,−m = √2 N_l^m P_l^m(cos θ) sin(mφ)`
//! (`m > 0`), `Y_l0 = N_l^0 P_l(cos θ)`, with `N_l^m = √((2l+1)/(4π)·(l−m)!/(l+m)!)` and `P_l^m`
//! without the `(−1)^m` phase; `θ` is the polar angle from `+z`, `φ` the azimuth from `+x`
//! towards `+y`. google/spherical-harmonics, DirectXMath and Filament use the phase: see
//! [`Sh::to_condon_shortley`]. Complex SH are in [`complex`].
//!
//! ## Evaluation
//!
//! Real SH are polynomials in `x, y, z`, so evaluation needs no trigonometry:
//! `Y_l^{±m} = Q̄_l^m(z)·(Re, Im)(x + iy)^m`, where `Q̄_l^m` follows a fully normalised
//! three-term recurrence whose factors are square roots of small integer ratios (no
//! factorials, so nothing overflows or loses precision at high `l`); see [`basis_into`].
//! Band limits up to 8 run generated straight-line code (`src/generated/eval.rs`, produced by
//! `codegen/`; in `f32` at `L = 4` on x86-64 an SSE kernel and at `5 ≤ L ≤ 8` on SIMD targets
//! the banded recurrence compute the same homogeneous polynomials), higher ones a loop over a
//! table computed at compile time for that `L` only (in `f32` on x86-64 with AVX2, up to
//! `L = 24`, hand-written for 8-column registers and picked at run time; the same bits).
//!
//! ## Precision and math backends
//!
//! Everything is generic over `T: `[`Real`] (`f32`, `f64`). The few functions that need
//! transcendental math (normalising a direction, angles, lights, windows) take a backend
//! `M: `[`Math<T>`] at the type level: [`Libm`] (accurate, feature `libm`, default) or
//! `Micromath<NEWTON>` (fast approximate, feature `micromath`). Both can be enabled
//! and compared in one binary; the shorthand APIs use [`DefaultMath`]. `f64` always uses libm.
//!
//! | | `f32` | `f64` |
//! |---|---|---|
//! | largest `L` ([`Real::MAX_L`]) | 64 | 64 |
//! | max abs evaluation error | ≤ 4e-7 for `L ≤ 4` | ≤ 2e-13 for `L ≤ 32` |
//!
//! Errors are bounded per band by `ε·(l+1)²·√((2l+1)/4π)` for every supported `l` (`ε` the
//! type's machine epsilon): near the poles `∂Y/∂z` grows like `l²`, so one rounding of the input
//! already moves `Y_lm` by about that much.
//!
//! ## Bad input
//!
//! Checked constructors return [`Error`]; nothing in the checked API panics or returns NaN
//! for bad input. `*_unchecked` functions are the documented fast paths for trusted data.
//!
//! ## Features
//!
//! * `libm` (default): the [`Libm`] backend; required for `f64`.
//! * `micromath`: the `Micromath` backend.
//! * `defmt`: `defmt::Format` for every public type.
//! * `glam`, `mint`, `bytemuck`, `serde`: interop with engines, GPU uploads and serialisation
//!   (directions, rotations, coefficient arrays; `GpuShRgb`, under `bytemuck`, documents the
//!   std140/std430 layout of an RGB set).
//!
// The crate docs link `Libm`, which exists only with the `libm` feature; without it the link
// goes to the feature list, so that every feature combination documents cleanly.
#![cfg_attr(feature = "libm", doc = "[`Libm`]: crate::Libm")]
#![cfg_attr(not(feature = "libm"), doc = "[`Libm`]: crate#features")]
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod advisor;
pub mod batch;
pub mod complex;
mod convention;
mod cpu;
mod direction;
mod error;
mod eval;
mod generated;
mod interop;
pub mod light;
mod math;
pub mod project;
mod real;
mod recurrence;
pub mod rotation;
mod sh;
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod sse;
pub mod window;
pub mod zonal;

pub use complex::{Complex, ComplexSh};
pub use direction::Direction;
pub use error::Error;
pub use eval::basis_into;
#[cfg(feature = "bytemuck")]
pub use interop::gpu::GpuShRgb;
pub use light::{Light, LightSet};
#[cfg(feature = "libm")]
pub use math::Libm;
#[cfg(feature = "micromath")]
pub use math::Micromath;
pub use math::{DefaultMath, Math};
pub use project::{Accumulator, CubeLayout, CubeMap, Summation};
pub use real::Real;
pub use rotation::{Rotation, ShRotation};
pub use sh::{band_limit, coeff_count, index, Bands, BandsMut, Sh};
pub use zonal::Zonal;
