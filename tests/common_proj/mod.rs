//! Test helpers for the projection, lighting, zonal and window tests (independent of the code
//! under test).
#![allow(dead_code)]

use shkernel::{Direction, Sh};

/// A 64-bit LCG (Knuth's MMIX constants) with the top bits taken: test inputs only.
pub struct Lcg(pub u64);

impl Lcg {
    pub fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [−1, 1].
    pub fn sym(&mut self) -> f64 {
        2.0 * self.unit() - 1.0
    }
    /// A uniformly distributed direction (normalised Gaussian-free: rejection in the cube).
    pub fn dir(&mut self) -> [f64; 3] {
        loop {
            let v = [self.sym(), self.sym(), self.sym()];
            let r2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            if r2 > 1e-4 && r2 <= 1.0 {
                let r = r2.sqrt();
                return [v[0] / r, v[1] / r, v[2] / r];
            }
        }
    }
}

/// Random coefficients uniform in [−1, 1].
pub fn random_sh<const N: usize>(seed: u64) -> Sh<f64, N> {
    let mut r = Lcg(seed);
    Sh::from_array(core::array::from_fn(|_| r.sym()))
}

pub fn d64(v: [f64; 3]) -> Direction<f64> {
    Direction::new(v[0], v[1], v[2]).unwrap()
}

pub fn d32(v: [f64; 3]) -> Direction<f32> {
    Direction::new(v[0] as f32, v[1] as f32, v[2] as f32).unwrap()
}

/// Max abs difference of two coefficient arrays.
pub fn max_diff<const N: usize>(a: &Sh<f64, N>, b: &Sh<f64, N>) -> f64 {
    (0..N).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}

/// The OpenGL 4.6 spec, table 8.19 ("Selection of cube map images"), implemented from the
/// spec text: the face (0..6 = +X −X +Y −Y +Z −Z) and (s, t) ∈ [0, 1]² a direction hits.
pub fn gl_spec_lookup(r: [f64; 3]) -> (usize, f64, f64) {
    let [rx, ry, rz] = r;
    let (face, sc, tc, ma) = if rx.abs() >= ry.abs() && rx.abs() >= rz.abs() {
        if rx > 0.0 {
            (0, -rz, -ry, rx)
        } else {
            (1, rz, -ry, rx)
        }
    } else if ry.abs() >= rz.abs() {
        if ry > 0.0 {
            (2, rx, rz, ry)
        } else {
            (3, rx, -rz, ry)
        }
    } else if rz > 0.0 {
        (4, rx, -ry, rz)
    } else {
        (5, -rx, -ry, rz)
    };
    (
        face,
        0.5 * (sc / ma.abs() + 1.0),
        0.5 * (tc / ma.abs() + 1.0),
    )
}

/// Least-squares slope of log(err) against log(n).
pub fn loglog_slope(ns: &[f64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = ns.iter().map(|n| n.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let k = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / k, ys.iter().sum::<f64>() / k);
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    num / den
}

/// Nodes and weights of composite Gauss–Legendre (5 textbook nodes per panel, exact for
/// degree ≤ 9 on each panel) over [a, b] with `panels` panels: the tests' independent
/// integrator for radiance profiles.
pub fn composite_rule(a: f64, b: f64, panels: usize) -> Vec<(f64, f64)> {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683_1,
        0.538_469_310_105_683_1,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
        0.236_926_885_056_189_1,
    ];
    let h = (b - a) / panels as f64;
    (0..panels)
        .flat_map(|p| {
            let c = a + (p as f64 + 0.5) * h;
            (0..5).map(move |k| (c + 0.5 * h * X[k], 0.5 * h * W[k]))
        })
        .collect()
}

/// ∫ₐᵇ g by [`composite_rule`].
pub fn integrate(g: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    composite_rule(a, b, panels)
        .into_iter()
        .map(|(t, w)| w * g(t))
        .sum()
}

/// `[1.23e-4, …]` for reports.
pub fn sci(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    format!("[{}]", parts.join(", "))
}

/// P_l(t) by the three-term recurrence (test-side).
pub fn legendre(l: usize, t: f64) -> f64 {
    let (mut p0, mut p1) = (1.0, t);
    if l == 0 {
        return 1.0;
    }
    for k in 1..l {
        let kf = k as f64;
        let p2 = ((2.0 * kf + 1.0) * t * p1 - kf * p0) / (kf + 1.0);
        (p0, p1) = (p1, p2);
    }
    p1
}

/// An orthonormal frame (e1, e2, a) with a the given unit axis.
pub fn frame(a: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let h = if a[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let cross = |u: [f64; 3], v: [f64; 3]| {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let e1 = cross(h, a);
    let n = (e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]).sqrt();
    let e1 = [e1[0] / n, e1[1] / n, e1[2] / n];
    (e1, cross(a, e1))
}

/// Brute-force projection of a function that depends on ω only through t = ω·axis and is
/// smooth on each interval between `breaks` (sorted, inside (−1, 1)): composite Gauss–Legendre
/// in t on each piece (`panels` per piece) × `2L + 2` uniform azimuths about the axis, with
/// the full sphere directions passed to Sh::basis. Exact for band ≤ L when g is polynomial
/// of degree ≤ 9 − L on each panel; otherwise converges with the panel count.
pub fn brute_project_zonal<const N: usize>(
    axis: [f64; 3],
    breaks: &[f64],
    panels: usize,
    g: impl Fn(f64) -> f64,
) -> Sh<f64, N> {
    let l = Sh::<f64, N>::L;
    let (e1, e2) = frame(axis);
    let naz = 2 * l + 2;
    let mut out = Sh::<f64, N>::zero();
    let mut edges = vec![-1.0];
    edges.extend_from_slice(breaks);
    edges.push(1.0);
    for w in edges.windows(2) {
        for (t, wt) in composite_rule(w[0], w[1], panels) {
            let gv = g(t);
            if gv == 0.0 {
                continue;
            }
            let wt = wt * 2.0 * std::f64::consts::PI / naz as f64;
            let st = (1.0 - t * t).max(0.0).sqrt();
            for j in 0..naz {
                let ph = 2.0 * std::f64::consts::PI * j as f64 / naz as f64;
                let (cp, sp) = (ph.cos(), ph.sin());
                let v: [f64; 3] =
                    core::array::from_fn(|i| st * cp * e1[i] + st * sp * e2[i] + t * axis[i]);
                let y = Sh::<f64, N>::basis(Direction::new_unchecked(v[0], v[1], v[2]));
                out += y * (wt * gv);
            }
        }
    }
    out
}
