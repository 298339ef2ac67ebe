//! Comparison helpers shared by the suites. Every tolerance is passed in by the caller, next to
//! the justification of its value.

use crate::println;

/// `|got − want| ≤ tol`, printing the first few violations (so a failure log says where).
pub fn close(what: &str, i: usize, got: f64, want: f64, tol: f64) -> bool {
    let ok = (got - want).abs() <= tol;
    if !ok {
        println!(
            "  {what}[{i}]: got {got:e}, want {want:e}, |diff| {:e} > tol {tol:e}",
            (got - want).abs()
        );
    }
    ok
}

/// The band `l` of coefficient index `i = l(l+1)+m`.
pub fn band_of(i: usize) -> usize {
    let mut l = 0;
    while (l + 1) * (l + 1) <= i {
        l += 1;
    }
    l
}

use shkernel::{Direction, Math, Real, Sh};

use crate::reference::Record;

/// The crate's documented per-band error bound of the basis at a direction normalised to
/// relative accuracy `ε + δ` (`ε` the type's epsilon, `δ` the backend's excess error):
/// `(ε + δ)·(l+1)²·√((2l+1)/4π)` — a relative change `δ` of the input moves `Y_lm` by up to
/// `(l+1)²·√((2l+1)/4π)·δ` (the gradient of a band-`l` polynomial on the sphere), and the
/// crate's docs bound the rounding of its own arithmetic by the `ε` term.
pub fn band_tolerance<T: Real>(l: usize, delta: f64) -> f64 {
    let eps = T::EPSILON.to_f64();
    let lf = l as f64;
    let norm2 = (2.0 * lf + 1.0) / (4.0 * core::f64::consts::PI);
    (eps + delta) * (lf + 1.0) * (lf + 1.0) * libm::sqrt(norm2)
}

/// Extra relative error of micromath's inverse square root after `newton` Newton steps, from
/// its documented raw accuracy (`MAX_ERROR = 0.05`): each step maps a relative error `e` to
/// `1.5·e²` (plus about three roundings of the step's own arithmetic).
pub fn micromath_delta(newton: u32) -> f64 {
    let mut e = 0.05;
    for _ in 0..newton {
        e = 1.5 * e * e + 3.0 * f32::EPSILON as f64;
    }
    e
}

/// Compare `Sh::<T, N>::basis` at each record's normalised input with the record's reference
/// values, band by band with [`band_tolerance`].
pub fn basis_matches<T: Real, M: Math<T>, const N: usize, const R: usize>(
    recs: &[Record<T, R>],
    delta: f64,
) -> bool {
    let mut ok = true;
    for (r, rec) in recs.iter().enumerate() {
        let Ok(d) = Direction::new_with::<M>(rec.v[0], rec.v[1], rec.v[2]) else {
            println!("  record {r}: rejected");
            return false;
        };
        let y = Sh::<T, N>::basis(d);
        for (i, (&got, &want)) in y.coeffs.iter().zip(rec.y.iter()).enumerate() {
            let tol = band_tolerance::<T>(band_of(i), delta);
            ok &= close("Y", r * 1000 + i, got.to_f64(), want, tol);
        }
    }
    ok
}
