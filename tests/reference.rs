//! Evaluation against the independent mpmath reference (tests/reference/gen_reference.py,
//! 60–480 digits, unnormalised Legendre recurrence with exact factorials — a different
//! algorithm from the crate's). Each reference value is computed at the exact normalisation of
//! the raw input triple the code receives, so the checked normalisation is under test too.
//!
//! Bounds (from the foundation issue):
//! * per band, every supported l: max |error| ≤ ε·(l+1)²·√((2l+1)/4π) (ε = machine epsilon of
//!   the type). Why this shape: near the poles ∂Y_lm/∂z grows like l², so a single rounding of
//!   the input moves Y_lm by ≈ ε·l²·|Y|max, and |Y_lm| ≤ √((2l+1)/4π);
//! * absolute bars: f64 ≤ 2e-13 for L ≤ 32 and f32 ≤ 4e-7 for L ≤ 4, over 1000 random unit
//!   directions plus 91 special points (axes, poles, 1e-4…1e-30 from a pole, subnormal and
//!   near-maximal components).

mod common;

use common::{read_reference, Record};
use shkernel::{coeff_count, Direction, Real, Sh};

/// Max abs error per band of `Sh<T, N>::basis` over all records (bands ≤ the record's L).
fn band_errors<T: Real, const N: usize>(recs: &[Record]) -> Vec<f64> {
    let lmax = Sh::<T, N>::L;
    let mut worst = vec![0.0f64; lmax + 1];
    for r in recs {
        let [x, y, z] = r.input.map(T::from_f64);
        assert_eq!(
            [x, y, z].map(|v| v.to_f64()),
            r.input,
            "input not representable"
        );
        let d = Direction::new(x, y, z).expect("reference inputs are finite and non-zero");
        let b = Sh::<T, N>::basis(d);
        for (l, w) in worst.iter_mut().enumerate() {
            for i in l * l..(l + 1) * (l + 1) {
                let e = (b[i].to_f64() - r.values[i]).abs();
                assert!(e.is_finite(), "non-finite value at {:?}, i = {i}", r.input);
                *w = w.max(e);
            }
        }
    }
    worst
}

fn band_bound<T: Real>(l: usize) -> f64 {
    let lf = l as f64;
    T::EPSILON.to_f64()
        * (lf + 1.0).powi(2)
        * ((2.0 * lf + 1.0) / (4.0 * std::f64::consts::PI)).sqrt()
}

/// Check the per-band bound for one `N` and return the overall max error.
fn check<T: Real, const N: usize>(recs: &[Record], what: &str) -> f64 {
    let worst = band_errors::<T, N>(recs);
    for (l, &e) in worst.iter().enumerate() {
        let bound = band_bound::<T>(l);
        assert!(
            e <= bound,
            "{what}, {} L = {}: band {l} error {e:.3e} > bound {bound:.3e}",
            T::NAME,
            Sh::<T, N>::L
        );
    }
    let m = worst.iter().cloned().fold(0.0, f64::max);
    println!(
        "{what:>14} {} L = {:2}: max abs error {m:.3e}",
        T::NAME,
        Sh::<T, N>::L
    );
    m
}

macro_rules! check_ls {
    ($t:ty, $recs:expr, $what:expr, [$($l:literal),*]) => {{
        let mut worst = 0.0f64;
        $( worst = worst.max(check::<$t, { coeff_count($l) }>($recs, $what)); )*
        worst
    }};
}

#[test]
fn f64_within_2e_13_up_to_l32_and_band_bound() {
    let (l, recs) = read_reference("eval_f64_l32.bin");
    assert_eq!((l, recs.len()), (32, 1091));
    // Every unrolled band limit (0..=8) and the loop at several sizes.
    let worst = check_ls!(
        f64,
        &recs,
        "f64 ref L32",
        [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 16, 24, 32]
    );
    assert!(worst <= 2e-13, "f64 absolute bar: {worst:.3e} > 2e-13");
}

#[test]
fn f64_band_bound_up_to_l64() {
    let (l, recs) = read_reference("eval_f64_l64.bin");
    assert_eq!(l, 64);
    check_ls!(f64, &recs, "f64 ref L64", [48, 64]);
}

#[test]
fn f32_within_4e_7_up_to_l4_and_band_bound() {
    let (l, recs) = read_reference("eval_f32_l4.bin");
    assert_eq!((l, recs.len()), (4, 1091));
    let worst = check_ls!(f32, &recs, "f32 ref L4", [0, 1, 2, 3, 4]);
    assert!(worst <= 4e-7, "f32 absolute bar: {worst:.3e} > 4e-7");
}

#[test]
fn f32_band_bound_up_to_l64() {
    let (l, recs) = read_reference("eval_f32_l64.bin");
    assert_eq!(l, 64);
    check_ls!(f32, &recs, "f32 ref L64", [5, 6, 7, 8, 9, 16, 32, 64]);
}
