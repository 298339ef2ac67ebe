//! Evaluation on the target against the independent mpmath reference, and orthonormality of
//! the basis by exact quadrature.
#![no_std]
#![no_main]

use shkernel::{coeff_count, Direction, Libm, Math, Micromath, Real, Sh};
use shkernel_firmware::check::{band_tolerance, basis_matches, micromath_delta};
use shkernel_firmware::reference::{F32_L4, F32_L8, F64_L10};

const L2: usize = coeff_count(2);
const L4: usize = coeff_count(4);
const L8: usize = coeff_count(8);
const L10: usize = coeff_count(10);

// 5-point Gauss–Legendre rule on [−1, 1] (Abramowitz & Stegun 25.4.30): exact for polynomials
// in z of degree ≤ 9, so for every product Y_i·Y_j with l ≤ 4.
#[allow(clippy::excessive_precision)] // the digits as tabulated
const GL5: [(f64, f64); 5] = [
    (-0.906_179_845_938_663_993, 0.236_926_885_056_189_088),
    (-0.538_469_310_105_683_091, 0.478_628_670_499_366_468),
    (0.0, 0.568_888_888_888_888_889),
    (0.538_469_310_105_683_091, 0.478_628_670_499_366_468),
    (0.906_179_845_938_663_993, 0.236_926_885_056_189_088),
];
// Uniform azimuths: exact for trigonometric polynomials of degree < 9, i.e. every product of
// two functions with |m| ≤ 4.
const NPHI: usize = 9;

/// `∫ Y_i Y_j dΩ` by the product rule above (nodes in f64, basis in `T` at directions
/// normalised with backend `M`), compared with the identity. A basis error of at most `e` per
/// value moves each entry by at most `2·e·∫|Y| ≤ 2·e·√(4π)` (Cauchy–Schwarz), so the tolerance
/// is that with `e` the band bound of the highest band.
fn orthonormal<T: Real, M: Math<T>, const N: usize>(delta: f64) -> bool {
    let mut gram = [[0.0f64; N]; N];
    for &(z, w) in &GL5 {
        let rho = libm::sqrt(1.0 - z * z);
        for k in 0..NPHI {
            let (s, c) = libm::sincos(2.0 * core::f64::consts::PI * k as f64 / NPHI as f64);
            let f = |v: f64| T::from_f64(v);
            let Ok(d) = Direction::new_with::<M>(f(rho * c), f(rho * s), f(z)) else {
                return false;
            };
            let y = Sh::<T, N>::basis(d);
            let wk = w * 2.0 * core::f64::consts::PI / NPHI as f64;
            for i in 0..N {
                for j in 0..N {
                    gram[i][j] += wk * y[i].to_f64() * y[j].to_f64();
                }
            }
        }
    }
    let l = Sh::<T, N>::L;
    let tol = 2.0 * band_tolerance::<T>(l, delta) * libm::sqrt(4.0 * core::f64::consts::PI);
    let mut ok = true;
    for (i, row) in gram.iter().enumerate() {
        for (j, &g) in row.iter().enumerate() {
            let want = if i == j { 1.0 } else { 0.0 };
            ok &= shkernel_firmware::check::close("gram", i * N + j, g, want, tol);
        }
    }
    ok
}

type Mm2 = Micromath<2>;
type Mm3 = Micromath<3>;

shkernel_firmware::main!(
    "eval",
    &[
        (
            "f32_libm_l4_reference",
            || basis_matches::<f32, Libm, L4, L4>(&F32_L4, 0.0)
        ),
        (
            "f32_libm_l2_reference",
            || basis_matches::<f32, Libm, L2, L4>(&F32_L4, 0.0)
        ),
        (
            "f32_libm_l8_reference",
            || basis_matches::<f32, Libm, L8, L8>(&F32_L8, 0.0)
        ),
        ("f32_micromath2_l4_reference", || {
            basis_matches::<f32, Mm2, L4, L4>(&F32_L4, micromath_delta(2))
        }),
        ("f32_micromath3_l4_reference", || {
            basis_matches::<f32, Mm3, L4, L4>(&F32_L4, micromath_delta(3))
        }),
        ("f32_micromath2_l8_reference", || {
            basis_matches::<f32, Mm2, L8, L8>(&F32_L8, micromath_delta(2))
        }),
        ("f64_libm_l8_reference", || basis_matches::<
            f64,
            Libm,
            L8,
            L10,
        >(&F64_L10, 0.0)),
        ("f64_libm_l10_reference", || basis_matches::<
            f64,
            Libm,
            L10,
            L10,
        >(&F64_L10, 0.0)),
        ("f32_libm_l2_orthonormal", || orthonormal::<f32, Libm, L2>(
            0.0
        )),
        ("f32_libm_l4_orthonormal", || orthonormal::<f32, Libm, L4>(
            0.0
        )),
        ("f32_micromath2_l4_orthonormal", || orthonormal::<
            f32,
            Mm2,
            L4,
        >(
            micromath_delta(2)
        )),
        ("f64_libm_l4_orthonormal", || orthonormal::<f64, Libm, L4>(
            0.0
        )),
    ]
);
