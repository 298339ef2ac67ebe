//! Direction constructors from raw floats (every bit pattern), with every backend, and
//! evaluation at whatever they accept. Also the unchecked fast path: no panic for any input.
#![no_main]

use libfuzzer_sys::fuzz_target;
use shkernel::{coeff_count, Direction, Error, Libm, Micromath, Sh};
use shkernel_fuzz::{check_basis, check_new};

const E32: f64 = f32::EPSILON as f64;

fuzz_target!(|input: ([f32; 3], [f64; 3], [f32; 2], [f64; 2])| {
    let (v, w, a, b) = input;

    // Checked constructors; tolerances as in tests/properties.rs (libm: 4 ulp; micromath: its
    // tested inv_sqrt accuracy per Newton step count).
    if let Some(d) = check_new(v, Direction::new(v[0], v[1], v[2]), 4.0 * E32) {
        check_basis::<f32, { coeff_count(4) }>(d, 1.0);
        check_basis::<f32, { coeff_count(12) }>(d, 1.0);
    }
    check_new(v, Direction::try_from(v), 4.0 * E32);
    check_new(v, Direction::new_with::<Libm>(v[0], v[1], v[2]), 4.0 * E32);
    if let Some(d) = check_new(
        v,
        Direction::new_with::<Micromath<0>>(v[0], v[1], v[2]),
        0.05,
    ) {
        // Off the sphere by up to 5 %: the homogeneous forms (L = 4 is the x86-64 SSE kernel,
        // L = 6 the banded f32 recurrence on SIMD targets) keep |Y_l| ≤ B_l·s^l.
        check_basis::<f32, { coeff_count(4) }>(d, 1.05);
        check_basis::<f32, { coeff_count(6) }>(d, 1.05);
    }
    check_new(
        v,
        Direction::new_with::<Micromath<2>>(v[0], v[1], v[2]),
        1e-4,
    );
    if let Some(d) = check_new(w, Direction::new(w[0], w[1], w[2]), 4.0 * f64::EPSILON) {
        check_basis::<f64, { coeff_count(3) }>(d, 1.0);
        check_basis::<f64, { coeff_count(10) }>(d, 1.0);
    }

    // From angles: a typed error exactly for non-finite angles, else a unit vector.
    for r in [
        Direction::<f32>::from_angles(a[0], a[1]),
        Direction::<f32>::from_angles_with::<Micromath<2>>(a[0], a[1]),
    ] {
        match r {
            Err(e) => assert!(
                e == Error::NonFinite && !(a[0].is_finite() && a[1].is_finite()),
                "{a:?}: {e:?}"
            ),
            Ok(d) => {
                let c = d.to_array().map(f64::from);
                let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
                assert!((n - 1.0).abs() <= 1e-4, "{a:?}: |d| = {n}");
            }
        }
    }
    match Direction::<f64>::from_angles(b[0], b[1]) {
        Err(e) => assert!(
            e == Error::NonFinite && !(b[0].is_finite() && b[1].is_finite()),
            "{b:?}: {e:?}"
        ),
        Ok(d) => {
            let c = d.to_array();
            let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            assert!((n - 1.0).abs() <= 4.0 * f64::EPSILON, "{b:?}: |d| = {n}");
        }
    }

    // The unchecked fast path: any bits, no panic (NaN/inf may propagate: documented policy).
    let u = Direction::new_unchecked(v[0], v[1], v[2]);
    std::hint::black_box(Sh::<f32, { coeff_count(3) }>::basis(u));
    std::hint::black_box(Sh::<f32, { coeff_count(9) }>::basis(u));
    let u = Direction::new_unchecked(w[0], w[1], w[2]);
    std::hint::black_box(Sh::<f64, { coeff_count(8) }>::basis(u));
    std::hint::black_box(Sh::<f64, { coeff_count(9) }>::basis(u));
});
