//! Deterministic inputs shared by the suites: coefficient vectors and rotations.

use shkernel::{Real, Rotation, Sh};

/// Pseudo-random coefficients in `[−1, 1)` (xorshift32 from `seed`), the same on every target.
pub fn coeffs<T: Real, const N: usize>(seed: u32) -> Sh<T, N> {
    let mut s = seed | 1;
    Sh::from_array(core::array::from_fn(|_| {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        T::from_f64(s as f64 / 2147483648.0 - 1.0)
    }))
}

/// Unit quaternions `(w, x, y, z)` spread over rotation space (normalised in f64, then rounded:
/// unit within a few ulp of `T`, far inside [`Rotation::tolerance`]), and a quarter turn about
/// +x whose matrix is exact.
pub fn rotations<T: Real>() -> [Rotation<T>; 4] {
    let q = |w: f64, x: f64, y: f64, z: f64| {
        let n = libm::sqrt(w * w + x * x + y * y + z * z);
        let f = |v: f64| T::from_f64(v / n);
        Rotation::from_quaternion(f(w), f(x), f(y), f(z)).unwrap_or_default()
    };
    let o = T::ZERO;
    let i = T::ONE;
    let quarter_x = Rotation::from_matrix([[i, o, o], [o, o, -i], [o, i, o]]).unwrap_or_default();
    [
        q(0.9, 0.3, -0.2, 0.25),
        q(0.1, -0.7, 0.5, 0.4),
        q(-0.4, 0.2, 0.85, -0.3),
        quarter_x,
    ]
}
