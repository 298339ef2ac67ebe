//! The addition theorem Σ_m Y_lm(a) Y_lm(b) = (2l+1)/(4π)·P_l(a·b), at random pairs, every band
//! up to l = 64 in f64 and l = 32 in f32 (P_l by Bonnet's recurrence in f64, tests/common).
//!
//! Tolerance per band, derived from the evaluation bound δ_l = ε(l+1)²√((2l+1)/4π) per
//! coefficient (tests/reference.rs): |Σ δa·b + a·δb| ≤ 2δ_l Σ_m |Y_lm| ≤ 2δ_l √(2l+1)·√((2l+1)/4π)
//! by Cauchy–Schwarz and Unsöld's Σ_m Y_lm² = (2l+1)/4π. The f32 inputs are rounded unit
//! vectors; the reference uses the f64 dot product of the same f32 components after exact
//! normalisation, so both sides see the same directions.

mod common;

use shkernel::{coeff_count, Direction, Real, Sh};

fn check<T: Real, const N: usize>(pairs: usize, seed: u64) -> f64 {
    let mut rng = common::Rng(seed);
    let lmax = Sh::<T, N>::L;
    let mut worst_ratio = 0.0f64;
    for _ in 0..pairs {
        let (a, b) = (rng.unit().map(T::from_f64), rng.unit().map(T::from_f64));
        let (da, db) = (
            Direction::new(a[0], a[1], a[2]).unwrap(),
            Direction::new(b[0], b[1], b[2]).unwrap(),
        );
        let (ya, yb) = (Sh::<T, N>::basis(da), Sh::<T, N>::basis(db));
        let unit = |v: [T; 3]| {
            let v = v.map(|c| c.to_f64());
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            v.map(|c| c / n)
        };
        let (ua, ub) = (unit(a), unit(b));
        let cos = ua[0] * ub[0] + ua[1] * ub[1] + ua[2] * ub[2];
        for l in 0..=lmax {
            let lhs: f64 = (l * l..(l + 1) * (l + 1))
                .map(|i| ya[i].to_f64() * yb[i].to_f64())
                .sum();
            let k = (2 * l + 1) as f64 / (4.0 * std::f64::consts::PI);
            let rhs = k * common::legendre(l, cos);
            let delta = T::EPSILON.to_f64() * ((l + 1) * (l + 1)) as f64 * k.sqrt();
            let tol = 2.0 * delta * ((2 * l + 1) as f64).sqrt() * k.sqrt();
            let err = (lhs - rhs).abs();
            assert!(
                err <= tol,
                "{} l = {l}: |Σ − (2l+1)/4π P_l| = {err:.3e} > {tol:.3e}",
                T::NAME
            );
            worst_ratio = worst_ratio.max(err / tol);
        }
    }
    worst_ratio
}

#[test]
fn addition_theorem_f64_to_l64() {
    let r = check::<f64, { coeff_count(64) }>(300, 1);
    let r8 = check::<f64, { coeff_count(8) }>(300, 2);
    println!("f64: worst error / tolerance = {r:.3} (L = 64), {r8:.3} (unrolled L = 8)");
}

#[test]
fn addition_theorem_f32_to_l32() {
    let r = check::<f32, { coeff_count(32) }>(300, 3);
    let r4 = check::<f32, { coeff_count(4) }>(300, 4);
    println!("f32: worst error / tolerance = {r:.3} (L = 32), {r4:.3} (unrolled L = 4)");
}
