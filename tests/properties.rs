//! Property tests (proptest) for the checked API under arbitrary input: raw floats of every
//! class (NaN, ±inf, ±0, subnormal, the largest finite values, random bit patterns).
//!
//! What is asserted, and why each tolerance is what it is:
//! * the direction constructors never panic, return exactly the documented typed error for
//!   non-finite or zero input, and otherwise a finite unit vector parallel to the input;
//! * evaluation at any checked direction is finite and `|Y_lm| ≤ √((2l+1)/4π)` (the sharp bound
//!   on the unit sphere, attained by `Y_l0` at the poles), up to the per-band evaluation error
//!   bound `ε(l+1)²√((2l+1)/4π)` that tests/reference.rs establishes against mpmath at the exact
//!   normalisation of the raw input;
//! * each band's `Σ_m Y_lm²` is `(2l+1)/4π` (the addition theorem at angle 0);
//! * Condon–Shortley conversion is an exact involution (bitwise, even for NaN payloads);
//! * real → complex → real returns every coefficient within 2 ulp.
//!
//! Case counts are set per property (`CASES_*` below); `cargo test --test properties` runs
//! them all in a few seconds at opt-level 3.

use proptest::prelude::*;
use proptest::test_runner::Config;
use shkernel::{coeff_count, Direction, Error, Libm, Micromath, Real, Sh};

const CASES_DIRECTION: u32 = 20_000;
const CASES_EVAL: u32 = 4_000;
const CASES_CONVERSION: u32 = 4_000;

fn config(cases: u32) -> Config {
    Config {
        cases,
        // Shrinking only runs on a failure; cap it so a failure still reports quickly.
        max_shrink_iters: 4_096,
        // No regression files in the tree: every failure found so far is a named test in
        // tests/extremes.rs.
        failure_persistence: None,
        ..Config::default()
    }
}

// ---------------------------------------------------------------------------------------------
// Strategies: raw floats of every class.

macro_rules! raw_float_strategy {
    ($name:ident, $t:ident, $bits:ident) => {
        /// Any float: uniform bit patterns (every NaN payload, subnormals, huge values), the
        /// class-weighted `ANY` strategy, and the named extremes.
        fn $name() -> impl Strategy<Value = $t> {
            prop_oneof![
                3 => any::<$bits>().prop_map($t::from_bits),
                3 => proptest::num::$t::ANY,
                2 => prop_oneof![
                    Just(0.0 as $t),
                    Just(-0.0 as $t),
                    Just($t::MIN_POSITIVE),
                    Just($t::from_bits(1)),            // smallest subnormal
                    Just(-$t::from_bits(1)),
                    Just($t::MAX),
                    Just(-$t::MAX),
                    Just($t::INFINITY),
                    Just($t::NEG_INFINITY),
                    Just($t::NAN),
                    Just(1.0 as $t),
                    Just(-1.0 as $t),
                ],
                2 => (-1.0 as $t)..(1.0 as $t),
            ]
        }
    };
}
raw_float_strategy!(raw_f32, f32, u32);
raw_float_strategy!(raw_f64, f64, u64);

/// Finite floats of every magnitude (normal, subnormal, zero, near MAX), any sign.
fn finite_f32() -> impl Strategy<Value = f32> {
    raw_f32().prop_filter("finite", |v| v.is_finite())
}
fn finite_f64() -> impl Strategy<Value = f64> {
    raw_f64().prop_filter("finite", |v| v.is_finite())
}

/// Directions from raw finite, non-zero triples of any magnitude mix.
fn dir_f32() -> impl Strategy<Value = Direction<f32>> {
    (finite_f32(), finite_f32(), finite_f32())
        .prop_filter_map("zero vector", |(x, y, z)| Direction::new(x, y, z).ok())
}
fn dir_f64() -> impl Strategy<Value = Direction<f64>> {
    (finite_f64(), finite_f64(), finite_f64())
        .prop_filter_map("zero vector", |(x, y, z)| Direction::new(x, y, z).ok())
}

// ---------------------------------------------------------------------------------------------
// Direction constructors.

/// What `Direction::new*` must return for `v`, as a classification written from the docs.
fn expected_class<T: Real>(v: [T; 3]) -> Result<(), Error> {
    if v.iter().any(|c| !c.is_finite()) {
        Err(Error::NonFinite)
    } else if v.iter().all(|&c| c == T::ZERO) {
        Err(Error::ZeroVector)
    } else {
        Ok(())
    }
}

/// Largest `|d_i − v_i/|v||`, with the reference normalised in f64 after dividing by the
/// largest |component| (exact for f32 inputs, which widen exactly and whose squares cannot
/// overflow f64; ≤ 0.5 ulp per step for f64 inputs).
fn direction_error<T: Real>(v: [T; 3], d: Direction<T>) -> f64 {
    let v = v.map(|c| c.to_f64());
    let m = v.iter().fold(0.0f64, |a, c| a.max(c.abs()));
    let s = v.map(|c| c / m);
    let n = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    let d = d.to_array().map(|c| c.to_f64());
    (0..3).map(|i| (s[i] / n - d[i]).abs()).fold(0.0, f64::max)
}

/// Check one constructor call against the classification. `tol` is the allowed
/// per-component deviation from the exact unit vector.
fn check_new<T: Real>(v: [T; 3], got: Result<Direction<T>, Error>, tol: f64) {
    match (expected_class(v), got) {
        (Err(want), Err(e)) => assert_eq!(want, e, "{v:?}"),
        (Ok(()), Ok(d)) => {
            let c = d.to_array();
            assert!(c.iter().all(|x| x.is_finite()), "{v:?} -> {c:?}");
            let err = direction_error(v, d);
            assert!(err <= tol, "{v:?} -> {c:?}: error {err:e} > {tol:e}");
        }
        (want, got) => panic!("{v:?}: expected {want:?}, got {got:?}"),
    }
}

proptest! {
    #![proptest_config(config(CASES_DIRECTION))]

    /// Libm: 4 ulp of a unit component. The result is `x·(1/√n²)` after an exact power-of-two
    /// scaling: roundings in n² (≤ 1.5 ulp relative after three products and two sums), √ and
    /// 1/√ (1 ulp), and the product (0.5 ulp), i.e. about 3 ulp; the f64 reference adds ≤ 1 ulp
    /// for f64 inputs.
    #[test]
    fn direction_new_f32_typed_errors_or_unit(x in raw_f32(), y in raw_f32(), z in raw_f32()) {
        check_new([x, y, z], Direction::new(x, y, z), 4.0 * f32::EPSILON as f64);
        check_new([x, y, z], Direction::try_from([x, y, z]), 4.0 * f32::EPSILON as f64);
    }

    #[test]
    fn direction_new_f64_typed_errors_or_unit(x in raw_f64(), y in raw_f64(), z in raw_f64()) {
        check_new([x, y, z], Direction::new(x, y, z), 4.0 * f64::EPSILON);
        check_new([x, y, z], Direction::<f64>::new_with::<Libm>(x, y, z), 4.0 * f64::EPSILON);
    }

    /// Micromath: the tolerance is the backend's documented and tested `inv_sqrt` accuracy
    /// (src/math.rs asserts < 5 % raw and < 1e-4 after two Newton steps, < 2.5e-7 after three),
    /// which scales every component of a unit vector by at most that factor.
    #[test]
    fn direction_new_micromath_typed_errors_or_unit(
        x in raw_f32(), y in raw_f32(), z in raw_f32()
    ) {
        check_new([x, y, z], Direction::new_with::<Micromath<0>>(x, y, z), 0.05);
        check_new([x, y, z], Direction::new_with::<Micromath<2>>(x, y, z), 1e-4);
        check_new([x, y, z], Direction::new_with::<Micromath<3>>(x, y, z), 2.5e-7 + 4.0 * f32::EPSILON as f64);
    }

    /// From angles: non-finite angle → `NonFinite`; any finite angle (up to ±MAX) → a finite
    /// unit vector. Libm's sin/cos are accurate at every finite argument (full range reduction),
    /// so the vector is unit to 4 ulp (same budget as `new`) and, for |θ|, |φ| ≤ 1e3, equals
    /// (sin θ cos φ, sin θ sin φ, cos θ) computed in f64 from the same angles within 8 ulp of
    /// f32 (two roundings of sin/cos ≤ 1 ulp each, their product, and the renormalisation).
    #[test]
    fn from_angles_f32_typed_errors_or_unit(t in raw_f32(), p in raw_f32()) {
        match Direction::<f32>::from_angles(t, p) {
            Err(e) => {
                prop_assert!(!(t.is_finite() && p.is_finite()), "{t} {p}: {e:?}");
                prop_assert_eq!(e, Error::NonFinite);
            }
            Ok(d) => {
                prop_assert!(t.is_finite() && p.is_finite());
                let c = d.to_array().map(|v| v as f64);
                let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
                prop_assert!((n - 1.0).abs() <= 4.0 * f32::EPSILON as f64, "{t} {p}: |d| = {n}");
                if t.abs() <= 1e3 && p.abs() <= 1e3 {
                    let (t, p) = (t as f64, p as f64);
                    let want = [t.sin() * p.cos(), t.sin() * p.sin(), t.cos()];
                    for i in 0..3 {
                        prop_assert!((c[i] - want[i]).abs() <= 8.0 * f32::EPSILON as f64,
                            "{t} {p}: {c:?} vs {want:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn from_angles_f64_and_micromath_typed_errors_or_unit(t in raw_f64(), p in raw_f64()) {
        let finite = t.is_finite() && p.is_finite();
        match Direction::<f64>::from_angles(t, p) {
            Err(e) => prop_assert!(!finite && e == Error::NonFinite, "{t} {p}: {e:?}"),
            Ok(d) => {
                prop_assert!(finite);
                let c = d.to_array();
                let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
                prop_assert!((n - 1.0).abs() <= 4.0 * f64::EPSILON, "{t} {p}: |d| = {n}");
            }
        }
        // The approximate backend at the f32 versions of the same angles. micromath's sin/cos
        // are only meaningful for moderate arguments, but the contract is the same: a typed
        // error for non-finite input, otherwise a finite vector of unit length to the
        // `Micromath<2>` normalisation accuracy (1e-4, see above).
        let (t, p) = (t as f32, p as f32);
        match Direction::<f32>::from_angles_with::<Micromath<2>>(t, p) {
            Err(e) => prop_assert!(!(t.is_finite() && p.is_finite()) && e == Error::NonFinite,
                "micromath {t} {p}: {e:?}"),
            Ok(d) => {
                let c = d.to_array().map(|v| v as f64);
                let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
                prop_assert!((n - 1.0).abs() <= 1e-4, "micromath {t} {p}: |d| = {n}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Evaluation.

/// `√((2l+1)/4π)`: the maximum of `|Y_lm|` over the unit sphere (Unsöld: `Σ_m Y_lm² =
/// (2l+1)/4π`, so no single term exceeds it; `Y_l0` attains it at the poles).
fn band_max(l: usize) -> f64 {
    ((2 * l + 1) as f64 / (4.0 * core::f64::consts::PI)).sqrt()
}

/// Per-band evaluation error bound asserted by tests/reference.rs: `ε(l+1)²·√((2l+1)/4π)`.
fn band_err<T: Real>(l: usize) -> f64 {
    T::EPSILON.to_f64() * ((l + 1) * (l + 1)) as f64 * band_max(l)
}

/// Every coefficient finite and within its band's bound; each band's sum of squares equal to
/// `(2l+1)/4π`.
///
/// Sum-of-squares tolerance: with per-coefficient error `e ≤ band_err`, `|ΣŶ² − ΣY²| ≤
/// 2e·Σ|Y| + (2l+1)e² ≤ 2e√(2l+1)·B + (2l+1)e²` (Cauchy–Schwarz, `ΣY² = B²`), plus the f64
/// summation of f64-widened terms (negligible, ≤ (2l+1)·1.1e-16·B²).
fn check_basis<T: Real, const N: usize>(d: Direction<T>) -> Result<(), TestCaseError> {
    let y = Sh::<T, N>::basis(d);
    for l in 0..=Sh::<T, N>::L {
        let (b, e) = (band_max(l), band_err::<T>(l));
        let mut s = 0.0f64;
        for i in l * l..(l + 1) * (l + 1) {
            let v = y[i].to_f64();
            prop_assert!(v.is_finite(), "{d:?} L={} i={i}: {v}", Sh::<T, N>::L);
            prop_assert!(v.abs() <= b + e, "{d:?} i={i}: |{v}| > {b} + {e:e}");
            s += v * v;
        }
        let w = (2 * l + 1) as f64;
        let tol = 2.0 * e * w.sqrt() * b + w * e * e + w * 1.2e-16 * b * b;
        prop_assert!(
            (s - b * b).abs() <= tol,
            "{d:?} band {l}: Σ Y² = {s}, want {}",
            b * b
        );
    }
    Ok(())
}

/// `f(d) = Σ a_i Y_i(d)` for arbitrary finite coefficients of magnitude ≤ 2^k: finite, and
/// `|f(d)| ≤ Σ |a_i|·(B_l + e_l)` plus the summation error of N terms (N·ε relative to that
/// sum, bounded here by 2Nε).
fn check_eval<T: Real, const N: usize>(a: &[T], d: Direction<T>) -> Result<(), TestCaseError> {
    let f = Sh::<T, N>::from_array(core::array::from_fn(|i| a[i % a.len()]));
    let v = f.eval(d).to_f64();
    let mut bound = 0.0f64;
    for l in 0..=Sh::<T, N>::L {
        for i in l * l..(l + 1) * (l + 1) {
            bound += f[i].to_f64().abs() * (band_max(l) + band_err::<T>(l));
        }
    }
    bound *= 1.0 + 2.0 * N as f64 * T::EPSILON.to_f64();
    prop_assert!(
        v.is_finite() && v.abs() <= bound,
        "{d:?}: f = {v}, bound {bound}"
    );
    Ok(())
}

proptest! {
    #![proptest_config(config(CASES_EVAL))]

    /// Unrolled band limits 0..=8 and the recurrence at 9, 16, 32 and 64, at directions from
    /// raw triples of any magnitude mix (so poles, near-poles and subnormal-ratio components
    /// all occur).
    #[test]
    fn basis_f32_finite_bounded_unsold(d in dir_f32()) {
        check_basis::<f32, { coeff_count(0) }>(d)?;
        check_basis::<f32, { coeff_count(1) }>(d)?;
        check_basis::<f32, { coeff_count(2) }>(d)?;
        check_basis::<f32, { coeff_count(3) }>(d)?;
        check_basis::<f32, { coeff_count(4) }>(d)?;
        check_basis::<f32, { coeff_count(5) }>(d)?;
        check_basis::<f32, { coeff_count(6) }>(d)?;
        check_basis::<f32, { coeff_count(7) }>(d)?;
        check_basis::<f32, { coeff_count(8) }>(d)?;
        check_basis::<f32, { coeff_count(9) }>(d)?;
        check_basis::<f32, { coeff_count(16) }>(d)?;
        check_basis::<f32, { coeff_count(32) }>(d)?;
        check_basis::<f32, { coeff_count(64) }>(d)?;
    }

    #[test]
    fn basis_f64_finite_bounded_unsold(d in dir_f64()) {
        check_basis::<f64, { coeff_count(2) }>(d)?;
        check_basis::<f64, { coeff_count(4) }>(d)?;
        check_basis::<f64, { coeff_count(8) }>(d)?;
        check_basis::<f64, { coeff_count(9) }>(d)?;
        check_basis::<f64, { coeff_count(16) }>(d)?;
        check_basis::<f64, { coeff_count(32) }>(d)?;
        check_basis::<f64, { coeff_count(64) }>(d)?;
    }

    /// Directions normalised by the approximate backend are off unit length by up to 1e-4
    /// (`Micromath<2>`); homogeneous degree-l polynomials (the unrolled code) scale by
    /// `|d|^l`, and the recurrence's error grows no faster, so the bound is
    /// `(B_l + e_l)·(1 + 1e-4)^l`: still finite and essentially bounded.
    #[test]
    fn basis_micromath_directions_finite_bounded(
        x in finite_f32(), y in finite_f32(), z in finite_f32()
    ) {
        if let Ok(d) = Direction::new_with::<Micromath<2>>(x, y, z) {
            fn go<const N: usize>(d: Direction<f32>) -> Result<(), TestCaseError> {
                let b = Sh::<f32, N>::basis(d);
                for l in 0..=Sh::<f32, N>::L {
                    let lim = (band_max(l) + band_err::<f32>(l)) * (1.0f64 + 1e-4).powi(l as i32);
                    for i in l * l..(l + 1) * (l + 1) {
                        prop_assert!(b[i].is_finite() && (b[i] as f64).abs() <= lim,
                            "{d:?} i={i}: {}", b[i]);
                    }
                }
                Ok(())
            }
            go::<{ coeff_count(4) }>(d)?;
            go::<{ coeff_count(8) }>(d)?;
            go::<{ coeff_count(16) }>(d)?;
        }
    }

    /// Coefficient vectors up to 2^100 (f32: 2^100 · Σ B_l ≪ f32::MAX at L ≤ 16, so no
    /// legitimate overflow) evaluate to finite values within the triangle-inequality bound.
    #[test]
    fn eval_f32_finite_and_bounded(
        d in dir_f32(),
        a in proptest::collection::vec(
            (-1.0f32..1.0, 0i32..=100).prop_map(|(m, e)| m * 2f32.powi(e)), 1..40)
    ) {
        check_eval::<f32, { coeff_count(2) }>(&a, d)?;
        check_eval::<f32, { coeff_count(8) }>(&a, d)?;
        check_eval::<f32, { coeff_count(16) }>(&a, d)?;
    }

    #[test]
    fn eval_f64_finite_and_bounded(
        d in dir_f64(),
        a in proptest::collection::vec(
            (-1.0f64..1.0, 0i32..=900).prop_map(|(m, e)| m * 2f64.powi(e)), 1..40)
    ) {
        check_eval::<f64, { coeff_count(3) }>(&a, d)?;
        check_eval::<f64, { coeff_count(12) }>(&a, d)?;
    }
}

// ---------------------------------------------------------------------------------------------
// Conversions.

/// `(−1)^|m|` for coefficient index `i` (written from the index layout, not the library).
fn cs_sign(i: usize) -> f64 {
    let l = i.isqrt();
    let m = i as isize - (l * (l + 1)) as isize;
    if m.unsigned_abs() % 2 == 1 {
        -1.0
    } else {
        1.0
    }
}

proptest! {
    #![proptest_config(config(CASES_CONVERSION))]

    /// CS: a sign flip of every odd-|m| coefficient, hence an exact involution — checked
    /// bitwise on arbitrary bit patterns (NaN payloads and infinities included).
    #[test]
    fn condon_shortley_is_an_exact_sign_flip_involution(
        a in proptest::collection::vec(raw_f32(), 25),
        b in proptest::collection::vec(raw_f64(), 81),
    ) {
        let f = Sh::<f32, 25>::from_array(core::array::from_fn(|i| a[i]));
        let cs = f.to_condon_shortley();
        for i in 0..25 {
            let want = if cs_sign(i) < 0.0 { -f[i] } else { f[i] };
            prop_assert_eq!(cs[i].to_bits(), want.to_bits(), "i = {}", i);
        }
        let back = Sh::from_condon_shortley(&cs);
        for i in 0..25 {
            prop_assert_eq!(back[i].to_bits(), f[i].to_bits());
        }
        let g = Sh::<f64, 81>::from_array(core::array::from_fn(|i| b[i]));
        let back = Sh::from_condon_shortley(&g.to_condon_shortley());
        for i in 0..81 {
            prop_assert_eq!(back[i].to_bits(), g[i].to_bits());
        }
    }

    /// Real → complex → real: each coefficient passes through `fl(fl(a·h)·2·h)` with `h` the
    /// rounded `1/√2` (relative error ≤ u each, u = ε/2; `h² = ½(1+2u)`), so within
    /// 4u = 2ε relative; the absolute slack of 2 smallest-subnormals covers results that
    /// underflow. Magnitudes are kept ≤ MAX/2 (see the extremes test for why).
    /// Complex → real → complex for the Hermitian vector of a real function: the same bound.
    #[test]
    fn real_complex_round_trip_f32(
        a in proptest::collection::vec(finite_f32().prop_map(|v| v * 0.5), 49)
    ) {
        let f = Sh::<f32, 49>::from_array(core::array::from_fn(|i| a[i]));
        let c = f.to_complex();
        let back = c.to_real();
        let tiny = 2.0 * f32::from_bits(1) as f64;
        for i in 0..49 {
            let (w, g) = (f[i] as f64, back[i] as f64);
            prop_assert!((g - w).abs() <= 2.0 * f32::EPSILON as f64 * w.abs() + tiny,
                "i = {i}: {w:e} -> {g:e}");
        }
        let again = back.to_complex();
        for i in 0..49 {
            for (p, q) in [(c.coeffs[i].re, again.coeffs[i].re), (c.coeffs[i].im, again.coeffs[i].im)] {
                let (p, q) = (p as f64, q as f64);
                prop_assert!((p - q).abs() <= 2.0 * f32::EPSILON as f64 * p.abs() + tiny,
                    "i = {i}: {p:e} vs {q:e}");
            }
        }
    }

    #[test]
    fn real_complex_round_trip_f64(
        a in proptest::collection::vec(finite_f64().prop_map(|v| v * 0.5), 81)
    ) {
        let f = Sh::<f64, 81>::from_array(core::array::from_fn(|i| a[i]));
        let back = f.to_complex().to_real();
        let tiny = 2.0 * f64::from_bits(1);
        for i in 0..81 {
            prop_assert!((back[i] - f[i]).abs() <= 2.0 * f64::EPSILON * f[i].abs() + tiny,
                "i = {i}: {:e} -> {:e}", f[i], back[i]);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Rotation, projection, convolution.

use shkernel::project::{Accumulator, Summation};
use shkernel::{Rotation, Zonal};

const CASES_ROTATION: u32 = 1_000;

/// A unit quaternion from four uniform numbers (normalised in f64; near-zero draws rejected).
fn quaternion() -> impl Strategy<Value = [f64; 4]> {
    [-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0].prop_filter_map("degenerate", |q| {
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        (n > 1e-3).then(|| q.map(|v| v / n))
    })
}

fn coeffs<const N: usize>() -> impl Strategy<Value = Sh<f64, N>> {
    proptest::collection::vec(-1.0f64..1.0, N)
        .prop_map(|v| Sh::from_array(core::array::from_fn(|i| v[i])))
}

/// Rotation error budget, relative: the basis' own relative error `(l+1)²ε` (tests/reference.rs)
/// amplified by the sampling sets' conditioning `κ ≤ 4` (asserted by tests/rotation_tables.rs),
/// `4(l+1)²ε` for band `l` — an operator bound, so it holds for every input vector, including
/// the sparse ones shrinking produces. (The bars `1e-13‖a‖` / `1e-6‖a‖` of tests/rotation.rs
/// are for random vectors and pointwise values, not for every vector.)
fn rot_budget(l: usize, eps: f64) -> f64 {
    4.0 * ((l + 1) * (l + 1)) as f64 * eps
}

fn max_diff<const N: usize>(a: &Sh<f64, N>, b: &Sh<f64, N>) -> f64 {
    (0..N).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(config(CASES_ROTATION))]

    /// Every band's energy is invariant (`D_l` orthogonal): `|‖g_l‖ − ‖f_l‖| ≤ ‖g_l − D_l f_l‖
    /// ≤ rot_budget(l)·‖f_l‖`. Composition: rotating by R₁ then R₂ equals rotating by R₂R₁
    /// (`then`), within twice the budget of the top band times ‖f‖ plus the matrix product's
    /// rounding (3 ulp per entry, amplified ≤ L-fold: `3Lε‖f‖`). Inverse: R then Rᵀ is the
    /// identity within twice the budget. Sampling (L = 4, 8) and recurrence (L = 9, 16).
    #[test]
    fn rotation_keeps_band_energy_composes_and_inverts(
        q1 in quaternion(), q2 in quaternion(), f4 in coeffs::<25>(), f16 in coeffs::<289>()
    ) {
        let r1 = Rotation::from_quaternion(q1[0], q1[1], q1[2], q1[3]).unwrap();
        let r2 = Rotation::from_quaternion(q2[0], q2[1], q2[2], q2[3]).unwrap();
        fn go<const N: usize>(r1: &Rotation<f64>, r2: &Rotation<f64>, f: &Sh<f64, N>) -> Result<(), TestCaseError> {
            let lmax = Sh::<f64, N>::L;
            let bar = (rot_budget(lmax, f64::EPSILON) + 3.0 * lmax as f64 * f64::EPSILON) * f.norm();
            let g = r1.rotate(f);
            for l in 0..=lmax {
                let (ef, eg) = (f.band_energy(l).sqrt(), g.band_energy(l).sqrt());
                prop_assert!((ef - eg).abs() <= rot_budget(l, f64::EPSILON) * ef + 1e-300,
                    "L={lmax} band {l}: {ef} -> {eg}");
            }
            let two = r2.rotate(&g);
            let once = r1.then(r2).rotate(f);
            prop_assert!(max_diff(&two, &once) <= 2.0 * bar, "composition: {:e}", max_diff(&two, &once));
            let back = r1.inverse().rotate(&g);
            prop_assert!(max_diff(&back, f) <= 2.0 * bar, "inverse: {:e}", max_diff(&back, f));
            // The three methods agree.
            let one = core::array::from_ref(f);
            let (s, i, z) = (r1.rotate_sampling(one)[0], r1.rotate_ivanic(one)[0], r1.rotate_zxzxz(one)[0]);
            prop_assert!(max_diff(&s, &i) <= 2.0 * bar, "sampling vs recurrence: {:e}", max_diff(&s, &i));
            prop_assert!(max_diff(&z, &i) <= 2.0 * bar, "zxzxz vs recurrence: {:e}", max_diff(&z, &i));
            Ok(())
        }
        go::<25>(&r1, &r2, &f4)?;
        let f8: Sh<f64, 81> = f16.resize();
        go::<81>(&r1, &r2, &f8)?;
        let f9: Sh<f64, 100> = f16.resize();
        go::<100>(&r1, &r2, &f9)?;
        go::<289>(&r1, &r2, &f16)?;
    }

    /// f32: band energy within the budget at L = 8 by every method, for f32
    /// quaternions (rounded from the f64 ones; |q|² − 1 ≤ 2ε, inside the constructor's 256ε);
    /// the absolute slack covers bands whose terms are subnormal.
    #[test]
    fn rotation_f32_keeps_band_energy(q in quaternion(), f in coeffs::<81>()) {
        let r = Rotation::from_quaternion(q[0] as f32, q[1] as f32, q[2] as f32, q[3] as f32).unwrap();
        let f32v: Sh<f32, 81> = f.cast();
        let eps = f32::EPSILON as f64;
        for g in [r.rotate(&f32v), r.rotate_sampling(&[f32v])[0], r.rotate_zxzxz(&[f32v])[0], r.rotate_ivanic(&[f32v])[0]] {
            for l in 0..=8 {
                let (ef, eg) = ((f32v.band_energy(l) as f64).sqrt(), (g.band_energy(l) as f64).sqrt());
                prop_assert!((ef - eg).abs() <= rot_budget(l, eps) * ef + 1e-37, "band {l}: {ef} -> {eg}");
            }
        }
    }

    /// Projection is linear: accumulating `α·u + β·v` gives `α·U + β·V`. With compensated
    /// summation each coefficient is within `2ε·Σ|terms|` of exact (Neumaier) plus the
    /// rounding of forming the terms (`w·v` and `·Y`, 2 ulp each), so the difference of the
    /// two sides is within `8ε·Σ_k w_k(|α u_k| + |β v_k|)|Y_i(d_k)|`, computed here in f64.
    #[test]
    fn projection_is_linear(
        samples in proptest::collection::vec((dir_f32(), -10.0f32..10.0, -10.0f32..10.0, 0.0f32..1.0), 1..200),
        alpha in -4.0f32..4.0, beta in -4.0f32..4.0,
    ) {
        const N: usize = coeff_count(4);
        let mut au = Accumulator::<f32, N, 2>::new(Summation::Compensated);
        let mut mix = Accumulator::<f32, N, 1>::new(Summation::Compensated);
        let mut budget = [0.0f64; N];
        for &(d, u, v, w) in &samples {
            au.add(d, [u, v], w).unwrap();
            mix.add(d, [alpha * u + beta * v], w).unwrap();
            let y = Sh::<f32, N>::basis(d);
            for i in 0..N {
                budget[i] += w as f64 * ((alpha * u) as f64).abs().max(((alpha * u + beta * v) as f64).abs())
                    .max(((beta * v) as f64).abs()) * 2.0 * (y[i] as f64).abs();
            }
        }
        let [uu, vv] = au.finish();
        let [m] = mix.finish();
        for i in 0..N {
            let want = alpha as f64 * uu[i] as f64 + beta as f64 * vv[i] as f64;
            let tol = 8.0 * f32::EPSILON as f64 * budget[i] + 1e-30;
            prop_assert!((m[i] as f64 - want).abs() <= tol, "i={i}: {} vs {want} (tol {tol:e})", m[i]);
        }
        // Plain summation is linear to the same order (its error is n·ε·Σ|terms| at worst).
        let mut p = Accumulator::<f32, N, 1>::new(Summation::Plain);
        for &(d, u, _, w) in &samples {
            p.add(d, [alpha * u], w).unwrap();
        }
        let [pp] = p.finish();
        for i in 0..N {
            let tol = 2.0 * samples.len() as f64 * f32::EPSILON as f64 * budget[i] + 1e-30;
            prop_assert!((pp[i] as f64 - alpha as f64 * uu[i] as f64).abs() <= tol + 8.0 * f32::EPSILON as f64 * budget[i]);
        }
    }

    /// Convolving with the delta kernel is the identity: its eigenvalues are 1 up to the
    /// rounding of `z_l = √((2l+1)/4π)` and of `λ_l = √(4π/(2l+1))·z_l` (≤ 1.5 ulp), so every
    /// coefficient is within 2ε relative of the input — f32 and f64, up to L = 16.
    #[test]
    fn convolution_with_the_delta_is_the_identity(f in coeffs::<289>()) {
        let g = f.convolve(&Zonal::<f64, 17>::delta());
        for i in 0..289 {
            prop_assert!((g[i] - f[i]).abs() <= 2.0 * f64::EPSILON * f[i].abs(), "i={i}: {} vs {}", g[i], f[i]);
        }
        let f32v: Sh<f32, 289> = f.cast();
        let g = f32v.convolve(&Zonal::<f32, 17>::delta());
        for i in 0..289 {
            prop_assert!((g[i] - f32v[i]).abs() <= 2.0 * f32::EPSILON * f32v[i].abs(), "i={i}");
        }
    }
}
