//! glam: directions as `Vec3`/`DVec3`, rotations as `Quat`/`DQuat` and `Mat3`/`DMat3`.
//!
//! glam's matrices are column-major and act on column vectors, like [`Rotation`]; only the
//! storage order differs (`Mat3::col(j)[i] = R_ij`). glam's quaternion `(x, y, z, w)` is the
//! rotation `v ↦ q v q*`, as [`Rotation::from_quaternion`] takes it.

use crate::{Direction, Error, Rotation};

macro_rules! glam_interop {
    ($t:ty, $vec:ty, $quat:ty, $mat:ty) => {
        /// Normalises (with [`DefaultMath`](crate::DefaultMath)) like [`Direction::new`].
        impl TryFrom<$vec> for Direction<$t> {
            type Error = Error;
            fn try_from(v: $vec) -> Result<Self, Error> {
                Direction::new(v.x, v.y, v.z)
            }
        }
        impl From<Direction<$t>> for $vec {
            fn from(d: Direction<$t>) -> Self {
                <$vec>::from_array(d.to_array())
            }
        }
        /// Checked like [`Rotation::from_quaternion`].
        impl TryFrom<$quat> for Rotation<$t> {
            type Error = Error;
            fn try_from(q: $quat) -> Result<Self, Error> {
                Rotation::from_quaternion(q.w, q.x, q.y, q.z)
            }
        }
        /// The unit quaternion of the rotation (glam's `from_mat3`, sign as glam chooses).
        impl From<Rotation<$t>> for $quat {
            fn from(r: Rotation<$t>) -> Self {
                <$quat>::from_mat3(&<$mat>::from(r))
            }
        }
        /// Checked like [`Rotation::from_matrix`].
        impl TryFrom<$mat> for Rotation<$t> {
            type Error = Error;
            fn try_from(m: $mat) -> Result<Self, Error> {
                // Row-major from glam's columns: R_ij = col(j)[i].
                Rotation::from_matrix(m.transpose().to_cols_array_2d())
            }
        }
        impl From<Rotation<$t>> for $mat {
            fn from(r: Rotation<$t>) -> Self {
                <$mat>::from_cols_array_2d(&r.matrix3()).transpose()
            }
        }
    };
}

glam_interop!(f32, ::glam::Vec3, ::glam::Quat, ::glam::Mat3);
#[cfg(feature = "libm")] // f64 is a `Real` only with libm
glam_interop!(f64, ::glam::DVec3, ::glam::DQuat, ::glam::DMat3);
