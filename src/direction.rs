//! Validated unit directions.

use crate::{Error, Math, Real};

/// A unit vector `(x, y, z)` on the sphere.
///
/// Spherical angles follow physics convention: `θ ∈ [0, π]` is the polar angle from `+z`,
/// `φ` the azimuth from `+x` towards `+y`, so `(x, y, z) = (sin θ cos φ, sin θ sin φ, cos θ)`.
///
/// The checked constructors guarantee finite components with `x² + y² + z²` equal to 1 up to the
/// rounding of the backend's square root (a few ulp with `Libm`). Everything the kernel
/// computes from a `Direction` is finite.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Direction<T> {
    x: T,
    y: T,
    z: T,
}

impl<T: Real> Direction<T> {
    /// `+x`.
    pub const X: Self = Self {
        x: T::ONE,
        y: T::ZERO,
        z: T::ZERO,
    };
    /// `+y`.
    pub const Y: Self = Self {
        x: T::ZERO,
        y: T::ONE,
        z: T::ZERO,
    };
    /// `+z`, the north pole (`θ = 0`).
    pub const Z: Self = Self {
        x: T::ZERO,
        y: T::ZERO,
        z: T::ONE,
    };

    /// Normalise `(x, y, z)` with the type's default backend ([`Real::DefaultMath`]). See
    /// [`Direction::new_with`].
    #[inline]
    pub fn new(x: T, y: T, z: T) -> Result<Self, Error> {
        Self::new_with::<T::DefaultMath>(x, y, z)
    }

    /// Normalise `(x, y, z)` with backend `M`.
    ///
    /// Robust over the whole floating-point range: the components are first scaled by an exact
    /// power of two that brings the largest to `[1, 2)`, so no square overflows or underflows
    /// (subnormal inputs and inputs near `T::MAX` normalise correctly).
    ///
    /// # Errors
    /// [`Error::NonFinite`] if a component is NaN or infinite, [`Error::ZeroVector`] if all
    /// are zero.
    #[inline]
    pub fn new_with<M: Math<T>>(x: T, y: T, z: T) -> Result<Self, Error> {
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err(Error::NonFinite);
        }
        let m = x.abs().max(y.abs()).max(z.abs());
        if m == T::ZERO {
            return Err(Error::ZeroVector);
        }
        // Scale by 2^e, e = −exponent(m), so the largest component lands in [1, 2): as two
        // factors 2^(e/2)·2^(e − e/2), each in the normal range for every finite non-zero m
        // (|e| ≤ 1074), computed once for the three components. Each product is exact unless
        // it is subnormal, i.e. unless that component is below 2^−126 (f32) of the largest,
        // where it is far below the rounding of the norm and of every Y_lm.
        let e = -m.exponent();
        let (f1, f2) = (T::pow2(e / 2), T::pow2(e - e / 2));
        let (x, y, z) = (x * f1 * f2, y * f1 * f2, z * f1 * f2);
        let inv = M::inv_sqrt(x * x + y * y + z * z);
        Ok(Self {
            x: x * inv,
            y: y * inv,
            z: z * inv,
        })
    }

    /// Wrap components already known to be of unit length, without any check.
    ///
    /// This is the fast path for data that is unit by construction (normals from a mesh,
    /// rotated unit vectors). Passing a non-unit vector is not undefined behaviour and never
    /// panics, but the results are then those of the evaluation polynomials at that point: for
    /// `L ≤ 8` (homogeneous forms) `Y_lm` scales like `|v|^l` and overflows to ±inf once that
    /// does; the recurrence used above is not homogeneous and the values are not a rescaling.
    /// A NaN or infinite component gives NaN or ±inf in every value that depends on it (not in
    /// `Y_00`, a constant, nor — where the recurrence runs — in the `Y_l0`, which depend on `z`
    /// only).
    #[inline(always)]
    pub const fn new_unchecked(x: T, y: T, z: T) -> Self {
        Self { x, y, z }
    }

    /// From spherical angles (θ polar from `+z`, φ azimuth from `+x`), with the type's default
    /// backend.
    #[inline]
    pub fn from_angles(theta: T, phi: T) -> Result<Self, Error> {
        Self::from_angles_with::<T::DefaultMath>(theta, phi)
    }

    /// From spherical angles with backend `M`: `(sin θ cos φ, sin θ sin φ, cos θ)`, renormalised
    /// so that an approximate backend still yields a unit vector.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if an angle is NaN or infinite.
    #[inline]
    pub fn from_angles_with<M: Math<T>>(theta: T, phi: T) -> Result<Self, Error> {
        if !(theta.is_finite() && phi.is_finite()) {
            return Err(Error::NonFinite);
        }
        let (st, ct) = M::sin_cos(theta);
        let (sp, cp) = M::sin_cos(phi);
        // sin²θ + cos²θ = 1 for any backend output that is not (0, 0), which no backend
        // returns; renormalising keeps the result unit even for an approximate backend.
        Self::new_with::<M>(st * cp, st * sp, ct)
    }

    /// The x component.
    #[inline(always)]
    pub fn x(self) -> T {
        self.x
    }
    /// The y component.
    #[inline(always)]
    pub fn y(self) -> T {
        self.y
    }
    /// The z component (`cos θ`).
    #[inline(always)]
    pub fn z(self) -> T {
        self.z
    }
    /// `[x, y, z]`.
    #[inline(always)]
    pub fn to_array(self) -> [T; 3] {
        [self.x, self.y, self.z]
    }
    /// The dot product `a·b` (the cosine of the angle between them).
    #[inline(always)]
    pub fn dot(self, other: Self) -> T {
        self.x * other.x + self.y * other.y + self.z * other.z
    }
    /// The spherical angles `(θ, φ)` of this direction with backend `M`; `φ = 0` on the axis.
    #[inline]
    pub fn to_angles_with<M: Math<T>>(self) -> (T, T) {
        let rho = M::sqrt(self.x * self.x + self.y * self.y);
        (M::atan2(rho, self.z), M::atan2(self.y, self.x))
    }
}

/// The antipode `−d`.
impl<T: Real> core::ops::Neg for Direction<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self {
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
    }
}

impl<T: Real> TryFrom<[T; 3]> for Direction<T> {
    type Error = Error;
    fn try_from(v: [T; 3]) -> Result<Self, Error> {
        Self::new(v[0], v[1], v[2])
    }
}

impl<T: Real> From<Direction<T>> for [T; 3] {
    fn from(d: Direction<T>) -> [T; 3] {
        d.to_array()
    }
}
