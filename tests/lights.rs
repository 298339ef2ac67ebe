//! Analytic lights against brute-force projection of their radiance, degenerate sizes,
//! irradiance against Ramamoorthi–Hanrahan, and light sets.

mod common_proj;
use common_proj::*;

use shkernel::light::{Light, LightSet};
use shkernel::project::Fibonacci;
use shkernel::{Direction, Error, Libm, Sh};

use std::f64::consts::PI;

const N: usize = 81; // L = 8

fn axis() -> [f64; 3] {
    let v = [0.3f64, -0.5, 0.8];
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

#[test]
fn cone_light_matches_brute_force_projection_of_its_radiance() {
    // Radiance I/(2π(1 − cos α)) for t = ω·a ≥ cos α. The brute-force rule splits t at cos α
    // and is exact there for band 8 (piecewise constant × degree-8 polynomial, 5-point GL per
    // panel), so the only error is rounding: 1e-13 on coefficients of order 1.
    let a = axis();
    for alpha in [0.05f64, 0.4, 1.0, PI / 2.0, 2.5, 3.1] {
        let light = Light::<f64, 1>::cone(d64(a), alpha, [2.0]).unwrap();
        let [got] = light.project::<N>();
        let x = alpha.cos();
        let r = 2.0 / (2.0 * PI * (1.0 - x));
        let want = brute_project_zonal::<N>(a, &[x], 4, |t| if t >= x { r } else { 0.0 });
        assert!(
            max_diff(&got, &want) < 1e-13,
            "α={alpha}: {}",
            max_diff(&got, &want)
        );
        // Radiance form: constant R inside the cone.
        let [g2] = Light::<f64, 1>::cone_radiance_with::<Libm>(d64(a), alpha, [r])
            .unwrap()
            .project::<N>();
        assert!(max_diff(&g2, &want) < 1e-13 * r.max(1.0));
    }
}

#[test]
fn cone_degenerate_sizes_are_directional_and_constant() {
    let d = d64(axis());
    let [dir] = Light::<f64, 1>::directional(d, [1.5])
        .unwrap()
        .project::<N>();
    // The directional light is exactly I·Y_lm(d).
    assert!(max_diff(&dir, &(Sh::<f64, N>::basis(d) * 1.5)) < 1e-15);
    // α = 0 is the delta exactly; α → 0 converges to it like α² (λ_l = 1 − l(l+1)α²/8 + …):
    // at α = 1e-3 the difference at L = 8 is about 72·1e-6/8·|Y| ≈ 1e-5.
    let [c0] = Light::<f64, 1>::cone(d, 0.0, [1.5]).unwrap().project::<N>();
    assert!(max_diff(&c0, &dir) < 1e-15);
    let [c1] = Light::<f64, 1>::cone(d, 1e-3, [1.5])
        .unwrap()
        .project::<N>();
    let [c2] = Light::<f64, 1>::cone(d, 5e-4, [1.5])
        .unwrap()
        .project::<N>();
    let (e1, e2) = (max_diff(&c1, &dir), max_diff(&c2, &dir));
    assert!(e1 < 2e-5 && (e1 / e2 - 4.0).abs() < 0.05, "{e1} {e2}");
    // α = π: the constant I/4π, so only L_00 = I/√(4π).
    let [cp] = Light::<f64, 1>::cone(d, PI, [1.5]).unwrap().project::<N>();
    let mut want = Sh::<f64, N>::zero();
    want[0] = 1.5 / (4.0 * PI).sqrt();
    assert!(max_diff(&cp, &want) < 1e-15, "{}", max_diff(&cp, &want));
    // f32 tiny cone: still finite and equal to the directional light to f32 rounding.
    let d32 = d32(axis());
    let [t32] = Light::<f32, 1>::cone(d32, 1e-6, [1.0])
        .unwrap()
        .project::<N>();
    let [dir32] = Light::<f32, 1>::directional(d32, [1.0])
        .unwrap()
        .project::<N>();
    assert!(max_diff(&t32.cast(), &dir32.cast()) < 2e-6);
    assert_eq!(
        Light::<f64, 1>::cone(d, -0.1, [1.0]).unwrap_err(),
        Error::OutOfDomain
    );
    assert_eq!(
        Light::<f64, 1>::cone(d, 3.2, [1.0]).unwrap_err(),
        Error::OutOfDomain
    );
    assert_eq!(
        Light::<f64, 1>::cone(d, f64::NAN, [1.0]).unwrap_err(),
        Error::NonFinite
    );
    assert_eq!(
        Light::<f64, 1>::cone(d, 0.1, [f64::INFINITY]).unwrap_err(),
        Error::NonFinite
    );
}

#[test]
fn sphere_light_is_the_cone_it_subtends_and_degrades_gracefully() {
    let a = axis();
    let (dist, r, rad) = (3.0f64, 1.2f64, 0.7f64);
    let c = [a[0] * dist, a[1] * dist, a[2] * dist];
    let [got] = Light::<f64, 1>::sphere(c, r, [rad]).unwrap().project::<N>();
    let x = (1.0 - (r / dist).powi(2)).sqrt();
    let want = brute_project_zonal::<N>(a, &[x], 4, |t| if t >= x { rad } else { 0.0 });
    assert!(max_diff(&got, &want) < 1e-13);
    // Origin inside or on the sphere: radiance R from everywhere.
    for rr in [3.0, 5.0] {
        let [inside] = Light::<f64, 1>::sphere(c, rr, [rad])
            .unwrap()
            .project::<N>();
        let mut k = Sh::<f64, N>::zero();
        k[0] = rad * (4.0 * PI).sqrt();
        assert!(max_diff(&inside, &k) < 1e-15);
    }
    let [zero_c] = Light::<f64, 1>::sphere([0.0; 3], 1.0, [rad])
        .unwrap()
        .project::<N>();
    assert!((zero_c[0] - rad * (4.0 * PI).sqrt()).abs() < 1e-15);
    // Tiny and far: directional with intensity R·πr²/d² (relative error ~ (r/d)²).
    let tiny = 1e-7;
    let [t] = Light::<f64, 1>::sphere(c, tiny, [rad])
        .unwrap()
        .project::<N>();
    let dir = Sh::<f64, N>::basis(d64(a)) * (rad * PI * tiny * tiny / (dist * dist));
    assert!(max_diff(&t, &dir) < 1e-12 * dir[0].abs());
    let [none] = Light::<f64, 1>::sphere(c, 0.0, [rad])
        .unwrap()
        .project::<N>();
    assert_eq!(none.norm_squared(), 0.0);
    assert_eq!(
        Light::<f64, 1>::sphere(c, -1.0, [rad]).unwrap_err(),
        Error::OutOfDomain
    );
    assert_eq!(
        Light::<f64, 1>::sphere([f64::NAN, 0.0, 0.0], 1.0, [rad]).unwrap_err(),
        Error::NonFinite
    );
}

#[test]
fn hemisphere_ambient_phong_and_clamped_cosine_match_brute_force() {
    let a = axis();
    let [h] = Light::<f64, 1>::hemisphere(d64(a), [2.0], [0.5])
        .unwrap()
        .project::<N>();
    let want = brute_project_zonal::<N>(a, &[0.0], 4, |t| if t > 0.0 { 2.0 } else { 0.5 });
    assert!(max_diff(&h, &want) < 1e-13);
    let [amb] = Light::<f64, 1>::ambient([0.25]).unwrap().project::<N>();
    let want = brute_project_zonal::<N>(a, &[], 4, |_| 0.25);
    assert!(max_diff(&amb, &want) < 1e-14);
    // Phong (s+1)/(2π) max(t,0)^s: integer s is a polynomial on [0,1] (exact rule once the
    // panel degree fits: s + 8 ≤ 9 needs panels, so use 40 panels: error ≪ 1e-13); for
    // non-integer s the t^s kink at 0 limits the composite rule to ~1e-11 with 400 panels.
    for (s, panels, tol) in [
        (1.0f64, 40, 1e-13),
        (4.0, 40, 1e-13),
        (2.5, 400, 1e-10),
        (60.0, 400, 1e-11),
    ] {
        let [p] = Light::<f64, 1>::phong(d64(a), s, [1.0])
            .unwrap()
            .project::<N>();
        let want = brute_project_zonal::<N>(a, &[0.0], panels, |t| {
            if t > 0.0 {
                (s + 1.0) / (2.0 * PI) * t.powf(s)
            } else {
                0.0
            }
        });
        assert!(max_diff(&p, &want) < tol, "s={s}: {}", max_diff(&p, &want));
    }
    let [cc] = Light::<f64, 1>::clamped_cosine(d64(a), [3.0])
        .unwrap()
        .project::<N>();
    let want = brute_project_zonal::<N>(a, &[0.0], 40, |t| 3.0 * t.max(0.0));
    assert!(max_diff(&cc, &want) < 1e-13);
    // Phong s → ∞ tends to the directional light (λ_l = 1 − l(l+1)/(2s) + …).
    let [big] = Light::<f64, 1>::phong(d64(a), 1e6, [1.0])
        .unwrap()
        .project::<N>();
    assert!(max_diff(&big, &Sh::basis(d64(a))) < 1e-4);
    assert_eq!(
        Light::<f64, 1>::phong(d64(a), -1.0, [1.0]).unwrap_err(),
        Error::OutOfDomain
    );
}

/// Ramamoorthi & Hanrahan (2001), eq. 13, with the paper's six-digit constants.
fn rh_quadratic_form(l: &Sh<f64, 9>, n: [f64; 3]) -> f64 {
    let (c1, c2, c3, c4, c5) = (0.429043, 0.511664, 0.743125, 0.886227, 0.247708);
    let [x, y, z] = n;
    // Coefficient names L_lm: index l(l+1)+m.
    let (l00, l1m1, l10, l11) = (l[0], l[1], l[2], l[3]);
    let (l2m2, l2m1, l20, l21, l22) = (l[4], l[5], l[6], l[7], l[8]);
    c1 * l22 * (x * x - y * y) + c3 * l20 * z * z + c4 * l00 - c5 * l20
        + 2.0 * c1 * (l2m2 * x * y + l21 * x * z + l2m1 * y * z)
        + 2.0 * c2 * (l11 * x + l1m1 * y + l10 * z)
}

#[test]
fn irradiance_of_directional_light_matches_ramamoorthi_hanrahan() {
    let mut r = Lcg(5);
    for _ in 0..20 {
        let d = d64(r.dir());
        let [l] = Light::<f64, 1>::directional(d, [1.0])
            .unwrap()
            .project::<9>();
        let e = l.irradiance();
        for p in Fibonacci::<f64, Libm>::new(200) {
            let n = p.0;
            let ours = e.eval(n);
            let rh = rh_quadratic_form(&l, n.to_array());
            // The paper's constants are rounded to 6 digits (≤ 5e-7 each, relative ≤ 2e-6);
            // with |L_lm| ≤ 1.1 and |x|,|y|,|z| ≤ 1 the form's terms bound the difference
            // by ≈ 3e-6.
            assert!((ours - rh).abs() < 3e-6, "{ours} vs {rh}");
        }
    }
}

#[test]
fn l2_irradiance_error_of_a_directional_light() {
    // E(n) = max(n·d, 0) exactly; its L = 2 approximation is E_2(t) = Σ_{l≤2} Â_l (2l+1)/(4π)
    // P_l(t), t = n·d. Measure max and mean |E_2 − E| over the sphere (Fibonacci, 100 000
    // points), and the max over t on a fine 1-D grid as an independent check.
    let d = d64(axis());
    let [l] = Light::<f64, 1>::directional(d, [1.0])
        .unwrap()
        .project::<9>();
    let e = l.irradiance();
    let (mut max, mut sum, mut nn) = (0.0f64, 0.0f64, 0usize);
    for (n, _) in Fibonacci::<f64, Libm>::new(100_000) {
        let err = (e.eval(n) - n.dot(d).max(0.0)).abs();
        max = max.max(err);
        sum += err;
        nn += 1;
    }
    let mean = sum / nn as f64;
    let e2 = |t: f64| {
        PI / (4.0 * PI)
            + (2.0 * PI / 3.0) * 3.0 / (4.0 * PI) * t
            + (PI / 4.0) * 5.0 / (4.0 * PI) * legendre(2, t)
    };
    let max_1d = (0..=200_000)
        .map(|k| -1.0 + k as f64 / 100_000.0)
        .map(|t| (e2(t) - t.max(0.0)).abs())
        .fold(0.0, f64::max);
    println!(
        "L=2 irradiance error vs max(n·d,0): max {max:.5}, mean {mean:.5} (1-D max {max_1d:.5})"
    );
    // Area on the sphere is uniform in t (Archimedes), so the sphere mean is ½∫|E_2 − E| dt.
    let mean_1d = 0.5 * integrate(|t| (e2(t) - t.max(0.0)).abs(), -1.0, 1.0, 20_000);
    println!("1-D mean {mean_1d:.5}");
    // Fibonacci with 1e5 points: max and mean to ~1e-4 of the 1-D values.
    assert!(
        (max - max_1d).abs() < 1e-4 && (mean - mean_1d).abs() < 1e-4,
        "{max} {mean}"
    );
    // The worst case is the terminator n ⊥ d: E_2(0) = 1/4 − 5/32 = 3/32 exactly; at the poles
    // the error is 1/16 (E_2(±1) = 17/16, 1/16).
    assert!((e2(0.0) - 3.0 / 32.0).abs() < 1e-16 && (max_1d - 3.0 / 32.0).abs() < 1e-9);
    assert!((e2(1.0) - 17.0 / 16.0).abs() < 1e-15 && (e2(-1.0) - 1.0 / 16.0).abs() < 1e-15);
}

#[test]
fn light_set_sums_lights_channel_by_channel_and_respects_capacity() {
    let d = d64(axis());
    let mut set = LightSet::<f64, 3, 2>::new();
    let sun = Light::directional(d, [1.0, 0.9, 0.8]).unwrap();
    let sky = Light::hemisphere(Direction::Z, [0.2, 0.3, 0.5], [0.05, 0.04, 0.03]).unwrap();
    set.push(sun).unwrap();
    set.push(sky).unwrap();
    assert_eq!(set.push(sun), Err(Error::CapacityExceeded));
    assert_eq!(set.lights().len(), 2);
    let total = set.project::<N>();
    let (a, b) = (sun.project::<N>(), sky.project::<N>());
    for c in 0..3 {
        assert!(max_diff(&total[c], &(a[c] + b[c])) < 1e-15);
        // Channel c of an RGB light equals the scalar light with that channel's intensity.
        let [s] = Light::<f64, 1>::directional(d, [[1.0, 0.9, 0.8][c]])
            .unwrap()
            .project::<N>();
        assert!(max_diff(&a[c], &s) < 1e-16);
    }
    let e = set.irradiance::<9>();
    assert!(max_diff(&e[1], &set.project::<9>()[1].irradiance()) < 1e-15);
}
