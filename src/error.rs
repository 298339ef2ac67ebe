//! The crate's one error type.

use core::fmt;

/// Everything the checked APIs can reject. Checked functions return `Result<_, Error>` and never
/// panic or produce NaN from bad input; each variant names what was wrong.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Error {
    /// A vector that must have a direction was zero.
    ZeroVector,
    /// An input was NaN or infinite.
    NonFinite,
    /// An angle, size, count or other parameter was outside its documented domain.
    OutOfDomain,
    /// A matrix was not orthonormal within the stated tolerance.
    NotOrthonormal,
    /// A matrix had determinant −1 (a reflection), not +1.
    NotProperRotation,
    /// A quaternion's norm was not 1 within the stated tolerance.
    NotUnitQuaternion,
    /// Slice lengths or image sizes did not match what the call requires.
    SizeMismatch,
    /// A fixed-capacity container was full.
    CapacityExceeded,
    /// The samples do not determine the coefficients (a singular or too ill-conditioned system).
    Underdetermined,
    /// An operation found no admissible answer (for example no window makes a function
    /// non-negative).
    NoSolution,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Error::ZeroVector => "zero vector has no direction",
            Error::NonFinite => "input is NaN or infinite",
            Error::OutOfDomain => "parameter outside its domain",
            Error::NotOrthonormal => "matrix is not orthonormal",
            Error::NotProperRotation => "matrix has determinant -1",
            Error::NotUnitQuaternion => "quaternion is not unit length",
            Error::SizeMismatch => "sizes do not match",
            Error::CapacityExceeded => "capacity exceeded",
            Error::Underdetermined => "samples do not determine the coefficients",
            Error::NoSolution => "no admissible solution",
        })
    }
}

impl core::error::Error for Error {}
