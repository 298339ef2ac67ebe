//! Batch evaluation (`shkernel::batch`) against the independent mpmath reference data and
//! against the single-direction evaluator.
//!
//! Tolerances:
//! * against the reference: the crate's documented per-band bound `ε·(l+1)²·√((2l+1)/4π)`
//!   (see tests/reference.rs for why it has that shape), unchanged: batching must lose nothing;
//! * against `Sh::basis`: twice the band bound (both are within it of the truth; the batch runs
//!   the recurrence on `Y_lm` itself, the single-direction code generated polynomials for
//!   `L ≤ 8` and the recurrence on `Q̄_l^m` above, so they round differently);
//! * near a pole, against the leading term of `Y_l,±1` (as tests/extremes.rs checks
//!   `Sh::basis`): the band's relative error `(l+1)²ε`, plus, for values that are themselves
//!   subnormal, 1000 smallest subnormals (the recurrence on `Y_lm` runs on subnormal values
//!   there, each step rounding to the subnormal grid; `Sh::basis` multiplies once by `x` or `y`
//!   at the end and keeps half a subnormal);
//! * `eval_batch` against the reference function value `Σ a_i Y_i` (reference `Y_i`, summed in
//!   f64): the basis error `Σ |a_i|·bound(l_i)` plus the rounding of an `N`-term sum in `T`,
//!   `N·ε·Σ |a_i Y_i|` (the standard worst-case bound for recursive summation).

mod common;

use common::{read_reference, Record, Rng};
use shkernel::batch::{basis_batch, eval_batch};
use shkernel::{coeff_count, Direction, Error, Real, Sh};

fn band_bound<T: Real>(l: usize) -> f64 {
    let lf = l as f64;
    T::EPSILON.to_f64()
        * (lf + 1.0).powi(2)
        * ((2.0 * lf + 1.0) / (4.0 * std::f64::consts::PI)).sqrt()
}

fn band_of(i: usize) -> usize {
    i.isqrt()
}

/// Directions as structure of arrays.
fn split<T: Real>(d: &[Direction<T>]) -> (Vec<T>, Vec<T>, Vec<T>) {
    (
        d.iter().map(|d| d.x()).collect(),
        d.iter().map(|d| d.y()).collect(),
        d.iter().map(|d| d.z()).collect(),
    )
}

/// The reference inputs normalised exactly as `Direction::new` does (the reference values are
/// at the exact normalisation of the raw triple, so the normalisation's rounding is inside the
/// band bound, as in tests/reference.rs), split into x, y, z.
fn soa<T: Real>(recs: &[Record]) -> (Vec<T>, Vec<T>, Vec<T>) {
    let d: Vec<Direction<T>> = recs
        .iter()
        .map(|r| {
            let [x, y, z] = r.input.map(T::from_f64);
            Direction::new(x, y, z).expect("reference inputs are finite and non-zero")
        })
        .collect();
    split(&d)
}

fn check_reference<T: Real, const N: usize>(recs: &[Record]) {
    let (x, y, z) = soa::<T>(recs);
    let k = recs.len();
    let mut out = vec![T::ZERO; N * k];
    basis_batch::<T, N>(&x, &y, &z, &mut out).unwrap();
    for (j, r) in recs.iter().enumerate() {
        for i in 0..N {
            let e = (out[i * k + j].to_f64() - r.values[i]).abs();
            let bound = band_bound::<T>(band_of(i));
            assert!(
                e <= bound,
                "{} L = {}: Y_{i} at {:?}: error {e:.3e} > {bound:.3e}",
                T::NAME,
                Sh::<T, N>::L,
                r.input
            );
        }
    }
}

#[test]
fn basis_batch_meets_the_band_bound_against_the_reference() {
    let (_, f64s) = read_reference("eval_f64_l32.bin");
    check_reference::<f64, { coeff_count(2) }>(&f64s);
    check_reference::<f64, { coeff_count(8) }>(&f64s);
    check_reference::<f64, { coeff_count(9) }>(&f64s);
    check_reference::<f64, { coeff_count(32) }>(&f64s);
    let (_, f32s) = read_reference("eval_f32_l64.bin");
    check_reference::<f32, { coeff_count(4) }>(&f32s);
    check_reference::<f32, { coeff_count(8) }>(&f32s);
    check_reference::<f32, { coeff_count(12) }>(&f32s);
    check_reference::<f32, { coeff_count(16) }>(&f32s);
    check_reference::<f32, { coeff_count(64) }>(&f32s);
}

/// Every length from 0 to 3 blocks of 8 (so every vector tail width), compared with `Sh::basis`
/// direction by direction.
fn check_ragged<T: Real, const N: usize>() {
    let mut rng = Rng(7);
    for k in 0..=3 * 8 + 1 {
        let d: Vec<Direction<T>> = (0..k)
            .map(|_| {
                let [x, y, z] = rng.unit().map(T::from_f64);
                Direction::new(x, y, z).unwrap()
            })
            .collect();
        let (x, y, z) = split(&d);
        let mut out = vec![T::ZERO; N * k];
        basis_batch::<T, N>(&x, &y, &z, &mut out).unwrap();
        for (j, &dj) in d.iter().enumerate() {
            let b = Sh::<T, N>::basis(dj);
            for i in 0..N {
                let (got, want) = (out[i * k + j], b[i]);
                // Both are within the band bound of the truth.
                let tol = 2.0 * band_bound::<T>(band_of(i));
                let e = (got - want).abs().to_f64();
                assert!(
                    e <= tol,
                    "K = {k}, direction {j}, Y_{i}: {e:.3e} > {tol:.3e}"
                );
            }
        }
    }
}

#[test]
fn every_tail_length_matches_single_direction_evaluation() {
    check_ragged::<f32, { coeff_count(9) }>();
    check_ragged::<f64, { coeff_count(9) }>();
    check_ragged::<f32, { coeff_count(16) }>();
    check_ragged::<f64, { coeff_count(20) }>();
    check_ragged::<f32, { coeff_count(3) }>();
    check_ragged::<f64, { coeff_count(6) }>();
}

fn check_eval<T: Real, const N: usize>(recs: &[Record]) {
    let (x, y, z) = soa::<T>(recs);
    let mut rng = Rng(11);
    let a: [T; N] = core::array::from_fn(|_| T::from_f64(2.0 * rng.uniform() - 1.0));
    let f = Sh::from_array(a);
    let mut out = vec![T::ZERO; recs.len()];
    eval_batch(&f, &x, &y, &z, &mut out).unwrap();
    let eps = T::EPSILON.to_f64();
    for (j, r) in recs.iter().enumerate() {
        let (mut want, mut basis_err, mut mag) = (0.0, 0.0, 0.0);
        for (i, ai) in a.iter().enumerate() {
            let ai = ai.to_f64();
            want += ai * r.values[i];
            basis_err += ai.abs() * band_bound::<T>(band_of(i));
            mag += (ai * r.values[i]).abs();
        }
        let tol = basis_err + N as f64 * eps * mag;
        let e = (out[j].to_f64() - want).abs();
        assert!(
            e <= tol,
            "{} L = {} at {:?}: {e:.3e} > {tol:.3e}",
            T::NAME,
            Sh::<T, N>::L,
            r.input
        );
    }
}

#[test]
fn eval_batch_matches_the_reference_function_value() {
    let (_, f64s) = read_reference("eval_f64_l32.bin");
    check_eval::<f64, { coeff_count(4) }>(&f64s);
    check_eval::<f64, { coeff_count(32) }>(&f64s);
    let (_, f32s) = read_reference("eval_f32_l64.bin");
    check_eval::<f32, { coeff_count(2) }>(&f32s);
    check_eval::<f32, { coeff_count(16) }>(&f32s);
}

#[test]
fn mismatched_lengths_are_rejected_and_leave_the_output_alone() {
    let v = [0.0f32, 0.0, 0.0];
    let z = [1.0f32, 1.0, 1.0];
    let mut out = [7.0f32; 4 * 3];
    let e = basis_batch::<f32, 4>(&v, &v[..2], &z, &mut out);
    assert_eq!(e, Err(Error::SizeMismatch));
    let e = basis_batch::<f32, 4>(&v, &v, &z, &mut out[..11]);
    assert_eq!(e, Err(Error::SizeMismatch));
    let f = Sh::<f32, 4>::zero();
    assert_eq!(
        eval_batch(&f, &v, &v, &z, &mut out[..2]),
        Err(Error::SizeMismatch)
    );
    assert!(out.iter().all(|&o| o == 7.0));
    // No directions: nothing to do, and nothing is an error.
    assert_eq!(basis_batch::<f32, 4>(&[], &[], &[], &mut []), Ok(()));
}

#[test]
fn a_nan_direction_poisons_only_its_own_outputs() {
    // Direction 1 of 3 has a NaN x; the other two are +z and +x, whose basis is known in closed form:
    // Y_00 = 1/(2√π), Y_10 = √(3/4π)·z, Y_11 = √(3/4π)·x, Y_1,−1 = √(3/4π)·y.
    let (x, y, z) = ([0.0f64, f64::NAN, 1.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    let mut out = [0.0f64; 4 * 3];
    basis_batch::<f64, 4>(&x, &y, &z, &mut out).unwrap();
    let c0 = 0.5 / std::f64::consts::PI.sqrt();
    let c1 = (3.0 / (4.0 * std::f64::consts::PI)).sqrt();
    let want = [[c0, 0.0, c1, 0.0], [c0, 0.0, 0.0, c1]];
    for i in 0..4 {
        assert!((out[i * 3] - want[0][i]).abs() <= 1e-16, "+z, Y_{i}");
        assert!((out[i * 3 + 2] - want[1][i]).abs() <= 1e-16, "+x, Y_{i}");
    }
    // The NaN is in x, so the output that involves x (Y_11 = √(3/4π)·x) is NaN; Y_00 (a
    // constant), Y_1,−1 (y only) and Y_10 (z only) stay finite.
    assert!(out[3 * 3 + 1].is_nan());
    assert!(out[1].is_finite() && out[3 + 1].is_finite() && out[2 * 3 + 1].is_finite());
}

/// Near a pole `Y_l,±1 → (x, y)·√((2l+1)l(l+1)/8π)·s` with `s = z^(l+1)` for `z = ±1` (relative
/// correction O(l²ρ²), negligible at ρ ≤ 1e-10), down to the smallest subnormal distance.
fn near_pole<T: Real, const N: usize>(rhos: &[f64], subnormal: f64) {
    for &rho in rhos {
        for (cx, cy) in [(0.6f64, 0.8f64), (-1.0, 0.0), (0.0, -1.0)] {
            for zs in [1.0f64, -1.0] {
                let (x, y) = (T::from_f64(rho * cx), T::from_f64(rho * cy));
                let mut out = vec![T::ZERO; N];
                basis_batch::<T, N>(&[x], &[y], &[T::from_f64(zs)], &mut out).unwrap();
                for l in 1..=Sh::<T, N>::L {
                    let lf = l as f64;
                    let k = ((2.0 * lf + 1.0) * lf * (lf + 1.0) / (8.0 * std::f64::consts::PI))
                        .sqrt()
                        * zs.powi(l as i32 + 1);
                    for (i, c) in [(l * l + l + 1, x.to_f64()), (l * l + l - 1, y.to_f64())] {
                        let want = k * c;
                        let got = out[i].to_f64();
                        let tol = ((l + 1) * (l + 1)) as f64 * T::EPSILON.to_f64() * want.abs()
                            + 1000.0 * subnormal;
                        assert!(
                            (got - want).abs() <= tol,
                            "{} ρ={rho:e} z={zs} l={l} i={i}: {got:e} vs {want:e}",
                            T::NAME
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn near_poles_follow_the_leading_term_down_to_subnormal_distances() {
    let s32 = f32::from_bits(1) as f64;
    let r32 = [1e-10, 1e-20, 1e-30, 1e-38, 1e-40, 1e-44, s32];
    near_pole::<f32, { coeff_count(8) }>(&r32, s32);
    near_pole::<f32, { coeff_count(32) }>(&r32, s32);
    let s64 = f64::from_bits(1);
    let r64 = [1e-10, 1e-150, 1e-300, 1e-310, 1e-320, s64];
    near_pole::<f64, { coeff_count(8) }>(&r64, s64);
    near_pole::<f64, { coeff_count(64) }>(&r64, s64);
}
