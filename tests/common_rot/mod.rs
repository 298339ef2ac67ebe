//! Test helpers for the rotation tests: a seeded generator, random rotations and functions,
//! Gauss–Legendre nodes, and the quadrature reference for the band matrices. Nothing here
//! calls the rotation code under test.
#![allow(dead_code)]

use shkernel::{coeff_count, Direction, Sh};

/// xorshift64* with a splitmix64 seed scramble.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        Rng((z ^ (z >> 31)) | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    /// Uniform in `[-1, 1)`.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
    }
    /// A uniformly random unit quaternion `(w, x, y, z)` (rejection from the 4-cube).
    pub fn quaternion(&mut self) -> [f64; 4] {
        loop {
            let q = [
                self.uniform(),
                self.uniform(),
                self.uniform(),
                self.uniform(),
            ];
            let n2: f64 = q.iter().map(|v| v * v).sum();
            if n2 > 1e-3 && n2 <= 1.0 {
                let n = n2.sqrt();
                return q.map(|v| v / n);
            }
        }
    }
    /// A uniformly random direction.
    pub fn direction(&mut self) -> [f64; 3] {
        loop {
            let v = [self.uniform(), self.uniform(), self.uniform()];
            let n2: f64 = v.iter().map(|v| v * v).sum();
            if n2 > 1e-3 && n2 <= 1.0 {
                let n = n2.sqrt();
                return v.map(|c| c / n);
            }
        }
    }
}

/// The rotation matrix of a unit quaternion, written out here independently of the crate.
pub fn quat_matrix(q: [f64; 4]) -> [[f64; 3]; 3] {
    let [w, x, y, z] = q;
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// `Rᵀ v`.
pub fn mul_t(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    core::array::from_fn(|a| r[0][a] * v[0] + r[1][a] * v[1] + r[2][a] * v[2])
}

pub fn dir(v: [f64; 3]) -> Direction<f64> {
    Direction::new_unchecked(v[0], v[1], v[2])
}

/// Gauss–Legendre nodes and weights on `[-1, 1]` (Newton on `P_n`), exact for degree `2n−1`.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 1..n {
                    let kf = k as f64;
                    (p0, p1) = (p1, ((2.0 * kf + 1.0) * x * p1 - kf * p0) / (kf + 1.0));
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// Quadrature nodes `(ω, weight)` on the sphere exact for polynomials of degree `≤ 2L`:
/// Gauss–Legendre in `z` (`L+1` nodes) times `2L+1` uniform azimuths (exact for trigonometric
/// polynomials of degree `≤ 2L`).
pub fn sphere_rule(lmax: usize) -> Vec<([f64; 3], f64)> {
    let nphi = 2 * lmax + 2;
    let mut out = Vec::new();
    for (z, w) in gauss_legendre(lmax + 1) {
        let rho = (1.0 - z * z).sqrt();
        for k in 0..nphi {
            let phi = 2.0 * std::f64::consts::PI * k as f64 / nphi as f64;
            out.push((
                [rho * phi.cos(), rho * phi.sin(), z],
                w * 2.0 * std::f64::consts::PI / nphi as f64,
            ));
        }
    }
    out
}

/// `D_l[n][m] = ∫ Y_ln(ω) Y_lm(Rᵀω) dω` for every band `l ≤ L`, by exact quadrature:
/// `out[l]` row-major `(2l+1)²`.
pub fn reference_blocks<const N: usize>(r: &[[f64; 3]; 3]) -> Vec<Vec<f64>> {
    let lmax = Sh::<f64, N>::L;
    let mut out: Vec<Vec<f64>> = (0..=lmax)
        .map(|l| vec![0.0; (2 * l + 1) * (2 * l + 1)])
        .collect();
    for (w_pt, wt) in sphere_rule(lmax) {
        let y = Sh::<f64, N>::basis(dir(w_pt));
        let yr = Sh::<f64, N>::basis(dir(mul_t(r, w_pt)));
        for (l, block) in out.iter_mut().enumerate() {
            let (o, w) = (l * l, 2 * l + 1);
            for n in 0..w {
                for m in 0..w {
                    block[n * w + m] += wt * y[o + n] * yr[o + m];
                }
            }
        }
    }
    out
}

/// A random coefficient vector with entries in `[-1, 1)`.
pub fn random_sh<const N: usize>(rng: &mut Rng) -> Sh<f64, N> {
    Sh::from_array(core::array::from_fn(|_| rng.uniform()))
}

pub const fn n(l: usize) -> usize {
    coeff_count(l)
}
