//! mint: the interchange types of the Rust math crates (nalgebra, cgmath, glam, ultraviolet).

use ::mint::{ColumnMatrix3, Quaternion, RowMatrix3, Vector3};

use crate::{Direction, Error, Real, Rotation};

/// Normalises like [`Direction::new`].
impl<T: Real> TryFrom<Vector3<T>> for Direction<T>
where
    crate::DefaultMath: crate::Math<T>,
{
    type Error = Error;
    fn try_from(v: Vector3<T>) -> Result<Self, Error> {
        Direction::new(v.x, v.y, v.z)
    }
}

impl<T: Real> From<Direction<T>> for Vector3<T> {
    fn from(d: Direction<T>) -> Self {
        Vector3::from(d.to_array())
    }
}

/// Checked like [`Rotation::from_quaternion`] (`s` the scalar part, `v` the vector part).
impl<T: Real> TryFrom<Quaternion<T>> for Rotation<T> {
    type Error = Error;
    fn try_from(q: Quaternion<T>) -> Result<Self, Error> {
        Rotation::from_quaternion(q.s, q.v.x, q.v.y, q.v.z)
    }
}

/// Checked like [`Rotation::from_matrix`].
impl<T: Real> TryFrom<RowMatrix3<T>> for Rotation<T> {
    type Error = Error;
    fn try_from(m: RowMatrix3<T>) -> Result<Self, Error> {
        Rotation::from_matrix(m.into())
    }
}

impl<T: Real> From<Rotation<T>> for RowMatrix3<T> {
    fn from(r: Rotation<T>) -> Self {
        RowMatrix3::from(r.matrix3())
    }
}

/// Checked like [`Rotation::from_matrix`] (the same matrix, stored by columns).
impl<T: Real> TryFrom<ColumnMatrix3<T>> for Rotation<T> {
    type Error = Error;
    fn try_from(m: ColumnMatrix3<T>) -> Result<Self, Error> {
        Rotation::try_from(RowMatrix3::from(m))
    }
}

impl<T: Real> From<Rotation<T>> for ColumnMatrix3<T> {
    fn from(r: Rotation<T>) -> Self {
        ColumnMatrix3::from(RowMatrix3::from(r))
    }
}
