//! serde: no_std, no-alloc `Serialize`/`Deserialize`.
//!
//! Coefficient vectors and matrices are fixed-size sequences (serde's tuple form, so the length
//! is checked on the way in; serde's own array impls stop at 32 elements). A [`Direction`]
//! is `[x, y, z]` and a [`Rotation`] its row-major `[[R_00, R_01, R_02], …]`; both are validated
//! when deserialised (normalised like [`Direction::new`], checked like
//! [`Rotation::from_matrix`]), so bad data is an error, never an invalid value.

use core::fmt;
use core::marker::PhantomData;

use ::serde::de::{Deserialize, Deserializer, Error as _, SeqAccess, Visitor};
use ::serde::ser::{Serialize, SerializeTuple, Serializer};

use crate::{Complex, ComplexSh, DefaultMath, Direction, Math, Real, Rotation, Sh};

fn serialize_array<S: Serializer, T: Serialize, const N: usize>(
    a: &[T; N],
    s: S,
) -> Result<S::Ok, S::Error> {
    let mut t = s.serialize_tuple(N)?;
    for v in a {
        t.serialize_element(v)?;
    }
    t.end()
}

struct ArrayVisitor<T, const N: usize>(PhantomData<T>);

impl<'de, T: Deserialize<'de> + Default + Copy, const N: usize> Visitor<'de>
    for ArrayVisitor<T, N>
{
    type Value = [T; N];
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a sequence of {N} elements")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[T; N], A::Error> {
        let mut out = [T::default(); N];
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = seq
                .next_element()?
                .ok_or_else(|| A::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<T>()?.is_some() {
            return Err(A::Error::invalid_length(N + 1, &self));
        }
        Ok(out)
    }
}

fn deserialize_array<
    'de,
    D: Deserializer<'de>,
    T: Deserialize<'de> + Default + Copy,
    const N: usize,
>(
    d: D,
) -> Result<[T; N], D::Error> {
    d.deserialize_tuple(N, ArrayVisitor::<T, N>(PhantomData))
}

impl<T: Real + Serialize, const N: usize> Serialize for Sh<T, N> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serialize_array(&self.coeffs, s)
    }
}

impl<'de, T: Real + Deserialize<'de>, const N: usize> Deserialize<'de> for Sh<T, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        deserialize_array(d).map(Sh::from_array)
    }
}

impl<T: Real + Serialize> Serialize for Complex<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serialize_array(&[self.re, self.im], s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for Complex<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        deserialize_array(d).map(|[re, im]| Complex::new(re, im))
    }
}

impl<T: Real + Serialize, const N: usize> Serialize for ComplexSh<T, N> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serialize_array(&self.coeffs, s)
    }
}

impl<'de, T: Real + Deserialize<'de>, const N: usize> Deserialize<'de> for ComplexSh<T, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut out = ComplexSh::zero();
        out.coeffs = deserialize_array(d)?;
        Ok(out)
    }
}

impl<T: Real + Serialize> Serialize for Direction<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serialize_array(&self.to_array(), s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for Direction<T>
where
    DefaultMath: Math<T>,
{
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let [x, y, z] = deserialize_array(d)?;
        Direction::new(x, y, z).map_err(D::Error::custom)
    }
}

impl<T: Real + Serialize> Serialize for Rotation<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let m = self.matrix3();
        let mut t = s.serialize_tuple(3)?;
        for row in &m {
            t.serialize_element(&RowRef(row))?;
        }
        t.end()
    }
}

struct RowRef<'a, T>(&'a [T; 3]);

impl<T: Serialize> Serialize for RowRef<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serialize_array(self.0, s)
    }
}

#[derive(Clone, Copy, Default)]
struct Row<T>([T; 3]);

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for Row<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        deserialize_array(d).map(Row)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for Rotation<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let rows: [Row<T>; 3] = deserialize_array(d)?;
        Rotation::from_matrix(rows.map(|r| r.0)).map_err(D::Error::custom)
    }
}
