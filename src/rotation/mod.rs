//! Rotation of SH coefficient vectors.
//!
//! ## Convention
//!
//! A [`Rotation`] holds a proper rotation matrix `R` acting on column vectors, `d ↦ R d`
//! (row-major `m[i][j] = R_ij`; DirectXMath's row-vector matrices are the transpose).
//! Rotating a function `f` by `R` gives `g` with `g(R ω) = f(ω)`, i.e. `g(ω) = f(Rᵀ ω)`: a lobe
//! at `d` moves to `R d`. A rotation never mixes bands: band `l` of `g` is a `(2l+1)×(2l+1)`
//! orthogonal matrix `D_l(R)` times band `l` of `f`, with `D_l(R₁R₂) = D_l(R₁)D_l(R₂)`.
//! Band 0 is invariant; in this crate's basis band 1 is `√(3/4π)·(y, z, x)`, so
//! `D_1[a][b] = R[π(a)][π(b)]` with `π = (1, 2, 0)`: a plain permutation of `R`'s entries, no
//! sign changes (the basis has no Condon–Shortley phase).
//!
//! ## Methods
//!
//! * **ZXZXZ** ([`Rotation::rotate_zxzxz`], the default for `3 ≤ L ≤ 16`, see below):
//!   `R = R_z(α) R_y(β) R_z(γ)` and `R_y(β) = R_x(−90°) R_z(β) R_x(90°)`, so each band is
//!   `D_l = Z_l(α) · X_lᵀ · Z_l(β) · X_l · Z_l(γ)` applied right to left, with the fixed
//!   orthogonal `X_l = D_l(R_x(90°))` and the `O(l)` z-rotations of [`Rotation::rotate_z_cos_sin`]
//!   (`cos mθ, sin mθ` by complex powers). The angles come without trigonometry from
//!   half-angle products of the quaternion's components (formed from `R` without a square
//!   root, Shepperd's branch on the largest component) and one inverse square root; the
//!   construction is well conditioned at 180° turns and next to the identity (see
//!   `zxzxz.rs`). `X_l` has a parity pattern that leaves four dense blocks, `⌈(2l+1)²/4⌉`
//!   entries; each product with `X_l` or `X_lᵀ` is generated straight-line code
//!   (`codegen/src/zxzxz.rs`, constants in the code, the blocks also stored per band and
//!   precision for [`zxzxz_table`]), for bands `2..=`[`ZXZXZ_TABLE_MAX_L`]` = 16`; above it the
//!   recurrence. Cost per band: `≈ (2l+1)²/2` multiply-adds plus `6l` for the three
//!   z-rotations, no evaluations, no `A⁻¹`. On x86-64 in `f32` for `2 ≤ L ≤ 7`
//!   (`zxzxz_sse.rs`) the same product runs in SSE registers, one per parity class (bands 2
//!   and 3 share one register set), and without any square root: `ρ = |u||v|`, the one root of
//!   the angles, is carried through the band instead of divided out and cancels between the
//!   γ, β and α steps, so the first band operation waits only for two overlapping divisions.
//! * **Sampling** ([`Rotation::rotate_sampling`], the primary method, the default at
//!   `L = 2`):
//!   for each band `l ≥ 2`, `2l+1` stored directions `p_i` with `A_in = Y_ln(p_i)`;
//!   `g_l = A⁻¹ c` with `c_i = Σ_m f_lm Y_lm(Rᵀ p_i)`, the band evaluated at the inverse-rotated
//!   directions. Only band `l` is evaluated there: by generated straight-line code in the
//!   homogeneous form of the unrolled evaluation for `l ≤ 8` (one vector's coefficients folded
//!   into it in bands 2 and 3), by the recurrence above; four directions at a time in SIMD
//!   lanes on x86-64, AArch64 and WASM-SIMD, one at a time elsewhere (small code on
//!   Cortex-M). Applying it to one vector costs `2l+1` evaluations of band `l` and `(2l+1)²`
//!   multiply-adds for `A⁻¹c` per band; the explicit matrix is `D_l = A⁻¹ C`,
//!   `C_im = Y_lm(Rᵀ p_i)`.
//!   Band 2 uses the axis set `x̂, ẑ, (x̂+ŷ)/√2, (x̂+ẑ)/√2, (ŷ+ẑ)/√2` (Filament's, after
//!   Hable 2014): there `Rᵀp_i` are rows of `R` and sums of two, the band's values are the
//!   quadratic forms `r_jᵀPr_k` of its Cartesian form `f₂(ω) = s·ωᵀPω`, and `A⁻¹` is sparse,
//!   so on SIMD targets band 2 costs two 3×3 products (`P r₀`, `P r₂`, then `R` times each)
//!   instead of five evaluations and a 5×5 solve (`sampling.rs`, `band2`; about 1.5× faster
//!   at `L = 2` in f32; Cortex-M keeps the loop over the five directions, which is smaller).
//!   The directions and `A⁻¹` (inverted in double-double, stored in `f64` and `f32`) come from
//!   `codegen/src/rotation.rs`, which optimises the sets of bands 3 and up for a small `κ₂(A_l)`; bands
//!   `2..=16` are stored, one `static` per band and precision, reached through a
//!   compile-time chain `if L >= l { band::<l>() }`, so a binary built for `L` links only the
//!   tables of bands `≤ L` in its precision. Above band 16 the sampling entry points use the
//!   recurrence for the remaining bands.
//! * **Ivanic–Ruedenberg** ([`Rotation::rotate_ivanic`], the default above `L = 16`): band `l` of `D` from band `l−1` and band 1 with the 1996 recurrence
//!   and its 1998 errata, written for this basis (see `ivanic.rs`); any `L ≤ 64`, no tables
//!   (a 129-entry `√k` table), `O(1)` work per matrix entry: each row of `D_l` is a
//!   combination of at most five rows of `D_{l−1}`. Stack: two `4N`-entry buffers. Its
//!   rounding error is flat up to `l ≈ 32` (`‖D_lᵀD_l − I‖ ≤ 5e-14` in `f64`) and then grows
//!   about 1.2× per band (≈ 1e-12 at `l = 48`, 3e-11 at `l = 64`), so in `f32` keep it to
//!   `L ≤ 32`.
//! * **Z axis** ([`Rotation::rotate_z_with`]): `O(L)` with one `sin_cos`.
//! * **Zonal functions** ([`Rotation::rotate_zonal`], over [`Zonal`](crate::Zonal)): a zonal
//!   function about axis `a` rotates to the zonal function about `R a`,
//!   `f_lm = √(4π/(2l+1))·z_l·Y_lm(R a)`.
//!
//! ## Conditioning of the stored direction sets
//!
//! `κ₂(A_l)` bounds how much the solve amplifies rounding; the f32 rotation error tracks
//! `κ·ε`. Recomputed by `tests/rotation_tables.rs` with an independent eigensolver:
//!
//! | l | 2 | 3 | 4 | 5 | 6 | 7 | 8 | 9 | 10 | 11 | 12 | 13 | 14 | 15 | 16 |
//! |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|
//! | κ₂ | 2.74 | 1.69 | 2.02 | 2.23 | 2.47 | 2.54 | 2.86 | 2.97 | 3.08 | 3.32 | 3.46 | 3.60 | 3.75 | 3.79 | 3.87 |
//!
//! Every `κ₂ ≤ 4` (documented bound, asserted by the test). Band 2 is the axis set above
//! (`κ₂ = 2.74`; the optimiser reaches 1.55 there, but the axis set's structure halves the
//! work); spherical-Fibonacci sets with `2l+1` points are singular for odd `l`.
//!
//! ## Accuracy
//!
//! Rotate-then-evaluate against evaluation at `Rᵀω` (`tests/rotation.rs`, max over random
//! rotations and directions, relative to `‖a‖`): `≤ 8e-15` in f64 for every `L ≤ 12` and all
//! three methods (ZXZXZ: `7.2e-15` at `L = 12`), `≤ 7.6e-7` in f32 for `L ≤ 8` (the bound is
//! `1e-6`). All three match `D_l[n][m] = ∫ Y_ln(ω) Y_lm(Rᵀω) dω` by exact quadrature to
//! `2e-14` (f64, `L ≤ 12`), also at 180° turns and turns within `1e-7` rad of the identity.
//!
//! ## Choosing the method
//!
//! Measured on the reference machine (2-core AMD EPYC Zen 4 shared with other jobs, so absolute
//! times are inflated and vary by ±15 % or more; criterion medians of `benches/rotation.rs`,
//! rotation built and applied to one vector, default x86-64 target: SSE2, no FMA; in
//! parentheses the ratio to the floor kernel of the same run), ns:
//!
//! | L | 2 | 3 | 4 | 5 | 8 | 16 |
//! |---|---|---|---|---|---|---|
//! | f32 sampling | 17.5 (3.8) | 54 (4.8) | 94 (5.3) | 199 (7.8) | 705 (9.0) | 10 472 (23) |
//! | f32 ZXZXZ | 28 (6.5) | 47 (4.3) | 68 (3.9) | 126 (4.9) | 309 (4.0) | 2 024 (4.3) |
//! | f32 recurrence | 294 | 504 | 1 329 | 1 666 | 5 080 | 21 562 |
//! | f64 sampling | 29 (4.2) | 71 (4.3) | 151 (5.5) | 275 (6.2) | 1 419 (9.9) | 20 565 (22) |
//! | f64 ZXZXZ | 36 (5.1) | 55 (3.3) | 78 (2.8) | 121 (2.6) | 264 (1.7) | 2 247 (2.4) |
//! | f64 recurrence | 232 | 561 | 1 053 | 1 396 | 5 044 | 22 103 |
//!
//! With the x86-64 `f32` register kernel (`zxzxz_sse.rs`, 2026-12-14, another run of the
//! same bench; `L = 2` by name, `L = 8` still the scalar code):
//!
//! | L | 2 | 3 | 4 | 5 | 6 | 8 |
//! |---|---|---|---|---|---|---|
//! | f32 sampling | 15.3 (3.9) | 45 (5.7) | 85 (7.4) | 163 (8.1) | 269 (7.0) | 678 (9.3) |
//! | f32 ZXZXZ | 25 (6.5) | 38 (4.8) | 56 (4.8) | 91 (4.5) | 105 (2.7) | 264 (3.6) |
//!
//! The floor's own time moves by ±20 % between runs, so across runs compare in one process:
//! against the scalar ZXZXZ of the previous commit, alternating windows of both in one
//! binary (median of the per-window ratios, two builds), the kernel takes 0.64–0.81 /
//! 0.68–0.80 / 0.69–0.82 / 0.65–0.75 of its time at `L = 3 / 4 / 5 / 6`.
//!
//! ZXZXZ costs `O(l²)` per band with a small constant (no evaluations), so it wins from `L = 3`
//! on, by 1.1–1.6× at `L = 3`–`5` and 5× (f32) at `L = 16`; at `L = 2` its fixed cost (the
//! angles: a square root and a division on the critical path) loses to sampling's two 3×3
//! products for band 2 by 1.2–1.6×. So
//! [`Rotation::rotate`] and [`Rotation::rotate_channels`] use ZXZXZ for
//! [`ZXZXZ_MIN_L_F32`] `=` [`ZXZXZ_MIN_L_F64`] `= 3 ≤ L ≤` [`ZXZXZ_TABLE_MAX_L`] `= 16`,
//! sampling at `L = 2` (`L ≤` [`SAMPLING_MAX_L_F32`] / [`SAMPLING_MAX_L_F64`] where ZXZXZ does
//! not apply), the recurrence above 16. Sampling remains available by name and fully tested;
//! the default only follows these measurements. On targets without SIMD floats (Cortex-M,
//! RISC-V) the same limits apply, no target-specific constant: on the Cortex-M4F
//! (`examples/firmware`, `--test cost`) one f32 rotation at `L = 4` takes 598 instructions and
//! 408 B of stack by ZXZXZ against 2 166 and 736 B by sampling; at `L = 2` ZXZXZ took 275
//! instructions before the end-of-call identity test (+14) against sampling's 321, but two of them are `vsqrt` and `vdiv` (14 cycles each), so the
//! cycles are even and the default there, the firmware case, stays sampling. Three channels
//! cost about 2× one channel by ZXZXZ (only the angles are shared).
//!
//! Building the explicit matrix by ZXZXZ (the band product applied to each `e_m`, `(2l+1)`
//! applications per band) is not faster than sampling's `A⁻¹C` at small `L` (f32: 75 / 443 /
//! 1 329 ns at `L = 2 / 4 / 6` against 92 / 288 / 1 009) and wins only at `L ≥ 8` in f64 and
//! `L ≥ 12` in f32, where the recurrence is about as fast; [`Rotation::matrix`] is unchanged:
//! it samples for `L ≤` [`MATRIX_SAMPLING_MAX_L`] `= 6` and recurs above
//! ([`Rotation::matrix_zxzxz`] is available by name).

mod ivanic;
pub(crate) mod sampling;
mod zaxis;
pub(crate) mod zxzxz;
mod zxzxz_sse;

use core::ops::Mul;

use crate::generated::rotation as tables;
use crate::generated::zxzxz as zx_tables;
use crate::{coeff_count, Direction, Error, Real, Sh};

/// The smallest band limit from which [`Rotation::rotate`] and [`Rotation::rotate_channels`]
/// use the ZXZXZ method in `f32`, up to [`ZXZXZ_TABLE_MAX_L`] (measured, see the module docs:
/// at `L = 2` the sampling method is faster on x86-64). The same on targets without SIMD
/// floats (Cortex-M, RISC-V), where `L = 2` is a tie in cycles (module docs).
pub const ZXZXZ_MIN_L_F32: usize = 3;

/// [`ZXZXZ_MIN_L_F32`] for `f64`.
pub const ZXZXZ_MIN_L_F64: usize = 3;

/// Which method the defaults use for band limit `L` in precision `T` (folds to a constant).
#[derive(Clone, Copy, PartialEq)]
enum Method {
    Sampling,
    Zxzxz,
    Ivanic,
}

#[inline(always)]
fn default_method<T: Real>(l: usize) -> Method {
    let zx_min = if T::MANTISSA_DIGITS <= 24 {
        ZXZXZ_MIN_L_F32
    } else {
        ZXZXZ_MIN_L_F64
    };
    if l >= zx_min && l <= ZXZXZ_TABLE_MAX_L {
        Method::Zxzxz
    } else if l <= sampling_max_l::<T>() {
        Method::Sampling
    } else {
        Method::Ivanic
    }
}

/// The largest band limit for which [`Rotation::rotate`] and [`Rotation::rotate_channels`]
/// would use the sampling method in `f32` rather than the recurrence (the measured crossover,
/// see the module docs); the ZXZXZ method, faster still from [`ZXZXZ_MIN_L_F32`] on, takes
/// precedence where it applies, so sampling is the default only below that.
pub const SAMPLING_MAX_L_F32: usize = 16;

/// [`SAMPLING_MAX_L_F32`] for `f64`, where the recurrence catches up sooner (measured: it is
/// 30 % slower at `L = 10`, within the noise at `L = 12`, 30 % faster at `L = 16`).
pub const SAMPLING_MAX_L_F64: usize = 10;

/// The crossover for precision `T` (folds to a constant).
#[inline(always)]
fn sampling_max_l<T: Real>() -> usize {
    if T::MANTISSA_DIGITS <= 24 {
        SAMPLING_MAX_L_F32
    } else {
        SAMPLING_MAX_L_F64
    }
}

/// The largest band limit for which [`Rotation::matrix`] builds the blocks by sampling; above
/// it the recurrence is faster (the crossover lies at `L = 8`–`10` in `f32`, `5`–`6` in `f64`;
/// this is the compromise, see the module docs).
pub const MATRIX_SAMPLING_MAX_L: usize = 6;

/// The largest band with a stored sampling direction set.
pub const SAMPLING_TABLE_MAX_L: usize = tables::MAX_TABLE_L;

/// The largest band with a stored `X_l = D_l(R_x(90°))` for the ZXZXZ method.
pub const ZXZXZ_TABLE_MAX_L: usize = zxzxz::MAX_ZX_L;

/// The stored `X_l = D_l(R_x(90°))` of band `l`, dense and row-major (`(2l+1)²` entries, the
/// zeros of its parity pattern included), written to `out`, for inspection and testing;
/// `false` (and `out` untouched) for `l < 2`, above [`ZXZXZ_TABLE_MAX_L`] or if `out` has the
/// wrong length. Calling this links every band's table of precision `T`.
pub fn zxzxz_table<T: Real>(l: usize, out: &mut [T]) -> bool {
    zxzxz::dense(l, out)
}

/// The number of entries of the block-diagonal rotation matrix of bands `0..=l`:
/// `Σ_{k≤l} (2k+1)² = (l+1)(2l+1)(2l+3)/3`.
pub const fn block_len(l: usize) -> usize {
    (l + 1) * (2 * l + 1) * (2 * l + 3) / 3
}

/// The offset of band `l`'s block: `Σ_{k<l} (2k+1)² = l(2l−1)(2l+1)/3`.
#[inline(always)]
pub(crate) const fn block_offset(l: usize) -> usize {
    if l == 0 {
        0
    } else {
        block_len(l - 1)
    }
}

/// `κ₂(A_l)` of the stored sampling set of band `l` (1 for bands 0 and 1, which need no set),
/// as computed by the generator; `None` above [`SAMPLING_TABLE_MAX_L`].
pub fn sampling_condition_number(l: usize) -> Option<f64> {
    tables::KAPPA.get(l).copied()
}

/// The stored sampling directions of band `l` (flat `x, y, z` per direction, `2l+1`
/// directions) and `A⁻¹` (row-major, `(2l+1)²`, `g_n = Σ_i A⁻¹[n][i]·c_i`), for inspection and
/// testing; `None` for `l < 2` or above [`SAMPLING_TABLE_MAX_L`]. Calling this links every
/// band's table of precision `T`.
pub fn sampling_table<T: Real>(l: usize) -> Option<(&'static [T], &'static [T])> {
    tables::table::<T>(l)
}

/// A proper rotation of 3-space, `d ↦ R d`, and of SH functions, `g(ω) = f(Rᵀω)`.
///
/// Built checked from a matrix ([`Rotation::from_matrix`]) or a unit quaternion
/// ([`Rotation::from_quaternion`]), or unchecked for trusted input.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Rotation<T> {
    m: [[T; 3]; 3],
}

impl<T: Real> Default for Rotation<T> {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl<T: Real> Rotation<T> {
    /// The identity.
    pub const IDENTITY: Self = Self {
        m: [
            [T::ONE, T::ZERO, T::ZERO],
            [T::ZERO, T::ONE, T::ZERO],
            [T::ZERO, T::ZERO, T::ONE],
        ],
    };

    /// The tolerance of the checked constructors: `256·ε` (`3.1e-5` in `f32`, `5.7e-14` in
    /// `f64`), on every entry of `RᵀR − I` and on `|q|² − 1`. An input this far from a
    /// rotation rotates SH with an extra error of about `l` times it in band `l`.
    pub fn tolerance() -> T {
        T::EPSILON * T::from_f64(256.0)
    }

    /// From a row-major matrix `m[i][j] = R_ij` acting on column vectors.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite entry, [`Error::NotOrthonormal`] if an entry
    /// of `RᵀR − I` exceeds [`Rotation::tolerance`] in magnitude, [`Error::NotProperRotation`]
    /// if `det R < 0` (a reflection).
    pub fn from_matrix(m: [[T; 3]; 3]) -> Result<Self, Error> {
        if !crate::real::all_finite(m.iter().flatten().copied()) {
            return Err(Error::NonFinite);
        }
        let tol = Self::tolerance();
        for i in 0..3 {
            for j in 0..3 {
                let g = m[0][i] * m[0][j] + m[1][i] * m[1][j] + m[2][i] * m[2][j];
                let e = if i == j { T::ONE } else { T::ZERO };
                if (g - e).abs() > tol {
                    return Err(Error::NotOrthonormal);
                }
            }
        }
        let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        if det < T::ZERO {
            return Err(Error::NotProperRotation);
        }
        Ok(Self { m })
    }

    /// From a row-major matrix without checks. For trusted rotation matrices only: a matrix
    /// that is not orthonormal gives results that are not rotations (bands are then not
    /// norm-preserving); NaN or infinite entries propagate NaN into every result.
    #[inline(always)]
    pub const fn from_matrix_unchecked(m: [[T; 3]; 3]) -> Self {
        Self { m }
    }

    /// From a unit quaternion `w + xi + yj + zk` (the rotation `v ↦ q v q*`).
    ///
    /// The matrix is built with `s = 2/|q|²`, so it is orthonormal to rounding even for a
    /// quaternion that is unit only within the tolerance.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite component, [`Error::NotUnitQuaternion`] if
    /// `||q|² − 1|` exceeds [`Rotation::tolerance`].
    pub fn from_quaternion(w: T, x: T, y: T, z: T) -> Result<Self, Error> {
        if !crate::real::all_finite([w, x, y, z]) {
            return Err(Error::NonFinite);
        }
        let n2 = w * w + x * x + y * y + z * z;
        if (n2 - T::ONE).abs() > Self::tolerance() {
            return Err(Error::NotUnitQuaternion);
        }
        Ok(Self::from_quaternion_unchecked(w, x, y, z))
    }

    /// From a quaternion without checks: any non-zero finite quaternion gives the rotation of
    /// `q/|q|`; zero or non-finite components give NaN entries.
    #[inline]
    pub fn from_quaternion_unchecked(w: T, x: T, y: T, z: T) -> Self {
        let s = T::TWO / (w * w + x * x + y * y + z * z);
        let (xx, yy, zz) = (s * x * x, s * y * y, s * z * z);
        let (xy, xz, yz) = (s * x * y, s * x * z, s * y * z);
        let (wx, wy, wz) = (s * w * x, s * w * y, s * w * z);
        Self {
            m: [
                [T::ONE - yy - zz, xy - wz, xz + wy],
                [xy + wz, T::ONE - xx - zz, yz - wx],
                [xz - wy, yz + wx, T::ONE - xx - yy],
            ],
        }
    }

    /// The rotation by `angle` (radians, right-handed) about `axis`, with backend `M`
    /// (Rodrigues' formula).
    ///
    /// # Errors
    /// [`Error::NonFinite`] if `angle` is NaN or infinite.
    pub fn from_axis_angle_with<M: crate::Math<T>>(
        axis: Direction<T>,
        angle: T,
    ) -> Result<Self, Error> {
        if !angle.is_finite() {
            return Err(Error::NonFinite);
        }
        let (s, c) = M::sin_cos(angle * T::HALF);
        Ok(Self::from_quaternion_unchecked(
            c,
            s * axis.x(),
            s * axis.y(),
            s * axis.z(),
        ))
    }

    /// [`Rotation::from_axis_angle_with`] with the [`DefaultMath`](crate::DefaultMath) backend.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if `angle` is NaN or infinite.
    pub fn from_axis_angle(axis: Direction<T>, angle: T) -> Result<Self, Error>
    where
        crate::DefaultMath: crate::Math<T>,
    {
        Self::from_axis_angle_with::<crate::DefaultMath>(axis, angle)
    }

    /// The matrix, row-major, `m[i][j] = R_ij`.
    #[inline(always)]
    pub const fn matrix3(&self) -> [[T; 3]; 3] {
        self.m
    }

    /// The inverse rotation `Rᵀ` (exact).
    #[inline]
    pub fn inverse(&self) -> Self {
        let m = self.m;
        Self {
            m: [
                [m[0][0], m[1][0], m[2][0]],
                [m[0][1], m[1][1], m[2][1]],
                [m[0][2], m[1][2], m[2][2]],
            ],
        }
    }

    /// `self` followed by `next`: the rotation `next · self`.
    #[inline]
    pub fn then(&self, next: &Self) -> Self {
        *next * *self
    }

    /// `R d`, the image of a direction.
    #[inline]
    pub fn apply(&self, d: Direction<T>) -> Direction<T> {
        let v = d.to_array();
        let r = |i: usize| self.m[i][0] * v[0] + self.m[i][1] * v[1] + self.m[i][2] * v[2];
        Direction::new_unchecked(r(0), r(1), r(2))
    }

    /// Exactly the identity matrix: rotations by it return their input unchanged (bit for
    /// bit), which the floating-point solve or recurrence would only reproduce to rounding.
    ///
    /// Tested as `Σ|R_ij − δ_ij| = 0`: a sum of magnitudes is zero only if every term is
    /// (and NaN if any entry is), so this is exactly `R == I` entry by entry, without nine
    /// compares and branches (about 60 bytes less Cortex-M4F code per rotation).
    ///
    /// With SIMD floats (x86-64, AArch64, WebAssembly SIMD) the nine comparisons themselves,
    /// without branches, which become a few vector compares instead of a chain of absolute
    /// values and sums: on x86-64 12 instructions fewer in the `f32` rotation at `L = 3`,
    /// and 0.88–0.92× the time of the whole `f32` rotation at `L = 2` (measured 2026-12-20,
    /// alternating runs in one binary). `±0` compare equal to 0 in both forms, and NaN is
    /// never equal, so both give the same answer.
    #[inline(always)]
    pub fn is_identity(&self) -> bool {
        let [[a, b, c], [d, e, f], [g, h, i]] = self.m;
        let (one, zero) = (T::ONE, T::ZERO);
        if crate::real::SIMD_FLOATS {
            return (a == one)
                & (e == one)
                & (i == one)
                & (b == zero)
                & (c == zero)
                & (d == zero)
                & (f == zero)
                & (g == zero)
                & (h == zero);
        }
        let diagonal = (a - one).abs() + (e - one).abs() + (i - one).abs();
        let off = b.abs() + c.abs() + d.abs() + f.abs() + g.abs() + h.abs();
        diagonal + off == zero
    }

    /// Band 1, `D_1[a][b] = R[π(a)][π(b)]`, `π = (1, 2, 0)`, row-major.
    #[inline(always)]
    fn band1(&self) -> [T; 9] {
        let [[a, b, c], [d, e, f], [g, h, i]] = self.m;
        [e, f, d, h, i, g, b, c, a]
    }

    /// Rotate `f`: the coefficients of `g(ω) = f(Rᵀω)`, by the fastest method measured for
    /// this band limit and precision: ZXZXZ for [`ZXZXZ_MIN_L_F32`] (`f32`) or
    /// [`ZXZXZ_MIN_L_F64`] (`f64`) `≤ L ≤` [`ZXZXZ_TABLE_MAX_L`], sampling below, the
    /// Ivanic–Ruedenberg recurrence above (sampling up to [`SAMPLING_MAX_L_F32`] /
    /// [`SAMPLING_MAX_L_F64`] where ZXZXZ does not apply).
    #[inline]
    pub fn rotate<const N: usize>(&self, f: &Sh<T, N>) -> Sh<T, N> {
        let [g] = self.rotate_channels(core::array::from_ref(f));
        g
    }

    /// [`Rotation::rotate`] in place.
    #[inline]
    pub fn rotate_in_place<const N: usize>(&self, f: &mut Sh<T, N>) {
        *f = self.rotate(f);
    }

    /// Rotate `C` functions at once (RGB: `C = 3`), by the method [`Rotation::rotate`] uses,
    /// sharing what does not depend on the coefficients (angles, directions, evaluations,
    /// band matrices) between channels.
    #[inline]
    pub fn rotate_channels<const N: usize, const C: usize>(
        &self,
        f: &[Sh<T, N>; C],
    ) -> [Sh<T, N>; C] {
        self.rotate_by(f, default_method::<T>(Sh::<T, N>::L))
    }

    /// Bands 0 and 1 of every channel (shared by every method).
    #[inline(always)]
    fn low_bands<const N: usize, const C: usize>(&self, f: &[Sh<T, N>; C], g: &mut [Sh<T, N>; C]) {
        let d1 = self.band1();
        for (fc, gc) in f.iter().zip(g.iter_mut()) {
            gc.coeffs[0] = fc.coeffs[0];
            if N >= 4 {
                for a in 0..3 {
                    gc.coeffs[1 + a] = d1[3 * a] * fc.coeffs[1]
                        + d1[3 * a + 1] * fc.coeffs[2]
                        + d1[3 * a + 2] * fc.coeffs[3];
                }
            }
        }
    }

    /// Rotate `C` functions by the sampling method (bands above
    /// [`SAMPLING_TABLE_MAX_L`] by the recurrence).
    pub fn rotate_sampling<const N: usize, const C: usize>(
        &self,
        f: &[Sh<T, N>; C],
    ) -> [Sh<T, N>; C] {
        self.rotate_by(f, Method::Sampling)
    }

    /// Rotate `C` functions by the Ivanic–Ruedenberg recurrence (any `L ≤ 64`).
    pub fn rotate_ivanic<const N: usize, const C: usize>(
        &self,
        f: &[Sh<T, N>; C],
    ) -> [Sh<T, N>; C] {
        self.rotate_by(f, Method::Ivanic)
    }

    /// Rotate `C` functions by the ZXZXZ method, `D_l = Z(α) X_lᵀ Z(β) X_l Z(γ)` (bands above
    /// [`ZXZXZ_TABLE_MAX_L`] by the recurrence).
    pub fn rotate_zxzxz<const N: usize, const C: usize>(&self, f: &[Sh<T, N>; C]) -> [Sh<T, N>; C] {
        self.rotate_by(f, Method::Zxzxz)
    }

    /// Every method: bands 0 and 1 directly, then the method's stored bands, then the rest by
    /// the recurrence; the exact identity returns `f` itself (bit for bit).
    ///
    /// The identity test comes last, after the bands: on the Cortex-M4F that is about 130 bytes
    /// smaller than nine compares and a branch before them, for 14 instructions more per
    /// rotation (an identity rotation is rare in a hot loop).
    #[inline(always)]
    fn rotate_by<const N: usize, const C: usize>(
        &self,
        f: &[Sh<T, N>; C],
        method: Method,
    ) -> [Sh<T, N>; C] {
        let lmax = Sh::<T, N>::L;
        // Every band of `g` is written below; starting from `f` (band 0 is a copy) instead of
        // zeros saves a memset.
        let mut g = *f;
        self.low_bands(f, &mut g);
        let from = if method == Method::Zxzxz && zxzxz_sse::rotate(&self.m, f, &mut g) {
            lmax + 1
        } else {
            self.stored_bands(
                lmax,
                method,
                &mut Direct {
                    src: f,
                    dst: &mut g,
                },
            )
        };
        if lmax >= from {
            self.ivanic_bands(f, &mut g, from);
        }
        if self.is_identity() {
            return *f;
        }
        g
    }

    /// Run `job` over `method`'s stored bands `2..=min(lmax, its table)` and return the first
    /// band left to the recurrence: the one dispatch behind [`Rotation::rotate_by`] and
    /// [`Rotation::matrix_by`]; each method's per-band step for the jobs is in its own file
    /// (`sampling.rs`: `Band`, `zxzxz.rs`: `XBand`).
    #[inline(always)]
    fn stored_bands<K: sampling::Band<T> + zxzxz::XBand<T>>(
        &self,
        lmax: usize,
        method: Method,
        job: &mut K,
    ) -> usize {
        match method {
            Method::Sampling => {
                tables::for_each_band(lmax, &self.m, job);
                SAMPLING_TABLE_MAX_L + 1
            }
            Method::Zxzxz => {
                if lmax >= 2 {
                    let e = zxzxz::Euler::new(&self.m, lmax);
                    zx_tables::for_each_band(lmax, &e, job);
                }
                ZXZXZ_TABLE_MAX_L + 1
            }
            Method::Ivanic => 2,
        }
    }

    /// Bands `from..=L` of `g` from `f` by the recurrence, building each band matrix from the
    /// previous one in two ping-pong buffers of `4N ≥ (2L+1)²` entries.
    fn ivanic_bands<const N: usize, const C: usize>(
        &self,
        f: &[Sh<T, N>; C],
        g: &mut [Sh<T, N>; C],
        from: usize,
    ) {
        let lmax = Sh::<T, N>::L;
        let d1 = self.band1();
        let mut a = [[T::ZERO; N]; 4];
        let mut b = [[T::ZERO; N]; 4];
        let (mut prev, mut cur) = (a.as_flattened_mut(), b.as_flattened_mut());
        prev[..9].copy_from_slice(&d1);
        for l in 2..=lmax {
            ivanic::band(l, &d1, prev, cur);
            if l >= from {
                let w = 2 * l + 1;
                let off = l * l;
                // `(2l+1)² ≤ 4N` and `(l+1)² ≤ N` for `l ≤ L`, so the `get`s always succeed:
                // checked once per band and channel, not per entry, and no panic path.
                let Some(d) = cur.get(..w * w) else { break };
                for (fc, gc) in f.iter().zip(g.iter_mut()) {
                    if let (Some(x), Some(out)) =
                        (fc.coeffs.get(off..off + w), gc.coeffs.get_mut(off..off + w))
                    {
                        apply_block(d, x, out);
                    }
                }
            }
            core::mem::swap(&mut prev, &mut cur);
        }
    }

    /// The explicit block-diagonal matrix of this rotation for band limit `L` (`K =`
    /// [`block_len`]`(L)`), for applying one rotation to many vectors; by the faster method for
    /// this `L`, like [`Rotation::rotate`].
    pub fn matrix<const N: usize, const K: usize>(&self) -> ShRotation<T, N, K> {
        self.matrix_by(if Sh::<T, N>::L <= MATRIX_SAMPLING_MAX_L {
            Method::Sampling
        } else {
            Method::Ivanic
        })
    }

    /// [`Rotation::matrix`] by the sampling method, `D_l = A⁻¹ C` (bands above
    /// [`SAMPLING_TABLE_MAX_L`] by the recurrence).
    pub fn matrix_sampling<const N: usize, const K: usize>(&self) -> ShRotation<T, N, K> {
        self.matrix_by(Method::Sampling)
    }

    /// [`Rotation::matrix`] by the Ivanic–Ruedenberg recurrence.
    pub fn matrix_ivanic<const N: usize, const K: usize>(&self) -> ShRotation<T, N, K> {
        self.matrix_by(Method::Ivanic)
    }

    /// [`Rotation::matrix`] by the ZXZXZ method: column `m` of `D_l` is `D_l e_m` (bands above
    /// [`ZXZXZ_TABLE_MAX_L`] by the recurrence).
    pub fn matrix_zxzxz<const N: usize, const K: usize>(&self) -> ShRotation<T, N, K> {
        self.matrix_by(Method::Zxzxz)
    }

    /// Every method's matrix, in the order of [`Rotation::rotate_by`] (identity test last).
    #[inline(always)]
    fn matrix_by<const N: usize, const K: usize>(&self, method: Method) -> ShRotation<T, N, K> {
        let lmax = Sh::<T, N>::L;
        let mut out = ShRotation::<T, N, K>::low_bands(self);
        let from = self.stored_bands(
            lmax,
            method,
            &mut Matrix {
                blocks: &mut out.blocks,
            },
        );
        out.ivanic_from(from);
        if self.is_identity() {
            return ShRotation::identity();
        }
        out
    }

    /// Rotate a zonal function: the zonal function `z` about `axis` (its `+z` turned to `axis`,
    /// [`Zonal::rotate_to`](crate::Zonal::rotate_to)) rotated by `R` is the same profile about
    /// `R·axis`, `f_lm = √(4π/(2l+1))·z_l·Y_lm(R·axis)`: one basis evaluation, `O(N)`.
    #[inline]
    pub fn rotate_zonal<const L1: usize, const N: usize>(
        &self,
        z: &crate::Zonal<T, L1>,
        axis: Direction<T>,
    ) -> Sh<T, N> {
        z.rotate_to(self.apply(axis))
    }
}

/// Rotate `C` coefficient vectors band by band, `src` into `dst` (the per-band steps are in
/// `sampling.rs` and `zxzxz.rs`).
pub(crate) struct Direct<'a, T, const N: usize, const C: usize> {
    pub src: &'a [Sh<T, N>; C],
    pub dst: &'a mut [Sh<T, N>; C],
}

/// Write the explicit band matrices into `blocks` (band `l` at [`block_offset`]`(l)`,
/// row-major).
pub(crate) struct Matrix<'a, T> {
    pub blocks: &'a mut [T],
}

/// Band `l` (`W = 2l+1` coefficients from index `l²`) of every channel, as `(f_l, g_l)` pairs:
/// what the per-band visitors of every method read and write. `(l+1)² ≤ N` for every visited
/// band, so no pair is skipped (the checked gets run once per band and channel and leave no
/// panic path).
#[inline(always)]
pub(crate) fn band_pairs<'a, T: Real, const N: usize, const C: usize, const W: usize>(
    l: usize,
    src: &'a [Sh<T, N>; C],
    dst: &'a mut [Sh<T, N>; C],
) -> impl Iterator<Item = (&'a [T; W], &'a mut [T; W])> {
    let off = l * l;
    src.iter().zip(dst.iter_mut()).filter_map(move |(f, g)| {
        let f = f.coeffs.get(off..off + W)?.try_into().ok()?;
        let g = g.coeffs.get_mut(off..off + W)?.try_into().ok()?;
        Some((f, g))
    })
}

/// Band `l`'s block (`W×W`, row-major, at [`block_offset`]`(l)`) of a block-diagonal matrix.
#[inline(always)]
pub(crate) fn block_mut<T, const W: usize>(blocks: &mut [T], l: usize) -> Option<&mut [T]> {
    let off = block_offset(l);
    blocks.get_mut(off..off + W * W)
}

/// Write `col` as column `m` of the row-major `W`-wide block `d`.
#[inline(always)]
pub(crate) fn set_column<T: Copy, const W: usize>(d: &mut [T], m: usize, col: &[T]) {
    for (row, &v) in d.chunks_exact_mut(W).zip(col) {
        if let Some(e) = row.get_mut(m) {
            *e = v;
        }
    }
}

/// `Σ_i a_i b_i` over the shorter of the two.
#[inline(always)]
pub(crate) fn dot<T: Real>(a: &[T], b: &[T]) -> T {
    let mut s = T::ZERO;
    for (&x, &y) in a.iter().zip(b) {
        s += x * y;
    }
    s
}

/// `out = D · x` for one band (`D` row-major `w×w`).
#[inline(always)]
fn apply_block<T: Real>(d: &[T], x: &[T], out: &mut [T]) {
    for (o, row) in out.iter_mut().zip(d.chunks_exact(x.len())) {
        *o = dot(row, x);
    }
}

/// `R₁ · R₂` (apply `R₂` first).
impl<T: Real> Mul for Rotation<T> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let (a, b) = (self.m, o.m);
        Self {
            m: core::array::from_fn(|i| {
                core::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
            }),
        }
    }
}

/// The rotation of SH functions with bands `0..=L` as an explicit block-diagonal matrix:
/// band `l`'s orthogonal `(2l+1)×(2l+1)` block `D_l` (row-major, `g_l = D_l f_l`) for every
/// `l ≤ L`, `K =` [`block_len`]`(L)` entries in all (checked at compile time).
///
/// Build it once with [`Rotation::matrix`] and apply it to many vectors: `Σ(2l+1)²`
/// multiply-adds per vector (35 / 165 / 969 at `L = 2 / 4 / 8`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ShRotation<T, const N: usize, const K: usize> {
    blocks: [T; K],
}

impl<T: Real, const N: usize, const K: usize> ShRotation<T, N, K> {
    const CHECK: () = assert!(
        K == block_len(Sh::<T, N>::L),
        "ShRotation<T, N, K>: K must be block_len(L) for N = (L+1)^2"
    );

    /// The identity (every block the identity matrix).
    pub fn identity() -> Self {
        let () = Self::CHECK;
        let mut blocks = [T::ZERO; K];
        for l in 0..=Sh::<T, N>::L {
            let w = 2 * l + 1;
            // The diagonal of the block: every (w+1)-th of its w² entries.
            if let Some(block) = blocks.get_mut(block_offset(l)..block_len(l)) {
                for d in block.iter_mut().step_by(w + 1) {
                    *d = T::ONE;
                }
            }
        }
        Self { blocks }
    }

    fn low_bands(r: &Rotation<T>) -> Self {
        let () = Self::CHECK;
        let mut blocks = [T::ZERO; K];
        blocks[0] = T::ONE;
        if N >= 4 {
            blocks[1..10].copy_from_slice(&r.band1());
        }
        Self { blocks }
    }

    /// Fill bands `from..=L` by the recurrence (band `from − 1` must be present).
    fn ivanic_from(&mut self, from: usize) {
        // Every block of bands `≤ L` lies inside `blocks` (`K = block_len(L)`): the checked
        // splits always succeed, once per band, and leave no panic path.
        let Some(Ok(d1)) = self.blocks.get(1..10).map(<[T; 9]>::try_from) else {
            return;
        };
        for l in from..=Sh::<T, N>::L {
            let Some((head, tail)) = self.blocks.split_at_mut_checked(block_offset(l)) else {
                return;
            };
            if let Some(prev) = head.get(block_offset(l - 1)..) {
                ivanic::band(l, &d1, prev, tail);
            }
        }
    }

    /// The block of band `l` (row-major `(2l+1)²`, `g_l[a] = Σ_b D_l[a][b] f_l[b]`), or `None`
    /// if `l > L`.
    pub fn band(&self, l: usize) -> Option<&[T]> {
        if l > Sh::<T, N>::L {
            return None;
        }
        self.blocks.get(block_offset(l)..block_len(l))
    }

    /// All blocks, band after band.
    pub fn as_array(&self) -> &[T; K] {
        &self.blocks
    }

    /// Apply to one vector.
    #[inline]
    pub fn apply(&self, f: &Sh<T, N>) -> Sh<T, N> {
        let [g] = self.apply_channels(core::array::from_ref(f));
        g
    }

    /// Apply to `C` vectors (RGB: `C = 3`).
    #[inline]
    pub fn apply_channels<const C: usize>(&self, f: &[Sh<T, N>; C]) -> [Sh<T, N>; C] {
        let mut g = [Sh::<T, N>::zero(); C];
        for (fc, gc) in f.iter().zip(g.iter_mut()) {
            for l in 0..=Sh::<T, N>::L {
                let (o, w) = (l * l, 2 * l + 1);
                // In range for every `l ≤ L` (`K = block_len(L)`, `N = (L+1)²`): one check
                // per band, not per entry, and no panic path.
                if let (Some(d), Some(x), Some(out)) = (
                    self.blocks.get(block_offset(l)..block_len(l)),
                    fc.coeffs.get(o..o + w),
                    gc.coeffs.get_mut(o..o + w),
                ) {
                    apply_block(d, x, out);
                }
            }
        }
        g
    }
}

const _: () = assert!(block_len(2) == 35 && block_len(4) == 165 && block_len(8) == 969);
const _: () = assert!(coeff_count(16) == 289 && block_offset(2) == 10);
