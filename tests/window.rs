//! Windows, the smallest non-negative window, and the band advisor against brute force.

mod common_proj;
use common_proj::*;

use shkernel::advisor::{
    band_for_clamped_cosine, band_for_cone, band_for_cone_cos, band_for_phong,
};
use shkernel::light::Light;
use shkernel::project::Fibonacci;
use shkernel::window::{smallest_nonnegative_window, Window, WindowKind};
use shkernel::{Error, Libm, Sh};

use std::f64::consts::PI;

#[test]
fn window_weights_follow_their_formulas() {
    let h = Window::<f64>::new(WindowKind::Hanning, 5.0).unwrap();
    let s = Window::<f64>::new(WindowKind::Lanczos, 5.0).unwrap();
    let g = Window::<f64>::new(WindowKind::Gaussian, 0.01).unwrap();
    let q = Window::<f64>::new(WindowKind::Quadratic, 0.001).unwrap();
    for l in 0..9usize {
        let lf = l as f64;
        let hw = if lf < 5.0 {
            0.5 * (1.0 + (PI * lf / 5.0).cos())
        } else {
            0.0
        };
        let sw = if l == 0 {
            1.0
        } else if lf < 5.0 {
            (PI * lf / 5.0).sin() / (PI * lf / 5.0)
        } else {
            0.0
        };
        // 1e-15: one libm call and a few operations.
        assert!((h.weight_with::<Libm>(l) - hw).abs() < 1e-15);
        assert!((s.weight_with::<Libm>(l) - sw).abs() < 1e-15);
        assert!((g.weight_with::<Libm>(l) - (-0.01 * lf * (lf + 1.0)).exp()).abs() < 1e-15);
        assert!(
            (q.weight_with::<Libm>(l) - 1.0 / (1.0 + 0.001 * (lf * (lf + 1.0)).powi(2))).abs()
                < 1e-15
        );
    }
    // Identity windows and validation.
    let id = Window::<f64>::new(WindowKind::Lanczos, f64::INFINITY).unwrap();
    assert!((0..20).all(|l| id.weight_with::<Libm>(l) == 1.0));
    assert_eq!(
        Window::<f64>::new(WindowKind::Hanning, 0.0).unwrap_err(),
        Error::OutOfDomain
    );
    assert_eq!(
        Window::<f64>::new(WindowKind::Gaussian, -1.0).unwrap_err(),
        Error::OutOfDomain
    );
    assert_eq!(
        Window::<f64>::new(WindowKind::Quadratic, f64::NAN).unwrap_err(),
        Error::NonFinite
    );
    let mut f = random_sh::<16>(1);
    let before = f;
    g.apply(&mut f);
    assert_eq!(f[0], before[0]);
    assert!((f[5] - before[5] * (-0.06f64).exp()).abs() < 1e-15);
}

fn min_on(f: &Sh<f64, 81>, n: usize) -> f64 {
    Fibonacci::<f64, Libm>::new(n)
        .map(|(d, _)| f.eval(d))
        .fold(f64::MAX, f64::min)
}

#[test]
fn smallest_window_makes_a_ringing_light_non_negative_and_is_minimal() {
    // A directional light at L = 8 rings to about −10 % of its peak; find the weakest window
    // of each kind that clears the ringing on 4096 points.
    let [f] = Light::<f64, 1>::directional(d64([0.2, 0.3, 0.93]), [1.0])
        .unwrap()
        .project::<81>();
    assert!(min_on(&f, 4096) < -0.05);
    for kind in [
        WindowKind::Hanning,
        WindowKind::Lanczos,
        WindowKind::Gaussian,
        WindowKind::Quadratic,
    ] {
        let w = smallest_nonnegative_window(&f, kind, 4096).unwrap();
        let mut g = f;
        w.apply(&mut g);
        assert!(min_on(&g, 4096) >= 0.0, "{kind:?}");
        // Minimal: 1 % weaker fails the check.
        let weaker = match kind {
            WindowKind::Hanning | WindowKind::Lanczos => w.param() * 1.01,
            _ => w.param() * 0.99,
        };
        let mut h = f;
        Window::new(kind, weaker).unwrap().apply(&mut h);
        assert!(min_on(&h, 4096) < 0.0, "{kind:?} not minimal");
        // On an independent, denser set the windowed light is non-negative up to what 4096
        // points can miss (the minimum of a band-8 function between samples): 1e-3 of peak.
        let mut r = Lcg(2);
        let dense = (0..50_000)
            .map(|_| g.eval(d64(r.dir())))
            .fold(f64::MAX, f64::min);
        println!(
            "{kind:?}: param {:.4}, dense min {dense:.2e}, peak {:.3}",
            w.param(),
            g.eval(d64([0.2, 0.3, 0.93]))
        );
        assert!(dense > -1e-3, "{kind:?}: {dense}");
    }
    // Already non-negative: identity. No solution when a_00 ≤ 0 and f < 0 somewhere.
    let [amb] = Light::<f64, 1>::ambient([1.0]).unwrap().project::<81>();
    let w = smallest_nonnegative_window(&amb, WindowKind::Gaussian, 256).unwrap();
    assert_eq!(w.param(), 0.0);
    let neg = f * -1.0;
    assert_eq!(
        smallest_nonnegative_window(&neg, WindowKind::Hanning, 256).unwrap_err(),
        Error::NoSolution
    );
    let mut bad = f;
    bad[3] = f64::NAN;
    assert_eq!(
        smallest_nonnegative_window(&bad, WindowKind::Hanning, 256).unwrap_err(),
        Error::NonFinite
    );
    assert_eq!(
        smallest_nonnegative_window(&f, WindowKind::Hanning, 0).unwrap_err(),
        Error::OutOfDomain
    );
}

/// The smallest L with relative truncation error ≤ tol, from eigenvalues computed by the
/// test-side integrator and the energy 4π∫k² computed numerically too; also returns the error
/// at that L to detect ties with tol.
fn brute_band(k: impl Fn(f64) -> f64, breaks: &[f64], tol: f64) -> (Option<usize>, f64) {
    let mut edges = vec![-1.0];
    edges.extend_from_slice(breaks);
    edges.push(1.0);
    let int = |g: &dyn Fn(f64) -> f64| {
        edges
            .windows(2)
            .map(|w| integrate(g, w[0], w[1], 400))
            .sum::<f64>()
    };
    let total = 4.0 * PI * 2.0 * PI * int(&|t| k(t) * k(t));
    let mut kept = 0.0;
    for l in 0..=64usize {
        let lam = 2.0 * PI * int(&|t| k(t) * legendre(l, t));
        kept += (2 * l + 1) as f64 * lam * lam;
        let rel = ((total - kept).max(0.0) / total).sqrt();
        if rel <= tol {
            return (Some(l), rel);
        }
    }
    (None, 0.0)
}

#[test]
fn band_advisor_agrees_with_brute_force_truncation_errors() {
    const AT_COMPILE_TIME: Option<usize> = band_for_phong(16.0, 0.05);
    assert!(AT_COMPILE_TIME.is_some());
    for tol in [0.2, 0.1, 0.05, 0.02] {
        let (want, _) = brute_band(|t| t.max(0.0), &[0.0], tol);
        assert_eq!(
            band_for_clamped_cosine(tol),
            want,
            "clamped cosine tol={tol}"
        );
        for s in [2.0f64, 8.0, 32.0] {
            let (want, _) = brute_band(
                |t| {
                    if t > 0.0 {
                        (s + 1.0) / (2.0 * PI) * t.powf(s)
                    } else {
                        0.0
                    }
                },
                &[0.0],
                tol,
            );
            assert_eq!(band_for_phong(s, tol), want, "phong s={s} tol={tol}");
        }
        for deg in [90.0f64, 60.0] {
            let x = (deg * PI / 180.0).cos();
            let r = 1.0 / (2.0 * PI * (1.0 - x));
            let (want, _) = brute_band(|t| if t >= x { r } else { 0.0 }, &[x], tol);
            assert_eq!(band_for_cone(deg, tol), want, "cone {deg}° tol={tol}");
            assert_eq!(band_for_cone_cos(x, tol), want);
        }
    }
    // Documented anchors: the 9-coefficient irradiance (L = 2) holds the clamped cosine to
    // 8.84 % relative L2 error (127/128 of its energy).
    let (_, rel) = brute_band(|t| t.max(0.0), &[0.0], 0.1);
    assert!((rel - (1.0f64 / 128.0).sqrt()).abs() < 1e-4, "{rel}");
    assert_eq!(band_for_clamped_cosine(0.0885), Some(2));
    // Â_3 = 0, so band 3 adds nothing: just below 8.84 % the answer jumps to 4.
    assert_eq!(band_for_clamped_cosine(0.0883), Some(4));
    assert_eq!(band_for_clamped_cosine(0.0), None);
    assert_eq!(band_for_phong(-1.0, 0.1), None);
    assert_eq!(band_for_cone(0.0, 0.1), None);
    assert_eq!(band_for_cone(10.0, 0.2), None);
}
