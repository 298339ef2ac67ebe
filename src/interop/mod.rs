//! Interop with engine, GPU-upload and serialisation crates, each behind its own feature.
//!
//! | feature | what |
//! |---|---|
//! | `glam` | [`Direction`](crate::Direction) ⇄ `Vec3`/`DVec3`; [`Rotation`](crate::Rotation) ⇄ `Quat`/`DQuat`, `Mat3`/`DMat3` |
//! | `mint` | [`Direction`](crate::Direction) ⇄ `Vector3`; [`Rotation`](crate::Rotation) ⇄ `RowMatrix3`/`ColumnMatrix3`, ← `Quaternion` |
//! | `bytemuck` | `Pod`/`Zeroable` for [`Sh`](crate::Sh) and `GpuShRgb` |
//! | `serde` | `Serialize`/`Deserialize` for [`Sh`](crate::Sh), [`Direction`](crate::Direction), [`Rotation`](crate::Rotation), [`Complex`](crate::Complex), [`ComplexSh`](crate::ComplexSh) |
//!
//! The `f64` forms (`DVec3`, `DQuat`, `DMat3`, `f64` mint types) need the `libm` backend, like `f64`
//! itself.
//!
//! Conversions into validated types ([`Direction`](crate::Direction), [`Rotation`](crate::Rotation))
//! are `TryFrom` and check exactly as the crate's own checked constructors do; conversions out
//! are `From`.

#[cfg(feature = "glam")]
mod glam;
#[cfg(feature = "bytemuck")]
pub(crate) mod gpu;
#[cfg(feature = "mint")]
mod mint;
#[cfg(feature = "serde")]
mod serde;
