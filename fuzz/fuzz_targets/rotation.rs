//! Rotation constructors from raw floats (matrix, quaternion, axis–angle) and applying the
//! accepted rotations (sampling, Ivanic–Ruedenberg, explicit matrix) to arbitrary coefficient
//! vectors: typed errors exactly as documented; accepted rotations give finite results that
//! preserve every band's energy.
#![no_main]

use libfuzzer_sys::fuzz_target;
use shkernel::rotation::block_len;
use shkernel::{coeff_count, Direction, Error, Micromath, Real, Rotation, Sh};
use shkernel_fuzz::{sanitize, subnormal};

/// `max |RᵀR − I|` and `det R`, in f64 (entries of f32 or f64 matrices).
fn gram_det<T: Real>(m: [[T; 3]; 3]) -> (f64, f64) {
    let m = m.map(|r| r.map(|v| v.to_f64()));
    let mut g = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let s = m[0][i] * m[0][j] + m[1][i] * m[1][j] + m[2][i] * m[2][j];
            g = g.max((s - if i == j { 1.0 } else { 0.0 }).abs());
        }
    }
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    (g, det)
}

/// The checked matrix constructor against the documented classification. `slack` absorbs the
/// difference between the kernel's own-precision check and this f64 one near the threshold.
fn check_from_matrix<T: Real>(m: [[T; 3]; 3]) -> Option<Rotation<T>> {
    let tol = Rotation::<T>::tolerance().to_f64();
    let slack = 16.0 * T::EPSILON.to_f64();
    let r = Rotation::from_matrix(m);
    if m.iter().flatten().any(|v| !v.is_finite()) {
        assert_eq!(r, Err(Error::NonFinite), "{m:?}");
        return None;
    }
    let (g, det) = gram_det(m);
    match r {
        Ok(r) => {
            assert!(
                g <= tol + slack && det > 0.0,
                "{m:?}: accepted with |RᵀR−I| = {g:e}, det {det}"
            );
            Some(r)
        }
        Err(Error::NotOrthonormal) => {
            assert!(
                g > tol - slack, // g is never NaN (f64::max drops NaN)
                "{m:?}: rejected as not orthonormal, |RᵀR−I| = {g:e}"
            );
            None
        }
        Err(Error::NotProperRotation) => {
            assert!(
                g <= tol + slack && det < 0.0,
                "{m:?}: rejected as reflection, det {det}"
            );
            None
        }
        Err(e) => panic!("{m:?}: unexpected {e:?}"),
    }
}

/// Rotate `f` (sanitized to |a| ≤ 2^60) by every method: finite, and each band's energy kept
/// within `(l+1)·1e-3` relative (f32) — loose on purpose: an accepted matrix is orthonormal
/// only to 256ε, which band l amplifies about l-fold, times the sampling sets' κ ≤ 4. Plus an
/// absolute `(2l+1)²` smallest subnormals for bands whose terms underflow.
fn check_rotate<T: Real, const N: usize, const K: usize>(r: &Rotation<T>, a: &[T]) {
    let mut it = sanitize(a, T::from_f64(2f64.powi(60))).chain(core::iter::repeat(T::ZERO));
    let f = Sh::<T, N>::from_array(core::array::from_fn(|_| it.next().unwrap_or(T::ZERO)));
    let rel = if T::MANTISSA_DIGITS == 24 {
        1e-3
    } else {
        1e-11
    };
    let outs = [
        r.rotate(&f),
        r.rotate_sampling(core::array::from_ref(&f))[0],
        r.rotate_ivanic(core::array::from_ref(&f))[0],
        r.rotate_zxzxz(core::array::from_ref(&f))[0],
        r.matrix::<N, K>().apply(&f),
    ];
    for (k, g) in outs.iter().enumerate() {
        assert!(
            g.is_finite(),
            "method {k}: non-finite rotation of finite input"
        );
        for l in 0..=Sh::<T, N>::L {
            let e = |s: &Sh<T, N>| {
                (l * l..(l + 1) * (l + 1))
                    .map(|i| s[i].to_f64().powi(2))
                    .sum::<f64>()
                    .sqrt()
            };
            let (ef, eg) = (e(&f), e(g));
            let w = (2 * l + 1) as f64;
            assert!(
                (eg - ef).abs() <= rel * (l + 1) as f64 * ef + w * w * subnormal::<T>(),
                "method {k} band {l}: energy {ef:e} -> {eg:e}"
            );
        }
    }
}

/// Raw input: method selector, an f32 matrix, a quaternion, axis–angle, an f64 matrix,
/// coefficients.
type Raw = (
    u8,
    [[f32; 3]; 3],
    [f32; 4],
    [f32; 4],
    [[f64; 3]; 3],
    Vec<f32>,
);

fuzz_target!(|input: Raw| {
    let (sel, m, q, aa, m64, a) = input;

    // Matrices: raw bits; and the same matrix "repaired" to be nearly orthonormal, so the
    // accepted path is exercised too (Gram–Schmidt of the rows, in f64, rounded back).
    let mut rots = Vec::new();
    rots.extend(check_from_matrix(m));
    if let Some(o) = orthonormalize(m) {
        rots.extend(check_from_matrix(o));
    }
    check_from_matrix(m64);

    // Quaternions.
    let tol = Rotation::<f32>::tolerance() as f64;
    let n2: f64 = q.iter().map(|&v| (v as f64).powi(2)).sum();
    match Rotation::from_quaternion(q[0], q[1], q[2], q[3]) {
        Err(Error::NonFinite) => assert!(q.iter().any(|v| !v.is_finite()), "{q:?}"),
        Err(Error::NotUnitQuaternion) => {
            assert!(
                q.iter().all(|v| v.is_finite()) && (n2 - 1.0).abs() > tol - 1e-6,
                "{q:?}: |q|² = {n2}"
            )
        }
        Err(e) => panic!("{q:?}: unexpected {e:?}"),
        Ok(r) => {
            assert!(
                (n2 - 1.0).abs() <= tol + 1e-6,
                "{q:?}: accepted with |q|² = {n2}"
            );
            // The matrix built from an accepted quaternion passes the matrix check.
            assert!(
                Rotation::from_matrix(r.matrix3()).is_ok(),
                "{q:?} -> {:?}",
                r.matrix3()
            );
            rots.push(r);
        }
    }
    // The unchecked quaternion path: no panic for any input.
    std::hint::black_box(Rotation::from_quaternion_unchecked(q[0], q[1], q[2], q[3]));

    // Axis–angle: an error exactly for a non-finite angle; the result is a proper rotation.
    if let Ok(axis) = Direction::new(aa[0], aa[1], aa[2]) {
        for r in [
            Rotation::from_axis_angle(axis, aa[3]),
            Rotation::from_axis_angle_with::<Micromath<2>>(axis, aa[3]),
        ] {
            match r {
                Err(e) => assert!(e == Error::NonFinite && !aa[3].is_finite(), "{aa:?}: {e:?}"),
                Ok(r) => {
                    let (g, det) = gram_det(r.matrix3());
                    assert!(g <= tol && det > 0.0, "{aa:?}: |RᵀR−I| = {g:e}, det {det}");
                    rots.push(r);
                }
            }
        }
    }

    for r in &rots {
        // `L = 3` and `5` run the x86-64 SSE kernel's own layouts (bands 2 and 3 alone in the
        // shared pass; an odd top band).
        match sel % 7 {
            0 => check_rotate::<f32, { coeff_count(1) }, { block_len(1) }>(r, &a),
            1 => check_rotate::<f32, { coeff_count(2) }, { block_len(2) }>(r, &a),
            2 => check_rotate::<f32, { coeff_count(3) }, { block_len(3) }>(r, &a),
            3 => check_rotate::<f32, { coeff_count(4) }, { block_len(4) }>(r, &a),
            4 => check_rotate::<f32, { coeff_count(5) }, { block_len(5) }>(r, &a),
            5 => check_rotate::<f32, { coeff_count(8) }, { block_len(8) }>(r, &a),
            _ => check_rotate::<f32, { coeff_count(11) }, { block_len(11) }>(r, &a),
        }
    }
});

/// Gram–Schmidt on the rows in f64; `None` if they are degenerate or non-finite.
fn orthonormalize(m: [[f32; 3]; 3]) -> Option<[[f32; 3]; 3]> {
    let m = m.map(|r| r.map(f64::from));
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let unit = |a: [f64; 3]| {
        let n = dot(a, a).sqrt();
        (n.is_finite() && n > 1e-30).then(|| a.map(|v| v / n))
    };
    let r0 = unit(m[0])?;
    let p = dot(m[1], r0);
    let r1 = unit([
        m[1][0] - p * r0[0],
        m[1][1] - p * r0[1],
        m[1][2] - p * r0[2],
    ])?;
    let r2 = [
        r0[1] * r1[2] - r0[2] * r1[1],
        r0[2] * r1[0] - r0[0] * r1[2],
        r0[0] * r1[1] - r0[1] * r1[0],
    ];
    let o = [r0, r1, r2].map(|r| r.map(|v| v as f32));
    o.iter().flatten().all(|v| v.is_finite()).then_some(o)
}
