//! Test helpers shared by the foundation tests: a deterministic PRNG, Gauss–Legendre nodes,
//! Legendre polynomials, and the reader for the mpmath reference data. All written
//! independently of the library code they check.
#![allow(dead_code)]

/// SplitMix64: small, deterministic, good enough for test inputs.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// A uniformly distributed unit vector (Archimedes: z uniform, φ uniform).
    pub fn unit(&mut self) -> [f64; 3] {
        let z = 2.0 * self.uniform() - 1.0;
        let phi = 2.0 * std::f64::consts::PI * self.uniform();
        let r = (1.0 - z * z).max(0.0).sqrt();
        [r * phi.cos(), r * phi.sin(), z]
    }
}

/// Legendre polynomial P_l(x) by Bonnet's recurrence.
pub fn legendre(l: usize, x: f64) -> f64 {
    let (mut p0, mut p1) = (1.0, x);
    if l == 0 {
        return 1.0;
    }
    for k in 2..=l {
        let k = k as f64;
        let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    p1
}

/// Gauss–Legendre nodes and weights on [−1, 1] (n points, exact for degree ≤ 2n−1), by Newton
/// iteration on P_n from Chebyshev starting points.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let k = k as f64;
                let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pn1 = if n == 0 { 0.0 } else { p0 };
            dp = n as f64 * (x * pn - pn1) / (x * x - 1.0);
            let dx = pn / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// A product rule on the sphere, exact for every polynomial of degree ≤ `deg` restricted to it:
/// ⌈(deg+1)/2⌉ Gauss–Legendre nodes in z times `deg+1` equally spaced φ.
/// Returns (unit vector, weight) pairs; the weights sum to 4π.
pub fn sphere_rule(deg: usize) -> Vec<([f64; 3], f64)> {
    let nz = deg / 2 + 1;
    let nphi = deg + 1;
    let mut pts = Vec::with_capacity(nz * nphi);
    for (z, wz) in gauss_legendre(nz) {
        let r = (1.0 - z * z).sqrt();
        for j in 0..nphi {
            let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / nphi as f64;
            pts.push((
                [r * phi.cos(), r * phi.sin(), z],
                wz * 2.0 * std::f64::consts::PI / nphi as f64,
            ));
        }
    }
    pts
}

/// One record of the reference data: the raw input triple and `(L+1)²` values.
pub struct Record {
    pub input: [f64; 3],
    pub values: Vec<f64>,
}

/// Read a reference file of tests/data (format in tests/reference/README.md).
pub fn read_reference(name: &str) -> (usize, Vec<Record>) {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap()) as usize;
    let f64_at = |o: usize| f64::from_le_bytes(bytes[o..o + 8].try_into().unwrap());
    let (d, l) = (u32_at(0), u32_at(4));
    let n = (l + 1) * (l + 1);
    assert_eq!(bytes.len(), 8 + d * (3 + n) * 8, "{path}: size");
    let mut recs = Vec::with_capacity(d);
    for r in 0..d {
        let base = 8 + r * (3 + n) * 8;
        let input = [f64_at(base), f64_at(base + 8), f64_at(base + 16)];
        let values = (0..n).map(|i| f64_at(base + 24 + 8 * i)).collect();
        recs.push(Record { input, values });
    }
    (l, recs)
}
