//! Equirectangular (latitude–longitude) map projection with exact row solid angles.

use super::accumulator::{Accumulator, Summation};
use super::samples::from_polar;
use crate::{DefaultMath, Error, Math, Real, Sh};

/// The exact solid angle of one texel in row `j` of a `width × height` lat-long map:
/// `(2π/W)·(cos θ_j − cos θ_{j+1})` with `θ_j = πj/H`, evaluated as
/// `(2π/W)·2 sin(θ_mid) sin(π/2H)` (the same number without the cancellation of two nearly
/// equal cosines near the poles). The row weights sum to `4π`.
pub fn equirect_row_solid_angle<T: Real, M: Math<T>>(j: usize, width: usize, height: usize) -> T {
    let h = T::from_usize(height);
    let theta_mid = T::PI * (T::from_usize(j) + T::HALF) / h;
    let half_row = T::PI / (T::TWO * h);
    let two = T::TWO;
    two * T::PI / T::from_usize(width) * two * M::sin_cos(theta_mid).0 * M::sin_cos(half_row).0
}

/// A borrowed `width × height` equirectangular map of `C`-channel texels, row-major, no
/// padding.
///
/// Orientation (this crate's frame, `+z` up): row `j` spans the polar angle
/// `θ ∈ [πj/H, π(j+1)/H]` (row 0 touches the north pole `+z`), column `i` the azimuth
/// `φ ∈ [2πi/W, 2π(i+1)/W]` measured from `+x` towards `+y`. The texel centre is
/// `θ = π(j + ½)/H`, `φ = 2π(i + ½)/W`. Maps authored `y`-up or with `φ` running the other
/// way need a rotation or reflection of the result (see the rotation module).
#[derive(Clone, Copy, Debug)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EquirectMap<'a, T, const C: usize> {
    texels: &'a [[T; C]],
    width: usize,
    height: usize,
}

impl<'a, T: Real, const C: usize> EquirectMap<'a, T, C> {
    /// Wrap `texels` as a `width × height` map.
    ///
    /// # Errors
    /// [`Error::OutOfDomain`] if a dimension is zero, [`Error::SizeMismatch`] if
    /// `texels.len() ≠ width·height`.
    pub fn new(texels: &'a [[T; C]], width: usize, height: usize) -> Result<Self, Error> {
        if width == 0 || height == 0 {
            return Err(Error::OutOfDomain);
        }
        if width.checked_mul(height) != Some(texels.len()) {
            return Err(Error::SizeMismatch);
        }
        Ok(Self {
            texels,
            width,
            height,
        })
    }

    /// Project onto bands `0..=L` (`N = (L+1)²`) with backend `M`: each texel weighted by its
    /// exact solid angle ([`equirect_row_solid_angle`]) at its centre direction.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if a texel is NaN or infinite; nothing is returned then.
    pub fn project_with_math<M: Math<T>, const N: usize>(
        &self,
        summation: Summation,
    ) -> Result<[Sh<T, N>; C], Error> {
        let mut acc = Accumulator::<T, N, C>::new(summation);
        let (w, h) = (T::from_usize(self.width), T::from_usize(self.height));
        for j in 0..self.height {
            let weight = equirect_row_solid_angle::<T, M>(j, self.width, self.height);
            let (st, ct) = M::sin_cos(T::PI * (T::from_usize(j) + T::HALF) / h);
            for i in 0..self.width {
                let phi = T::TWO * T::PI * (T::from_usize(i) + T::HALF) / w;
                acc.add(
                    from_polar::<T, M>(st, ct, phi),
                    self.texels[i + j * self.width],
                    weight,
                )?;
            }
        }
        Ok(acc.finish())
    }

    /// [`project_with_math`](Self::project_with_math) with [`DefaultMath`] and compensated
    /// summation.
    ///
    /// # Errors
    /// As [`project_with_math`](Self::project_with_math).
    pub fn project<const N: usize>(&self) -> Result<[Sh<T, N>; C], Error>
    where
        DefaultMath: Math<T>,
    {
        self.project_with_math::<DefaultMath, N>(Summation::Compensated)
    }
}
