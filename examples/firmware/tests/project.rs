//! Projection on the target: a directional light against the mpmath reference, a clamped-cosine
//! lobe against its closed form, the accumulator, and a lit cube-map face against its exact
//! integrals (second-order convergence of the texel midpoint rule).
#![no_std]
#![no_main]

use shkernel::project::Face;
use shkernel::{
    coeff_count, Accumulator, CubeLayout, CubeMap, Direction, Libm, Light, Math, Micromath, Real,
    Sh, Summation,
};
use shkernel_firmware::check::{band_of, band_tolerance, close, micromath_delta};
use shkernel_firmware::reference::{Record, F32_L4, F64_L10};

const L4: usize = coeff_count(4);

/// A directional light of intensity `I` from `d` has `L_lm = I·Y_lm(d)`: compared with `I` times
/// the reference values, within `I` times the band bound plus one rounding of the product.
fn directional<T: Real, M: Math<T>, const N: usize, const R: usize>(
    recs: &[Record<T, R>],
    delta: f64,
) -> bool {
    let i = 2.5;
    recs.iter().all(|rec| {
        let Ok(d) = Direction::new_with::<M>(rec.v[0], rec.v[1], rec.v[2]) else {
            return false;
        };
        let Ok(light) = Light::directional(d, [T::from_f64(i)]) else {
            return false;
        };
        let [got] = light.project::<N>();
        (0..N).all(|k| {
            let want = i * rec.y[k];
            let tol =
                i * band_tolerance::<T>(band_of(k), delta) + libm::fabs(want) * T::EPSILON.to_f64();
            close("directional", k, got[k].to_f64(), want, tol)
        })
    })
}

/// One accumulator sample `(d, v, w)` is `v·w·Y(d)`; two samples at antipodes cancel every odd
/// band and double the even ones (`Y_lm(−d) = (−1)^l Y_lm(d)`).
fn accumulator<T: Real, M: Math<T>, const R: usize>(recs: &[Record<T, R>], delta: f64) -> bool {
    recs.iter().all(|rec| {
        let Ok(d) = Direction::new_with::<M>(rec.v[0], rec.v[1], rec.v[2]) else {
            return false;
        };
        let (v, w) = (T::from_f64(3.0), T::from_f64(0.5));
        let mut acc = Accumulator::<T, L4, 1>::new(Summation::Compensated);
        let ok = acc.add(d, [v], w).is_ok() && acc.add(-d, [v], w).is_ok();
        let [got] = acc.finish();
        ok && (0..L4).all(|k| {
            let l = band_of(k);
            let want = if l.is_multiple_of(2) {
                3.0 * rec.y[k]
            } else {
                0.0
            };
            // Two terms of 1.5·Y each (the factor 1.5 exact): twice the band bound, plus the
            // roundings of v·w·Y and of the sum.
            let tol =
                3.0 * band_tolerance::<T>(l, delta) + 3.0 * libm::fabs(want) * T::EPSILON.to_f64();
            close("accumulator", k, got[k].to_f64(), want, tol)
        })
    })
}

/// `k·max(cos θ, 0)` about +z has only zonal coefficients, `k·∫ max(z, 0) Y_l0 dω`
/// `= 2πk·N_l ∫₀¹ z P_l(z) dz`: `√π/2, √(π/3), √(5π)/8, 0, −√π/16` for `l = 0…4`.
fn clamped_cosine<T: Real>() -> bool {
    let pi = core::f64::consts::PI;
    let sp = libm::sqrt(pi);
    let zonal = [
        sp / 2.0,
        libm::sqrt(pi / 3.0),
        libm::sqrt(5.0 * pi) / 8.0,
        0.0,
        -sp / 16.0,
    ];
    let k = 1.5;
    let Ok(light) = Light::<T, 1>::clamped_cosine(Direction::Z, [T::from_f64(k)]) else {
        return false;
    };
    let [got] = light.project::<L4>();
    (0..L4).all(|i| {
        let l = band_of(i);
        let want = if i == l * (l + 1) { k * zonal[l] } else { 0.0 };
        // Eigenvalue and intensity rounded to T, times Y_l0(+z) within its band bound: a few
        // ulp of the value plus the band bound scaled by the eigenvalue (≤ 2.1 here).
        let tol =
            4.0 * libm::fabs(want) * T::EPSILON.to_f64() + 2.1 * k * band_tolerance::<T>(l, 0.0);
        close("cosine", i, got[i].to_f64(), want, tol)
    })
}

/// The +Z face of a cube map lit with radiance 1, the others black, face size `n`.
fn lit_face<T: Real, M: Math<T>>(n: usize) -> Option<Sh<T, L4>> {
    let r = CubeMap::<T, 1>::project_with::<M, L4>(
        n,
        CubeLayout::OpenGl,
        Summation::Compensated,
        |f, _, _| [if f == Face::PosZ { T::ONE } else { T::ZERO }],
    );
    r.ok().map(|[s]| s)
}

/// Exact integrals over the face `z = 1, |x|, |y| ≤ 1` (mpmath `quad`, 30 digits, and the
/// closed forms `∫dω = 2π/3`, `∫z dω = 2√2·atan(1/√2)`): `a_00 = Y_00·2π/3`,
/// `a_10 = 0.850578553855763277…`, `a_20 = 0.728365620394719380…`; every coefficient not
/// invariant under the square's symmetries (`x → −x`, `y → −y`, `x ↔ y`) vanishes.
///
/// Texel solid angles are exact, so `a_00` is exact to rounding (a few ε of it). The texel
/// midpoint rule integrates the rest with an error `c·h² + O(h⁴)`: halving the texel size must
/// divide the error by 4 (asserted within [3.5, 4.5]; in f64 the measured ratios are 4.00 and
/// 4.01), and at n = 16 it is below 1e-4 for `a_10` and 4e-4 for `a_20` (measured 7.1e-5 and
/// 3.3e-4 in f64). The symmetric zeros hold to the summation's rounding, 8ε·Σ|terms| ≤ 8ε·1.2.
fn cube_face<T: Real, M: Math<T>>() -> bool {
    let (Some(c8), Some(c16)) = (lit_face::<T, M>(8), lit_face::<T, M>(16)) else {
        return false;
    };
    let eps = T::EPSILON.to_f64();
    let y00 = 0.5 / libm::sqrt(core::f64::consts::PI);
    let a00 = y00 * 2.0 * core::f64::consts::PI / 3.0;
    let mut ok = close("a00", 0, c16[0].to_f64(), a00, 16.0 * eps * a00);
    for (i, exact, bound) in [
        (2usize, 0.850_578_553_855_763_3, 1e-4),
        (6, 0.728_365_620_394_719_4, 4e-4),
    ] {
        let (e8, e16) = (c8[i].to_f64() - exact, c16[i].to_f64() - exact);
        let ratio = e8 / e16;
        ok &= close("h² ratio", i, ratio, 4.0, 0.5)
            && close("a(n=16)", i, c16[i].to_f64(), exact, bound);
    }
    // Invariant under the square's symmetries are only m = 0 and cos 4φ (index 24).
    for i in (0..L4).filter(|i| ![0, 2, 6, 12, 20, 24].contains(i)) {
        ok &= close("symmetric zero", i, c16[i].to_f64(), 0.0, 8.0 * eps * 1.2);
    }
    ok
}

type Mm2 = Micromath<2>;

shkernel_firmware::main!(
    "project",
    &[
        ("f32_libm_l4_directional_light", || directional::<
            f32,
            Libm,
            L4,
            L4,
        >(&F32_L4, 0.0)),
        ("f32_micromath2_l4_directional_light", || {
            directional::<f32, Mm2, L4, L4>(&F32_L4, micromath_delta(2))
        }),
        ("f64_libm_l10_directional_light", || {
            directional::<f64, Libm, { coeff_count(10) }, { coeff_count(10) }>(&F64_L10, 0.0)
        }),
        ("f32_libm_accumulator_antipodes", || accumulator::<
            f32,
            Libm,
            L4,
        >(&F32_L4, 0.0)),
        ("f32_micromath2_accumulator_antipodes", || {
            accumulator::<f32, Mm2, L4>(&F32_L4, micromath_delta(2))
        }),
        ("f32_clamped_cosine_closed_form", clamped_cosine::<f32>),
        ("f64_clamped_cosine_closed_form", clamped_cosine::<f64>),
        ("f32_libm_cube_face", cube_face::<f32, Libm>),
        ("f64_libm_cube_face", cube_face::<f64, Libm>),
    ]
);
