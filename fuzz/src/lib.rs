//! Invariant checks shared by the fuzz targets. Each `check_*` panics (a libFuzzer finding)
//! when the kernel breaks its contract: a panic inside the kernel, a NaN or infinity computed
//! from validated input, or a wrong or missing typed error.
#![forbid(unsafe_code)]

use shkernel::{Direction, Error, Real, Sh};

/// What `Direction::new*` must return for `v` (from the docs): `NonFinite` if any component is
/// NaN or infinite, `ZeroVector` if all are zero, a direction otherwise.
pub fn expected_class<T: Real>(v: [T; 3]) -> Result<(), Error> {
    if v.iter().any(|c| !c.is_finite()) {
        Err(Error::NonFinite)
    } else if v.iter().all(|&c| c == T::ZERO) {
        Err(Error::ZeroVector)
    } else {
        Ok(())
    }
}

/// `max_i |d_i − v_i/|v||`, the reference normalised in f64 after dividing by the largest
/// component (exact for f32 inputs; ≤ 0.5 ulp per step for f64 ones).
pub fn direction_error<T: Real>(v: [T; 3], d: Direction<T>) -> f64 {
    let v = v.map(|c| c.to_f64());
    let m = v.iter().fold(0.0f64, |a, c| a.max(c.abs()));
    let s = v.map(|c| c / m);
    let n = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    let d = d.to_array().map(|c| c.to_f64());
    (0..3).map(|i| (s[i] / n - d[i]).abs()).fold(0.0, f64::max)
}

/// A constructor's result against the classification; `tol` bounds the per-component error of
/// an accepted direction (the backend's normalisation accuracy).
pub fn check_new<T: Real>(
    v: [T; 3],
    got: Result<Direction<T>, Error>,
    tol: f64,
) -> Option<Direction<T>> {
    match (expected_class(v), got) {
        (Err(want), Err(e)) => {
            assert_eq!(want, e, "{v:?}");
            None
        }
        (Ok(()), Ok(d)) => {
            let err = direction_error(v, d);
            assert!(err <= tol, "{v:?} -> {d:?}: error {err:e} > {tol:e}");
            Some(d)
        }
        (want, got) => panic!("{v:?}: expected {want:?}, got {got:?}"),
    }
}

/// `√((2l+1)/4π)`, the maximum of `|Y_lm|` on the unit sphere.
pub fn band_max(l: usize) -> f64 {
    ((2 * l + 1) as f64 / (4.0 * core::f64::consts::PI)).sqrt()
}

/// The per-band evaluation error bound of tests/reference.rs, `ε(l+1)²√((2l+1)/4π)`.
pub fn band_err<T: Real>(l: usize) -> f64 {
    T::EPSILON.to_f64() * ((l + 1) * (l + 1)) as f64 * band_max(l)
}

/// Every `Y_lm(d)` finite and `≤ (B_l + e_l)·s^l`, where `s ≥ 1` allows for a direction that is
/// unit only to an approximate backend's accuracy (`s = 1 + that accuracy`).
pub fn check_basis<T: Real, const N: usize>(d: Direction<T>, s: f64) {
    let y = Sh::<T, N>::basis(d);
    for l in 0..=Sh::<T, N>::L {
        let lim = (band_max(l) + band_err::<T>(l)) * s.powi(l as i32);
        for i in l * l..(l + 1) * (l + 1) {
            let v = y[i].to_f64();
            assert!(
                v.is_finite() && v.abs() <= lim,
                "{d:?} L={} i={i}: {v} (limit {lim})",
                Sh::<T, N>::L
            );
        }
    }
}

/// The coefficients of `a` with every non-finite value replaced by 0 and every magnitude
/// clamped to `max` (so the triangle-inequality bound of an evaluation cannot overflow).
pub fn sanitize<T: Real>(a: &[T], max: T) -> impl Iterator<Item = T> + '_ {
    a.iter().map(move |&v| {
        if v.is_finite() {
            v.max(-max).min(max)
        } else {
            T::ZERO
        }
    })
}

/// The smallest positive subnormal of `T`, as f64: the absolute rounding unit of results that
/// underflow.
pub fn subnormal<T: Real>() -> f64 {
    if T::MANTISSA_DIGITS == 24 {
        f32::from_bits(1) as f64
    } else {
        f64::from_bits(1)
    }
}

/// `Σ|a_i|(B_l + e_l)·(1 + 2Nε)` plus `2N` smallest subnormals (the absolute rounding of
/// products and sums that underflow): a bound on `|f(d)|` for any unit `d`.
fn eval_bound<T: Real, const N: usize>(f: &Sh<T, N>) -> f64 {
    let mut bound = 0.0;
    for l in 0..=Sh::<T, N>::L {
        for i in l * l..(l + 1) * (l + 1) {
            bound += f[i].to_f64().abs() * (band_max(l) + band_err::<T>(l));
        }
    }
    bound *= 1.0 + 2.0 * N as f64 * T::EPSILON.to_f64();
    bound + 2.0 * N as f64 * subnormal::<T>()
}

/// The coefficient vector of the sanitised `a`, zero-padded or cut to `N`.
fn coeffs<T: Real, const N: usize>(a: &[T], max: T) -> Sh<T, N> {
    let mut it = sanitize(a, max);
    Sh::from_array(core::array::from_fn(|_| it.next().unwrap_or(T::ZERO)))
}

/// `f(d)` finite and within [`eval_bound`].
pub fn check_eval<T: Real, const N: usize>(a: &[T], max: T, d: Direction<T>) {
    let f = coeffs::<T, N>(a, max);
    let v = f.eval(d).to_f64();
    let bound = eval_bound(&f);
    assert!(
        v.is_finite() && v.abs() <= bound,
        "{d:?}: f = {v}, bound {bound}"
    );
}

/// `batch::basis_batch` and `batch::eval_batch` at the directions `d` (on x86-64 with AVX, the
/// AVX copy): every `Y_lm` within `2e_l` of `Sh::basis` (each is within `e_l` of the true value)
/// plus 1000 smallest subnormals (the batch's documented absolute error within a subnormal
/// distance of a pole), and every `f(d_j)` finite and within [`eval_bound`].
pub fn check_batch<T: Real, const N: usize>(a: &[T], max: T, d: &[Direction<T>]) {
    let (x, y, z): (Vec<T>, Vec<T>, Vec<T>) = (
        d.iter().map(|d| d.x()).collect(),
        d.iter().map(|d| d.y()).collect(),
        d.iter().map(|d| d.z()).collect(),
    );
    let k = d.len();
    let mut out = vec![T::ZERO; N * k];
    shkernel::batch::basis_batch::<T, N>(&x, &y, &z, &mut out).expect("lengths agree");
    for (j, &dj) in d.iter().enumerate() {
        let want = Sh::<T, N>::basis(dj);
        for l in 0..=Sh::<T, N>::L {
            let tol = 2.0 * band_err::<T>(l) + 1000.0 * subnormal::<T>();
            for i in l * l..(l + 1) * (l + 1) {
                let (got, want) = (out[i * k + j].to_f64(), want[i].to_f64());
                assert!(
                    (got - want).abs() <= tol,
                    "{dj:?} L={} i={i}: batch {got}, basis {want}",
                    Sh::<T, N>::L
                );
            }
        }
    }
    let f = coeffs::<T, N>(a, max);
    let mut vals = vec![T::ZERO; k];
    shkernel::batch::eval_batch(&f, &x, &y, &z, &mut vals).expect("lengths agree");
    let bound = eval_bound(&f);
    for (v, dj) in vals.iter().zip(d) {
        let v = v.to_f64();
        assert!(
            v.is_finite() && v.abs() <= bound,
            "{dj:?}: f = {v}, bound {bound}"
        );
    }
}
