//! Zonal harmonics: eigenvalues against closed forms and numeric integrals, rotation to a
//! direction against brute-force projection, Funk–Hecke convolution against direct
//! integration.

mod common_proj;
use common_proj::*;

use shkernel::project::{project_points, GaussLegendre, Summation};
use shkernel::zonal::clamped_cosine_eigenvalue;
use shkernel::{Direction, Libm, Sh, Zonal};

use std::f64::consts::PI;

/// C(l, l/2) exactly.
fn central_binomial(l: u64) -> u128 {
    let mut c: u128 = 1;
    for k in 0..l / 2 {
        c = c * (l - k) as u128 / (k + 1) as u128;
    }
    c
}

#[test]
fn clamped_cosine_eigenvalues_match_the_factorial_formula_and_integrals() {
    // Â_0 = π, Â_1 = 2π/3, Â_2 = π/4, odd l ≥ 3 zero, even l:
    // 2π(−1)^{l/2+1}/((l+2)(l−1)) · l!/(2^l ((l/2)!)²), with l!/((l/2)!)² = C(l, l/2) exact.
    assert!((clamped_cosine_eigenvalue(0) - PI).abs() < 1e-15);
    assert!((clamped_cosine_eigenvalue(1) - 2.0 * PI / 3.0).abs() < 1e-15);
    assert!((clamped_cosine_eigenvalue(2) - PI / 4.0).abs() < 1e-15);
    for l in 3..=100usize {
        let got = clamped_cosine_eigenvalue(l);
        if l % 2 == 1 {
            assert_eq!(got, 0.0, "l={l}");
            continue;
        }
        let sign = if (l / 2 + 1) % 2 == 0 { 1.0 } else { -1.0 };
        let want = 2.0 * PI * sign / ((l + 2) as f64 * (l - 1) as f64)
            * central_binomial(l as u64) as f64
            / 2f64.powi(l as i32);
        // A product of l/2 exact-ratio factors: ≤ l/2 + 2 roundings.
        assert!(
            (got - want).abs() <= (l as f64) * 2e-16 * want.abs(),
            "l={l}: {got} {want}"
        );
    }
    // Against 2π ∫₀¹ t P_l(t) dt by the test-side composite rule (exact: polynomial of degree
    // l + 1 ≤ 9 per panel needs l ≤ 8; 200 panels make the rest ≪ 1e-14).
    for l in 0..=20 {
        let num = 2.0 * PI * integrate(|t| t * legendre(l, t), 0.0, 1.0, 200);
        assert!((clamped_cosine_eigenvalue(l) - num).abs() < 1e-14, "l={l}");
    }
    // Ramamoorthi–Hanrahan's listed values Â_4 = −π/24, Â_6 = π/64.
    assert!((clamped_cosine_eigenvalue(4) + PI / 24.0).abs() < 1e-16);
    assert!((clamped_cosine_eigenvalue(6) - PI / 64.0).abs() < 1e-16);
    // The projections of max(cos θ, 0) on Y_l0 (field notes): 0.886227, 1.023327, 0.495416.
    let z = Zonal::<f64, 3>::clamped_cosine();
    for (zl, want) in z.coeffs.iter().zip([0.886227, 1.023327, 0.495416]) {
        assert!((zl - want).abs() < 5e-7, "{zl} {want}");
    }
}

#[test]
fn rotate_to_equals_brute_force_projection_of_the_rotated_function() {
    // k(θ) = Σ z_l √((2l+1)/4π) P_l(cos θ), band 6 with random z_l; its rotation to d has
    // band 6 too, so the exact Gauss rule of degree 6 projects k(ω·d) exactly: 1e-14.
    let mut r = Lcg(3);
    let z = Zonal::<f64, 7>::from_array(core::array::from_fn(|_| r.sym()));
    let kfun = |t: f64| {
        (0..7)
            .map(|l| z.coeffs[l] * ((2 * l + 1) as f64 / (4.0 * PI)).sqrt() * legendre(l, t))
            .sum::<f64>()
    };
    for _ in 0..5 {
        let d = d64(r.dir());
        let got: Sh<f64, 49> = z.rotate_to(d);
        let rule = GaussLegendre::<f64, Libm>::new(6).unwrap();
        let [want] = project_points::<f64, 49, 1>(
            rule.points(),
            |w| [kfun(w.dot(d))],
            Summation::Compensated,
        )
        .unwrap();
        assert!(max_diff(&got, &want) < 1e-14, "{}", max_diff(&got, &want));
        // And eval(t) is the same function.
        for t in [-1.0, -0.3, 0.0, 0.5, 1.0] {
            assert!((z.eval(t) - kfun(t)).abs() < 1e-14);
        }
    }
    // About +z only the m = 0 slots are set, and they are the z_l.
    let at_z: Sh<f64, 49> = z.rotate_to(Direction::Z);
    for l in 0..7usize {
        for m in -(l as isize)..=(l as isize) {
            let v = at_z.get(l, m).unwrap();
            let want = if m == 0 { z.coeffs[l] } else { 0.0 };
            assert!((v - want).abs() < 1e-15, "{l} {m}");
        }
    }
    // Bands beyond the zonal band limit are zero; eigenvalues beyond it are zero.
    let wide: Sh<f64, 81> = z.rotate_to(Direction::Z);
    assert_eq!(wide.band_energy(7) + wide.band_energy(8), 0.0);
    assert_eq!(z.eigenvalue(9), 0.0);
    let back = Zonal::<f64, 7>::from_eigenvalues(core::array::from_fn(|l| z.eigenvalue(l)));
    for l in 0..7 {
        assert!((back.coeffs[l] - z.coeffs[l]).abs() < 1e-15);
    }
}

#[test]
fn funk_hecke_convolution_matches_direct_integration() {
    // (k ⋆ f)(n) = ∫ k(n·ω) f(ω) dω. With k of band 4 and f of band 4 the integrand has band
    // 8, so the exact rule of degree 4 (band ≤ 2·4) integrates it exactly: 1e-13.
    let mut r = Lcg(8);
    let z = Zonal::<f64, 5>::from_array(core::array::from_fn(|_| r.sym()));
    let f = random_sh::<25>(4);
    let g = f.convolve(&z);
    let kfun = |t: f64| {
        (0..5)
            .map(|l| z.coeffs[l] * ((2 * l + 1) as f64 / (4.0 * PI)).sqrt() * legendre(l, t))
            .sum::<f64>()
    };
    let rule = GaussLegendre::<f64, Libm>::new(4).unwrap();
    for _ in 0..10 {
        let n = d64(r.dir());
        let direct: f64 = rule
            .points()
            .map(|(w, wt)| wt * kfun(n.dot(w)) * f.eval(w))
            .sum();
        assert!((g.eval(n) - direct).abs() < 1e-13, "{} {direct}", g.eval(n));
    }
    // Irradiance is convolution with the clamped cosine, band by band.
    let e = f.irradiance();
    let e2 = f.convolve(&Zonal::<f64, 5>::clamped_cosine());
    assert!(max_diff(&e, &e2) < 1e-15);
}

#[test]
fn cone_and_phong_zonals_match_numeric_eigenvalues_and_limits() {
    for alpha in [1e-6f64, 0.3, 1.2, 2.9] {
        let z = Zonal::<f64, 17>::cone(alpha).unwrap();
        let x = alpha.cos();
        let r = 1.0 / (2.0 * PI * (1.0 - x));
        for l in 0..17 {
            // λ_l = 2π R ∫_x^1 P_l: the rule is exact on [x, 1] for l ≤ 9 per panel; 50 panels.
            let num = 2.0 * PI * r * integrate(|t| legendre(l, t), x, 1.0, 50);
            // 1e-12 on λ of order 1. At tiny α the numeric side loses (1−x)⁻¹ digits: use the
            // expansion λ_l = 1 − l(l+1)ε/4 + O(ε²), ε = 1 − cos α = 2 sin²(α/2) (O(ε²) ~ 1e-24).
            let eps = 2.0 * (alpha / 2.0).sin().powi(2);
            let want = if alpha < 1e-3 {
                1.0 - (l * (l + 1)) as f64 * eps / 4.0
            } else {
                num
            };
            assert!(
                (z.eigenvalue(l) - want).abs() < 1e-12,
                "α={alpha} l={l}: {} {want}",
                z.eigenvalue(l)
            );
        }
    }
    let d = Zonal::<f64, 9>::delta();
    let c0 = Zonal::<f64, 9>::cone(0.0).unwrap();
    assert_eq!(d, c0);
    let all = Zonal::<f64, 9>::cone(PI).unwrap();
    assert!((all.eigenvalue(0) - 1.0).abs() < 1e-15);
    assert!((1..9).all(|l| all.eigenvalue(l).abs() < 1e-15));
    for s in [0.0f64, 0.5, 3.0, 20.0] {
        let z = Zonal::<f64, 13>::phong(s).unwrap();
        for l in 0..13 {
            // λ_l = (s+1) ∫₀¹ t^s P_l dt, with t = u² so the integrand 2u^{2s+1} P_l(u²) is
            // smooth at 0 for the s tested; 200 panels: ≪ 1e-12.
            let num = (s + 1.0)
                * integrate(
                    |u| 2.0 * u.powf(2.0 * s + 1.0) * legendre(l, u * u),
                    0.0,
                    1.0,
                    200,
                );
            assert!(
                (z.eigenvalue(l) - num).abs() < 1e-12,
                "s={s} l={l}: {} {num}",
                z.eigenvalue(l)
            );
        }
    }
    assert!(Zonal::<f64, 3>::phong(f64::NAN).is_err() && Zonal::<f64, 3>::cone(-1.0).is_err());
    // f32 zonal agrees with f64 to f32 rounding.
    let a = Zonal::<f32, 9>::cone(0.7).unwrap();
    let b = Zonal::<f64, 9>::cone(0.7f32 as f64).unwrap();
    for l in 0..9 {
        assert!((a.coeffs[l] as f64 - b.coeffs[l]).abs() < 1e-7);
    }
}
