//! Sampling directions and inverse matrices for the rotation of real SH bands.
//!
//! For band `l` the crate's sampling rotation evaluates the band at `2l+1` rotated directions
//! `p_i` and multiplies by `A⁻¹`, `A_in = Y_ln(p_i)`. The error of that solve grows with
//! `κ₂(A)`, so the directions are optimised here, offline and deterministically:
//!
//! * `A Aᵀ = (2l+1)/(4π) · (P_l(p_i·p_j))_ij` (addition theorem), so the singular values of `A`
//!   are the square roots of the eigenvalues of a Gram matrix built from Legendre polynomials
//!   of pairwise dot products: rotation invariant, and cheap to differentiate.
//! * Stage 1 minimises the frame potential `Σ_{i≠j} P_l(p_i·p_j)²` (the spread of the
//!   eigenvalues about their fixed mean, since the trace is constant) by projected gradient
//!   descent on the sphere.
//! * Stage 2 minimises a smooth majorant of `λ_max/λ_min`,
//!   `Φ_q = (Σ μ_k^q)^{1/q} (Σ μ_k^{−q})^{1/q}` for `q = 8, 32, 128, 512`, with gradient
//!   `∂λ_k/∂G = v_k v_kᵀ` from a cyclic Jacobi eigensolver; `Φ_q → κ₂(A)²` as `q` grows.
//! * Each band is optimised from one starting set drawn by a seeded xorshift generator
//!   (rejection sampling in the cube). The seeds in [`SEEDS`] are the best of a multi-start
//!   search (`cargo test -p shkernel-codegen --release -- --ignored --nocapture
//!   rotation_search`); regenerating reruns the full optimisation from those seeds.
//!
//! [`optimise_nested`] is the experiment behind the choice of independent sets: nested sets
//! (band `l` on the first `2l+1` directions of one sequence, so that one rotated direction
//! would serve every band) reach only `κ₂ ≈ 7–10` for `l ≤ 12` (`rotation_nested_search`).
//!
//! Only IEEE arithmetic and `sqrt` are used (`q`-th roots are repeated square roots), so the
//! output is bit-identical on every machine. `A` is evaluated and inverted in double-double,
//! and printed correctly rounded to `f64` (and rounded again to `f32`).

use std::fmt::Write;

use crate::dd::Dd;

/// Bands with stored tables: `2..=MAX_TABLE_L` (band 0 is invariant, band 1 is a permutation
/// of the rotation matrix). Above it the crate uses the Ivanic–Ruedenberg recurrence.
pub const MAX_TABLE_L: usize = 16;

/// `(l, seed)`: the starting set that gave the best `κ₂` in the multi-start search. Band 2
/// is the exception: it stores the fixed [`axis_set`] (seed 0, unused), whose structure the
/// crate's band-2 kernel exploits; the optimised set reached 1.5485.
pub const SEEDS: [(usize, u64); MAX_TABLE_L - 1] = [
    (2, 0),   // the axis set, kappa 2.7365
    (3, 20),  // kappa 1.6866
    (4, 3),   // kappa 2.0244
    (5, 24),  // kappa 2.2293
    (6, 2),   // kappa 2.4676
    (7, 11),  // kappa 2.5395
    (8, 23),  // kappa 2.8618
    (9, 19),  // kappa 2.9697
    (10, 3),  // kappa 3.0773
    (11, 17), // kappa 3.3220
    (12, 20), // kappa 3.4567
    (13, 12), // kappa 3.6002
    (14, 19), // kappa 3.7478
    (15, 13), // kappa 3.7897
    (16, 15), // kappa 3.8704
];

/// xorshift64* (Vigna): tiny, deterministic, good enough for starting points.
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Self {
        // splitmix64 scrambles small seeds into a non-zero state.
        let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        Rng((z ^ (z >> 31)) | 1)
    }
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    /// Uniform in `[-1, 1)` with 53 random bits.
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
    }
    /// Uniform on the sphere by rejection from the cube (no transcendental functions).
    pub(crate) fn direction(&mut self) -> [f64; 3] {
        loop {
            let v = [self.uniform(), self.uniform(), self.uniform()];
            let r2 = dot(v, v);
            if r2 > 1e-4 && r2 <= 1.0 {
                return normalize(v);
            }
        }
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn normalize(v: [f64; 3]) -> [f64; 3] {
    let r = dot(v, v).sqrt();
    [v[0] / r, v[1] / r, v[2] / r]
}

/// `(P_l(t), P_l'(t))` by the three-term recurrences.
fn legendre(l: usize, t: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, t);
    let (mut d0, mut d1) = (0.0, 1.0);
    if l == 0 {
        return (1.0, 0.0);
    }
    for k in 1..l {
        let kf = k as f64;
        let p2 = ((2.0 * kf + 1.0) * t * p1 - kf * p0) / (kf + 1.0);
        let d2 = d0 + (2.0 * kf + 1.0) * p1;
        (p0, p1, d0, d1) = (p1, p2, d1, d2);
    }
    (p1, d1)
}

/// A dense symmetric matrix, row-major.
#[derive(Clone)]
pub struct Sym {
    pub n: usize,
    pub a: Vec<f64>,
}

/// Eigenvalues (ascending) and eigenvectors (columns of `v`, row-major `n×n`) of a symmetric
/// matrix by the cyclic Jacobi method, to full `f64` accuracy.
pub fn jacobi_eigen(m: &Sym) -> (Vec<f64>, Vec<f64>) {
    let n = m.n;
    let mut a = m.a.clone();
    let mut v = vec![0.0; n * n];
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    for _sweep in 0..100 {
        let mut off = 0.0;
        let mut diag = 0.0;
        for i in 0..n {
            diag += a[i * n + i] * a[i * n + i];
            for j in i + 1..n {
                off += a[i * n + j] * a[i * n + j];
            }
        }
        if off <= 1e-36 * diag {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k * n + p], a[k * n + q]);
                    a[k * n + p] = c * akp - s * akq;
                    a[k * n + q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p * n + k], a[q * n + k]);
                    a[p * n + k] = c * apk - s * aqk;
                    a[q * n + k] = s * apk + c * aqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k * n + p], v[k * n + q]);
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    // Sort ascending, permuting eigenvector columns alongside.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| a[i * n + i].total_cmp(&a[j * n + j]));
    let w: Vec<f64> = order.iter().map(|&i| a[i * n + i]).collect();
    let mut vs = vec![0.0; n * n];
    for (c, &i) in order.iter().enumerate() {
        for k in 0..n {
            vs[k * n + c] = v[k * n + i];
        }
    }
    (w, vs)
}

/// The Gram matrix `(P_l(p_i·p_j))` (the `(2l+1)/(4π)` factor dropped) and the derivative
/// values `P_l'(p_i·p_j)`.
fn gram(l: usize, p: &[[f64; 3]]) -> (Sym, Vec<f64>) {
    let n = p.len();
    let mut g = vec![0.0; n * n];
    let mut d = vec![0.0; n * n];
    for i in 0..n {
        g[i * n + i] = 1.0;
        for j in i + 1..n {
            let (v, dv) = legendre(l, dot(p[i], p[j]));
            g[i * n + j] = v;
            g[j * n + i] = v;
            d[i * n + j] = dv;
            d[j * n + i] = dv;
        }
    }
    (Sym { n, a: g }, d)
}

/// `κ₂(A_l) = √(λ_max/λ_min)` of the Gram matrix of the set.
pub fn condition(l: usize, p: &[[f64; 3]]) -> f64 {
    let (g, _) = gram(l, p);
    let (w, _) = jacobi_eigen(&g);
    (w[w.len() - 1] / w[0]).sqrt()
}

/// `x^(1/2^k)` by repeated square roots.
fn root_pow2(mut x: f64, k: u32) -> f64 {
    for _ in 0..k {
        x = x.sqrt();
    }
    x
}

/// `x^(2^k)` by repeated squaring.
fn pow_pow2(mut x: f64, k: u32) -> f64 {
    for _ in 0..k {
        x *= x;
    }
    x
}

/// Objective value and gradient `∂/∂G` (as a dense symmetric matrix) of one stage.
/// `k = None`: frame potential. `k = Some(e)`: `Φ_q`, `q = 2^e`.
fn objective(l: usize, p: &[[f64; 3]], k: Option<u32>) -> (f64, Vec<f64>, Vec<f64>) {
    let (g, d) = gram(l, p);
    let n = g.n;
    match k {
        None => {
            let f: f64 = g.a.iter().map(|v| v * v).sum();
            // ∂F/∂G_ij = 2 G_ij (the constant diagonal does not move).
            let w: Vec<f64> = g.a.iter().map(|v| 2.0 * v).collect();
            (f, w, d)
        }
        Some(e) => {
            let (lam, v) = jacobi_eigen(&g);
            let (lo, hi) = (lam[0], lam[n - 1]);
            if lo <= 0.0 {
                return (f64::INFINITY, vec![0.0; n * n], d);
            }
            let s: Vec<f64> = lam.iter().map(|&x| pow_pow2(x / hi, e)).collect();
            let t: Vec<f64> = lam.iter().map(|&x| pow_pow2(lo / x, e)).collect();
            let (ss, st): (f64, f64) = (s.iter().sum(), t.iter().sum());
            let phi = (hi / lo) * root_pow2(ss, e) * root_pow2(st, e);
            // d log Φ / dλ_k = s_k/(λ_k Σs) − t_k/(λ_k Σt).
            let wk: Vec<f64> = (0..n).map(|c| (s[c] / ss - t[c] / st) / lam[c]).collect();
            let mut w = vec![0.0; n * n];
            for i in 0..n {
                for j in 0..n {
                    let mut acc = 0.0;
                    for c in 0..n {
                        acc += v[i * n + c] * wk[c] * v[j * n + c];
                    }
                    w[i * n + j] = acc;
                }
            }
            (phi, w, d)
        }
    }
}

/// The summed objective of `bands` (band `l` on the first `2l+1` directions) and its gradient
/// with respect to each direction, `∂/∂p_i = 2 Σ_j W_ij P_l'(p_i·p_j) p_j` (not yet projected).
fn value_grad(bands: &[usize], p: &[[f64; 3]], k: Option<u32>) -> (f64, Vec<[f64; 3]>) {
    let mut total = 0.0;
    let mut grad = vec![[0.0; 3]; p.len()];
    for &l in bands {
        let n = 2 * l + 1;
        let (f, w, d) = objective(l, &p[..n], k);
        total += f;
        for i in 0..n {
            for j in 0..n {
                if i != j {
                    let c = 2.0 * w[i * n + j] * d[i * n + j];
                    for a in 0..3 {
                        grad[i][a] += c * p[j][a];
                    }
                }
            }
        }
    }
    (total, grad)
}

/// One stage of projected gradient descent with an adaptive step (in radians).
fn descend(bands: &[usize], p: &mut [[f64; 3]], k: Option<u32>, iters: usize) {
    let n = p.len();
    let (mut f, mut grad) = value_grad(bands, p, k);
    let mut step = 0.05;
    for _ in 0..iters {
        // Project onto the tangent plane at each p_i.
        let mut gmax: f64 = 0.0;
        for i in 0..n {
            let r = dot(grad[i], p[i]);
            for a in 0..3 {
                grad[i][a] -= r * p[i][a];
            }
            gmax = gmax.max(dot(grad[i], grad[i]).sqrt());
        }
        if gmax == 0.0 || !f.is_finite() {
            break;
        }
        loop {
            let trial: Vec<[f64; 3]> = (0..n)
                .map(|i| {
                    let s = step / gmax;
                    normalize([
                        p[i][0] - s * grad[i][0],
                        p[i][1] - s * grad[i][1],
                        p[i][2] - s * grad[i][2],
                    ])
                })
                .collect();
            let (ft, gt) = value_grad(bands, &trial, k);
            if ft < f {
                p.copy_from_slice(&trial);
                (f, grad) = (ft, gt);
                step *= 1.5;
                break;
            }
            step *= 0.5;
            if step < 1e-10 {
                return;
            }
        }
    }
}

/// Nested sets: `2·lmax+1` directions of which band `l` uses the first `2l+1`, optimised for
/// all bands `2..=lmax` at once (summed objectives).
pub fn optimise_nested(lmax: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = Rng::new(seed ^ 0x6e65_7374);
    let mut p: Vec<[f64; 3]> = (0..2 * lmax + 1).map(|_| rng.direction()).collect();
    let bands: Vec<usize> = (2..=lmax).collect();
    descend(&bands, &mut p, None, 300);
    for e in [3, 5, 7, 9] {
        descend(&bands, &mut p, Some(e), 150);
    }
    p
}

/// Band 2's stored set: `x̂, ẑ, (x̂+ŷ)/√2, (x̂+ẑ)/√2, (ŷ+ẑ)/√2` (Filament's, after Hable
/// 2014; `κ₂ ≈ 2.74`, within the bound of 4). Less well conditioned than an optimised
/// set, but `Rᵀp_i` are rows of `R` and sums of two, the band-2 values there are the quadratic
/// forms `r_jᵀ P r_k` of those rows, and `A⁻¹` is sparse with entries `±1/2`, `1` and `√3/2`
/// (in units of the band's normalisation): the crate rotates band 2 by two 3×3 products
/// (`src/rotation/sampling.rs`, `band2`), half the work of a general set.
pub fn axis_set() -> Vec<[f64; 3]> {
    let n = std::f64::consts::FRAC_1_SQRT_2;
    vec![
        [1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [n, n, 0.0],
        [n, 0.0, n],
        [0.0, n, n],
    ]
}

/// The stored set of band `l`: [`axis_set`] for band 2, else [`optimise`]`(l, seed)`.
pub fn stored_set(l: usize, seed: u64) -> Vec<[f64; 3]> {
    if l == 2 {
        axis_set()
    } else {
        optimise(l, seed)
    }
}

/// The optimised set of `2l+1` directions for band `l` from a seed.
pub fn optimise(l: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = Rng::new(seed ^ ((l as u64) << 32));
    let mut p: Vec<[f64; 3]> = (0..2 * l + 1).map(|_| rng.direction()).collect();
    descend(&[l], &mut p, None, 300);
    for e in [3, 5, 7, 9] {
        descend(&[l], &mut p, Some(e), 150);
    }
    p
}

/// `Q̄`-recurrence band `l` at the unit vector `p`, in double-double: `Y_l,m(p)` for
/// `m = −l..=l` (the crate's no-Condon–Shortley real basis, see `src/recurrence.rs`).
pub fn band_dd(l: usize, p: [f64; 3]) -> Vec<Dd> {
    band_dd_at(l, [Dd::new(p[0]), Dd::new(p[1]), Dd::new(p[2])])
}

/// [`band_dd`] at a double-double point.
pub fn band_dd_at(l: usize, [x, y, z]: [Dd; 3]) -> Vec<Dd> {
    let one = Dd::new(1.0);
    let mut out = vec![Dd::new(0.0); 2 * l + 1];
    let (mut c, mut s) = (one, Dd::new(0.0));
    let mut qmm = (one / (Dd::new(4.0) * Dd::PI)).sqrt();
    for m in 0..=l {
        let mi = m as i64;
        if m > 0 {
            qmm = qmm
                * Dd::ratio(
                    if m == 1 { 3 } else { 2 * mi + 1 },
                    if m == 1 { 1 } else { 2 * mi },
                )
                .sqrt();
            (c, s) = (x * c - y * s, x * s + y * c);
        }
        // Q̄_l^m from Q̄_m^m up the column.
        let (mut q2, mut q1) = (Dd::new(0.0), qmm);
        for k in m + 1..=l {
            let ki = k as i64;
            let q = if k == m + 1 {
                Dd::from_int(2 * mi + 3).sqrt() * z * q1
            } else {
                let a = Dd::ratio(4 * ki * ki - 1, ki * ki - mi * mi).sqrt();
                let b = Dd::ratio(
                    ((ki - 1) * (ki - 1) - mi * mi) * (2 * ki + 1),
                    (2 * ki - 3) * (ki * ki - mi * mi),
                )
                .sqrt();
                a * z * q1 - b * q2
            };
            (q2, q1) = (q1, q);
        }
        if m == 0 {
            out[l] = q1;
        } else {
            out[l + m] = q1 * c;
            out[l - m] = q1 * s;
        }
    }
    out
}

/// `A⁻¹` (row-major, `g_n = Σ_i A⁻¹_ni c_i`) of `A_in = Y_ln(p_i)`, by Gauss–Jordan elimination
/// with partial pivoting in double-double.
pub fn inverse_dd(l: usize, p: &[[f64; 3]]) -> Vec<Dd> {
    invert_dd(2 * l + 1, p.iter().flat_map(|&pi| band_dd(l, pi)).collect())
}

/// The inverse of the row-major `n×n` matrix `a`, by Gauss–Jordan elimination with partial
/// pivoting in double-double.
pub fn invert_dd(n: usize, mut a: Vec<Dd>) -> Vec<Dd> {
    let zero = Dd::new(0.0);
    let mut inv = vec![zero; n * n];
    for i in 0..n {
        inv[i * n + i] = Dd::new(1.0);
    }
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i * n + col].hi.abs().total_cmp(&a[j * n + col].hi.abs()))
            .expect("non-empty");
        for k in 0..n {
            a.swap(col * n + k, piv * n + k);
            inv.swap(col * n + k, piv * n + k);
        }
        let d = a[col * n + col];
        for k in 0..n {
            a[col * n + k] = a[col * n + k] / d;
            inv[col * n + k] = inv[col * n + k] / d;
        }
        for r in 0..n {
            if r != col {
                let f = a[r * n + col];
                for k in 0..n {
                    a[r * n + k] = a[r * n + k] - f * a[col * n + k];
                    inv[r * n + k] = inv[r * n + k] - f * inv[col * n + k];
                }
            }
        }
    }
    inv
}

pub(crate) fn lit64(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains('.') || s.contains('e') {
        s
    } else {
        format!("{s}.0")
    }
}

fn lit32(v: f64) -> String {
    let s = format!("{:?}", v as f32);
    if s.contains('.') || s.contains('e') {
        s
    } else {
        format!("{s}.0")
    }
}

pub(crate) fn array(s: &mut String, doc: &str, name: &str, ty: &str, vals: &[f64], per_row: usize) {
    let lit = if ty == "f32" { lit32 } else { lit64 };
    writeln!(s, "{doc}\nstatic {name}: [{ty}; {}] = [", vals.len()).unwrap();
    for row in vals.chunks(per_row) {
        let items: Vec<String> = row.iter().map(|&v| lit(v)).collect();
        writeln!(s, "    {},", items.join(", ")).unwrap();
    }
    writeln!(s, "];").unwrap();
}

/// Bands with generated straight-line evaluation (`BandL`, below); the stored bands above it
/// evaluate by the crate's recurrence (`Recur`). The same limit as the unrolled evaluation.
pub const MAX_POLY_L: usize = crate::eval::MAX_UNROLLED_L;

/// Bands whose one-vector rotation folds the coefficients into the evaluation (`Poly::dot`
/// generated); above it the channels share the band's values (measured in `sampling.rs`), so
/// those bands get only `values` and the trait's default `dot`.
pub const FOLD_MAX_L: usize = 3;

/// `Q̄_l^m` of band `l` for `m = 0..=l` in the homogeneous form of `codegen/src/eval.rs`:
/// `(c_k)` of `z^p Σ_k c_k t^k u^(n−k)` and `p`.
fn band_columns(l: usize) -> Vec<(Vec<Dd>, usize)> {
    (0..=l)
        .map(|m| {
            let deg = l - m;
            let col = crate::eval::column(m, l);
            (crate::eval::homogeneous(&col[deg], deg), deg % 2)
        })
        .collect()
}

/// `Σ_k c_k t^k u^(n−k)` by Horner in `t` with the `u` powers, as `codegen/src/eval.rs` writes
/// it; with `monic`, divided by `c_n` (the caller folds `c_n` into its scalar factor), and
/// `None` when that leaves the constant 1.
fn horner(c: &[Dd], monic: bool) -> Option<String> {
    let n = c.len() - 1;
    let coef = |k: usize| if monic { c[k] / c[n] } else { c[k] };
    let lit = |v: Dd| crate::eval::lit(v);
    if n == 0 {
        return (!monic).then(|| format!("k({})", lit(c[0])));
    }
    let mut h = if monic {
        "t".to_string()
    } else {
        format!("k({}) * t", lit(c[n]))
    };
    for kk in (0..n).rev() {
        let term = format!("k({}) * u{}", lit(coef(kk)), n - kk);
        h = if kk + 1 == n {
            format!("{h} + {term}")
        } else {
            format!("({h}) * t + {term}")
        };
    }
    Some(h)
}

/// `e · z` (or `z` for `e = 1`) when `odd`.
fn times_z(e: Option<String>, odd: bool) -> Option<String> {
    match (e, odd) {
        (e, false) => e,
        (None, true) => Some("z".to_string()),
        (Some(e), true) if e.starts_with("k(") && !e.contains(' ') => Some(format!("{e} * z")),
        (Some(e), true) => Some(format!("({e}) * z")),
    }
}

/// The shared start of both band functions: `t`, the powers of `u` and `(C_m, S_m)`.
fn prelude(s: &mut String, l: usize) {
    writeln!(s, "        let (t, u1) = (z * z, x * x + y * y);").unwrap();
    for e in 2..=l / 2 {
        writeln!(s, "        let u{e} = u{} * u{};", e / 2, e - e / 2).unwrap();
    }
    for m in 1..=l {
        match m {
            1 => writeln!(s, "        let (c1, s1) = (x, y);").unwrap(),
            2 => writeln!(
                s,
                "        let (c2, s2) = ((x - y) * (x + y), (x + x) * y);"
            )
            .unwrap(),
            _ => writeln!(
                s,
                "        let (c{m}, s{m}) = (x * c{p} - y * s{p}, x * s{p} + y * c{p});",
                p = m - 1
            )
            .unwrap(),
        }
    }
}

/// `BandL`: band `l` of the basis at `P` directions at once, and its dot product with a
/// coefficient band.
fn poly(s: &mut String, l: usize) {
    let w = 2 * l + 1;
    let cols = band_columns(l);
    writeln!(
        s,
        "\n/// Band {l}, straight-line: `Y_l^{{±m}} = Q̄_l^m · (C_m, S_m)` in homogeneous form.\n\
         pub(crate) struct Band{l};\n\n\
         impl Poly<{w}> for Band{l} {{"
    )
    .unwrap();
    if l <= FOLD_MAX_L {
        fold(s, l, w, &cols);
    }
    writeln!(
        s,
        "\x20   #[inline(always)]\n\
         \x20   fn values<T: Real, const P: usize>(x: V<T, P>, y: V<T, P>, z: V<T, P>) -> [V<T, P>; {w}] {{\n\
         \x20       let k = |v: f64| V::<T, P>::splat(T::from_f64(v));"
    )
    .unwrap();
    prelude(s, l);
    writeln!(s, "        let mut o = [k(0.0); {w}];").unwrap();
    for (m, (c, p)) in cols.iter().enumerate() {
        let q = times_z(horner(c, false), *p == 1).expect("not monic");
        if m == 0 {
            writeln!(s, "        o[{l}] = {q};").unwrap();
        } else {
            writeln!(s, "        let q{m} = {q};").unwrap();
            writeln!(s, "        o[{}] = q{m} * c{m};", l + m).unwrap();
            writeln!(s, "        o[{}] = q{m} * s{m};", l - m).unwrap();
        }
    }
    writeln!(s, "        o\n    }}\n}}").unwrap();
}

/// The folded `dot` of band `l`: `Σ_m Q̄_l^m·(f_{+m} C_m + f_{−m} S_m)`, `Q̄`'s leading constant
/// moved into `f`.
fn fold(s: &mut String, l: usize, w: usize, cols: &[(Vec<Dd>, usize)]) {
    let lit = crate::eval::lit;
    writeln!(
        s,
        "\x20   #[inline(always)]\n\
         \x20   fn dot<T: Real, const P: usize>(x: V<T, P>, y: V<T, P>, z: V<T, P>, f: &[T; {w}]) -> V<T, P> {{\n\
         \x20       let k = |v: f64| V::<T, P>::splat(T::from_f64(v));\n\
         \x20       let kf = |a: T, v: f64| V::<T, P>::splat(a * T::from_f64(v));"
    )
    .unwrap();
    prelude(s, l);
    for (m, (c, p)) in cols.iter().enumerate() {
        let lead = lit(c[c.len() - 1]);
        let q = times_z(horner(c, true), *p == 1);
        let term = if m == 0 {
            let q = q.expect("band l ≥ 2 has a non-constant Q̄_l^0");
            format!("kf(f[{l}], {lead}) * ({q})")
        } else {
            let inner = format!(
                "kf(f[{}], {lead}) * c{m} + kf(f[{}], {lead}) * s{m}",
                l + m,
                l - m
            );
            match q {
                None => inner,
                Some(q) if q.contains(' ') => format!("({q}) * ({inner})"),
                Some(q) => format!("{q} * ({inner})"),
            }
        };
        match (m == 0, m == l) {
            (true, _) => writeln!(s, "        let acc = {term};").unwrap(),
            (false, false) => writeln!(s, "        let acc = acc + {term};").unwrap(),
            (false, true) => writeln!(s, "        acc + {term}").unwrap(),
        }
    }
    writeln!(s, "    }}\n").unwrap();
}

/// Source text of `src/generated/rotation.rs`.
pub fn source() -> String {
    let mut s = String::new();
    s.push_str(
        "// @generated by shkernel-codegen (codegen/src/rotation.rs): do not edit; run\n\
         // `cargo run -p shkernel-codegen` after changing the generator.\n\
         //! Sampling directions `p_i` and `A⁻¹` (`A_in = Y_ln(p_i)`) for bands `2..=MAX_TABLE_L`,\n\
         //! optimised for a small `κ₂(A)`, one `static` per band, layout and precision so that a\n\
         //! binary links only the bands, layouts and precision it uses; and band `l ≤ MAX_POLY_L`\n\
         //! of the basis as straight-line code in the homogeneous form of codegen/src/eval.rs.\n\
         #![allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]\n\
         #![allow(clippy::too_many_lines)]\n\n\
         use crate::rotation::sampling::{lanes, Band, Poly, Recur, V};\n\
         use crate::Real;\n\n",
    );
    writeln!(
        s,
        "/// The largest band with a stored direction set.\npub(crate) const MAX_TABLE_L: usize = {MAX_TABLE_L};\n"
    )
    .unwrap();
    writeln!(
        s,
        "/// The largest band whose `BandL` has the folded `Poly::dot` (see `sampling::Direct`).\npub(crate) const FOLD_MAX_L: usize = {FOLD_MAX_L};\n"
    )
    .unwrap();
    let mut kappas = vec![1.0, 1.0];
    let mut body = String::new();
    for &(l, seed) in &SEEDS {
        let p = stored_set(l, seed);
        let kappa = condition(l, &p);
        kappas.push(kappa);
        let inv: Vec<f64> = inverse_dd(l, &p).iter().map(|v| v.f64()).collect();
        let flat: Vec<f64> = p.iter().flatten().copied().collect();
        let n = 2 * l + 1;
        let soa: Vec<f64> = (0..3).flat_map(|a| p.iter().map(move |d| d[a])).collect();
        let invt: Vec<f64> = (0..n * n).map(|k| inv[(k % n) * n + k / n]).collect();
        for ty in ["f64", "f32"] {
            let origin = if l == 2 {
                "the axis set".to_string()
            } else {
                format!("seed {seed}")
            };
            let doc = format!(
                "/// Band {l}: {n} directions `(x, y, z)` (κ₂(A) = {kappa:.4}, {origin}), {ty}."
            );
            array(
                &mut body,
                &doc,
                &format!("DIRS_{l}_{}", ty.to_uppercase()),
                ty,
                &flat,
                3,
            );
        }
        for ty in ["f64", "f32"] {
            let doc = format!("/// Band {l}: `A⁻¹`, row-major ({n}×{n}), {ty}.");
            array(
                &mut body,
                &doc,
                &format!("AINV_{l}_{}", ty.to_uppercase()),
                ty,
                &inv,
                n,
            );
        }
        for ty in ["f64", "f32"] {
            let doc = format!(
                "/// Band {l}: the directions by component (all `x`, all `y`, all `z`), {ty}."
            );
            array(
                &mut body,
                &doc,
                &format!("DIRT_{l}_{}", ty.to_uppercase()),
                ty,
                &soa,
                n,
            );
        }
        for ty in ["f64", "f32"] {
            let doc = format!("/// Band {l}: `A⁻¹` transposed (row `i` is column `i`), {ty}.");
            array(
                &mut body,
                &doc,
                &format!("AINVT_{l}_{}", ty.to_uppercase()),
                ty,
                &invt,
                n,
            );
        }
    }
    let ks: Vec<String> = kappas.iter().map(|&k| lit64(k)).collect();
    writeln!(
        s,
        "/// `κ₂(A_l)` of the stored sets, `l = 0..=MAX_TABLE_L` (bands 0 and 1 need no set: 1).\n\
         pub(crate) const KAPPA: [f64; {}] = [{}];\n",
        kappas.len(),
        ks.join(", ")
    )
    .unwrap();
    s.push_str(&body);
    let pick = |l: usize, d: &str, a: &str| {
        format!("T::pick(&{d}_{l}_F32, &{d}_{l}_F64), T::pick(&{a}_{l}_F32, &{a}_{l}_F64)")
    };
    s.push_str(
        "\n/// Run `k.band` for every stored band `2..=min(lmax, MAX_TABLE_L)`, in order, with the\n\
         /// rotation matrix, the band's evaluation, directions by component and `A⁻¹` transposed. With a constant\n\
         /// `lmax` the untaken branches fold away, and with them their tables.\n\
         #[inline(always)]\npub(crate) fn for_each_band<T: Real, K: Band<T>>(lmax: usize, r: &[[T; 3]; 3], k: &mut K) {\n",
    );
    for &(l, _) in &SEEDS {
        let n = 2 * l + 1;
        let e = if l <= MAX_POLY_L {
            format!("Band{l}")
        } else {
            format!("Recur<{l}, {}>", (l + 1) * (l + 1))
        };
        writeln!(
            s,
            "    if lmax >= {l} {{\n        k.band::<{l}, {n}, {{ lanes({n}) }}, {}, {}, {e}>(r, {});\n    }}",
            3 * n,
            n * n,
            pick(l, "DIRT", "AINVT")
        )
        .unwrap();
    }
    s.push_str("}\n");
    s.push_str(
        "\n/// The stored directions (flat `x, y, z`) and `A⁻¹` (row-major) of band `l`, if stored.\n\
         pub(crate) fn table<T: Real>(l: usize) -> Option<(&'static [T], &'static [T])> {\n    match l {\n",
    );
    for &(l, _) in &SEEDS {
        writeln!(s, "        {l} => Some(({})),", pick(l, "DIRS", "AINV")).unwrap();
    }
    s.push_str("        _ => None,\n    }\n}\n");
    for l in 2..=MAX_POLY_L {
        poly(&mut s, l);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(name: &str, default: u64) -> u64 {
        std::env::var(name)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    }

    /// The multi-start search behind [`SEEDS`]: `ROT_SEEDS` starts per band (default 8) for
    /// `l = 2..=ROT_LMAX` (default `MAX_TABLE_L`); prints the winners in `SEEDS` form.
    #[test]
    #[ignore]
    fn rotation_search() {
        let (starts, lmax) = (
            env("ROT_SEEDS", 8),
            env("ROT_LMAX", MAX_TABLE_L as u64) as usize,
        );
        let lmin = env("ROT_LMIN", 2) as usize;
        for l in lmin..=lmax {
            let t = std::time::Instant::now();
            let mut best = (f64::INFINITY, 0);
            for seed in 1..=starts {
                let k = condition(l, &optimise(l, seed));
                if k < best.0 {
                    best = (k, seed);
                }
            }
            println!(
                "    ({l}, {}), // kappa {:.4}, {:?}",
                best.1,
                best.0,
                t.elapsed()
            );
        }
    }

    #[test]
    #[ignore]
    fn rotation_nested_search() {
        let (starts, lmax) = (env("ROT_SEEDS", 4), env("ROT_LMAX", 8) as usize);
        for seed in 1..=starts {
            let t = std::time::Instant::now();
            let p = optimise_nested(lmax, seed);
            let ks: Vec<String> = (2..=lmax)
                .map(|l| format!("{:.2}", condition(l, &p[..2 * l + 1])))
                .collect();
            println!("seed {seed}: {} {:?}", ks.join(" "), t.elapsed());
        }
    }

    #[test]
    fn jacobi_diagonalises() {
        let m = Sym {
            n: 3,
            a: vec![2.0, 1.0, 0.0, 1.0, 2.0, 1.0, 0.0, 1.0, 2.0],
        };
        let (w, _) = jacobi_eigen(&m);
        let r2 = 2f64.sqrt();
        // Jacobi's eigenvalues are accurate to a few ulp of ‖A‖ ≈ 3.4: 8 ε ‖A‖ ≈ 6e-15.
        for (a, b) in w.iter().zip([2.0 - r2, 2.0, 2.0 + r2]) {
            assert!((a - b).abs() < 6e-15, "{w:?}");
        }
    }
}
