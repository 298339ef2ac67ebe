//! The checked direction constructors: typed errors for bad input, correct normalisation over
//! the whole floating-point range (subnormal to near-maximal components), angles.

use shkernel::{Direction, Error, Math, Real};

/// |v/|v| − d| per component, with v normalised exactly in f64 (f32 inputs widen exactly; for
/// f64 inputs the f64 reference itself is scaled by an exact power of two first).
fn normalisation_error<T: Real>(v: [T; 3], d: Direction<T>) -> f64 {
    let v = v.map(|c| c.to_f64());
    let m = v.iter().fold(0.0f64, |a, c| a.max(c.abs()));
    let s = v.map(|c| c / m); // exact for f32 inputs; ≤ 0.5 ulp for f64 ones
    let n = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    let d = d.to_array().map(|c| c.to_f64());
    (0..3).map(|i| (s[i] / n - d[i]).abs()).fold(0.0, f64::max)
}

#[test]
fn zero_nan_and_infinity_are_typed_errors() {
    assert_eq!(Direction::new(0.0f32, 0.0, 0.0), Err(Error::ZeroVector));
    assert_eq!(Direction::new(-0.0f64, 0.0, -0.0), Err(Error::ZeroVector));
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert_eq!(Direction::new(bad, 1.0, 0.0), Err(Error::NonFinite));
        assert_eq!(Direction::new(0.0, bad, 0.0), Err(Error::NonFinite));
        assert_eq!(Direction::new(0.0, 0.0, bad), Err(Error::NonFinite));
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(Direction::new(1.0, 2.0, bad), Err(Error::NonFinite));
    }
    assert_eq!(
        Direction::<f32>::from_angles(f32::NAN, 0.0),
        Err(Error::NonFinite)
    );
    assert_eq!(
        Direction::<f64>::from_angles(0.0, f64::INFINITY),
        Err(Error::NonFinite)
    );
    assert_eq!(
        Direction::<f32>::try_from([0.0, 0.0, 0.0]),
        Err(Error::ZeroVector)
    );
}

#[test]
fn normalises_across_the_whole_range_f32() {
    // Tolerance: the result is x·(1/√n²) with three roundings (n², √, ×) plus the division's:
    // ≤ 2 ulp of a component ≤ 1, i.e. 2.4e-7.
    let cases: [[f32; 3]; 10] = [
        [1e-45, 0.0, 0.0],               // smallest subnormal alone
        [1e-45, 1e-45, 1e-45],           // subnormals only
        [3e-41, -7e-42, 1.1e-40],        // mixed subnormals
        [1e-38, 2e-38, -3e-38],          // smallest normals
        [3e38, 3e38, 3e38],              // squares would overflow
        [f32::MAX, -f32::MAX, f32::MAX], // the largest finite value
        [1e-38, 3e38, 1.0],              // mixed scales
        [1e-30, 1e-30, 1.0],             // 1e-30 from the pole
        [0.6, 0.8, 0.0],                 // already unit
        [-2.0, 3.0, 6.0],                // |v| = 7
    ];
    for v in cases {
        let d = Direction::new(v[0], v[1], v[2]).unwrap_or_else(|e| panic!("{v:?}: {e}"));
        let e = normalisation_error(v, d);
        assert!(e <= 2.4e-7, "{v:?}: error {e:.3e}");
        assert!(d.to_array().iter().all(|c| c.is_finite()));
    }
}

#[test]
fn normalises_across_the_whole_range_f64() {
    // Same four roundings in f64 (4.5e-16), plus ≤ 0.5 ulp from the reference's own scaling.
    let cases: [[f64; 3]; 8] = [
        [5e-324, 0.0, 0.0],
        [5e-324, -5e-324, 1e-323],
        [1e-310, -3e-310, 2e-310],
        [1.7e308, 1.7e308, -1.7e308],
        [f64::MAX, f64::MAX, f64::MAX],
        [1e-300, 1e300, 1.0],
        [1e-30, 0.0, -1.0],
        [2.0, -3.0, 6.0],
    ];
    for v in cases {
        let d = Direction::new(v[0], v[1], v[2]).unwrap_or_else(|e| panic!("{v:?}: {e}"));
        let e = normalisation_error(v, d);
        assert!(e <= 6e-16, "{v:?}: error {e:.3e}");
    }
}

#[cfg(feature = "micromath")]
#[test]
fn micromath_normalisation_follows_its_newton_steps() {
    use shkernel::Micromath;
    // Each Newton step roughly squares micromath's ~5% inv_sqrt error (see math.rs): the
    // direction error must shrink from ≲ 5e-2 (0 steps) to f32 rounding (3 steps, ≤ 4 ulp).
    let v = [0.3f32, -1.7, 2.9];
    let errs: Vec<f64> = [
        Direction::new_with::<Micromath<0>>(v[0], v[1], v[2]),
        Direction::new_with::<Micromath<1>>(v[0], v[1], v[2]),
        Direction::new_with::<Micromath<2>>(v[0], v[1], v[2]),
        Direction::new_with::<Micromath<3>>(v[0], v[1], v[2]),
    ]
    .into_iter()
    .map(|d| normalisation_error(v, d.unwrap()))
    .collect();
    assert!(
        errs[0] < 5e-2 && errs[1] < 5e-3 && errs[2] < 1e-4 && errs[3] < 4.8e-7,
        "{errs:?}"
    );
    for e in errs.windows(2) {
        assert!(e[1] <= e[0], "{errs:?}");
    }
    // Zero and non-finite input are rejected whatever the backend.
    assert_eq!(
        Direction::new_with::<Micromath>(0.0f32, 0.0, 0.0),
        Err(Error::ZeroVector)
    );
    assert_eq!(
        Direction::new_with::<Micromath>(f32::NAN, 0.0, 0.0),
        Err(Error::NonFinite)
    );
}

#[test]
fn angles_follow_the_physics_convention() {
    use std::f64::consts::{FRAC_PI_2, PI};
    // θ from +z, φ from +x towards +y. libm's sin/cos are within 1 ulp.
    let cases = [
        (0.0, 0.0, [0.0, 0.0, 1.0]),
        (PI, 0.0, [0.0, 0.0, -1.0]),
        (FRAC_PI_2, 0.0, [1.0, 0.0, 0.0]),
        (FRAC_PI_2, FRAC_PI_2, [0.0, 1.0, 0.0]),
        (FRAC_PI_2, PI, [-1.0, 0.0, 0.0]),
        (
            1.0,
            2.0,
            [1f64.sin() * 2f64.cos(), 1f64.sin() * 2f64.sin(), 1f64.cos()],
        ),
    ];
    for (theta, phi, want) in cases {
        let d = Direction::<f64>::from_angles(theta, phi).unwrap();
        for (got, want) in d.to_array().iter().zip(want) {
            assert!(
                (got - want).abs() <= 4e-16,
                "θ={theta} φ={phi}: {:?} vs {want:?}",
                d.to_array()
            );
        }
        let (t2, p2) = d.to_angles_with::<shkernel::Libm>();
        assert!((t2 - theta).abs() < 1e-15, "θ round trip");
        if theta != 0.0 && theta != PI {
            let dp = (p2 - phi).rem_euclid(2.0 * PI);
            assert!(
                dp < 1e-15 || 2.0 * PI - dp < 1e-15,
                "φ round trip {p2} vs {phi}"
            );
        }
        let f = Direction::<f32>::from_angles(theta as f32, phi as f32).unwrap();
        let s = <shkernel::Libm as Math<f64>>::sqrt(f.dot(f) as f64);
        assert!((s - 1.0).abs() < 2.4e-7);
    }
}
