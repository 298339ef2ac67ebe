//! Projection: accumulator, sample sets, exact quadrature, cube and lat-long maps, least squares.

mod common_proj;
use common_proj::*;

use shkernel::project::{
    equirect_row_solid_angle, project_points, texel_direction, texel_solid_angle, Accumulator,
    CubeLayout, CubeMap, EquirectMap, Face, Fibonacci, GaussLegendre, LeastSquares, Sample,
    Summation, UniformSphere,
};
use shkernel::{coeff_count, Direction, Error, Libm, Sh};

const FOUR_PI: f64 = 4.0 * std::f64::consts::PI;

#[test]
fn gauss_legendre_nodes_match_closed_forms() {
    // Textbook rules: n = 2: ±1/√3, weights 1; n = 3: 0, ±√(3/5), weights 8/9, 5/9; within
    // 2 ulp (the nodes are refined to the last bit, the weights come from a rounded P').
    let r2 = GaussLegendre::<f64, Libm>::new(1).unwrap();
    let (z, w) = r2.node(0).unwrap();
    assert!((z - 1.0 / 3f64.sqrt()).abs() < 2.3e-16 && (w - 1.0).abs() < 4.5e-16);
    let r3 = GaussLegendre::<f64, Libm>::new(2).unwrap();
    let (z0, w0) = r3.node(0).unwrap();
    let (z1, w1) = r3.node(1).unwrap();
    assert!((z0 - 0.6f64.sqrt()).abs() < 2.3e-16 && (w0 - 5.0 / 9.0).abs() < 4.5e-16);
    assert!(z1 == 0.0 && (w1 - 8.0 / 9.0).abs() < 2.3e-16);
    // Degree-l rule integrates z^k exactly on [−1, 1] for k ≤ 2l + 1: ∫ z^k = 2/(k+1), k even.
    // 4e-15: a sum of l + 1 positive terms of order 1, each a few ulp off.
    for l in [5usize, 16, 40, 64] {
        let r = GaussLegendre::<f64, Libm>::new(l).unwrap();
        for k in 0..=2 * l + 1 {
            let s: f64 = (0..=l)
                .map(|i| {
                    let (z, w) = r.node(i).unwrap();
                    w * z.powi(k as i32)
                })
                .sum();
            let exact = if k % 2 == 0 {
                2.0 / (k as f64 + 1.0)
            } else {
                0.0
            };
            assert!((s - exact).abs() < 4e-15, "l={l} k={k}: {s} vs {exact}");
        }
    }
    assert!(GaussLegendre::<f64, Libm>::new(10_000).is_err());
}

/// A random band-limited function of unit L2 norm (errors scale with ‖f‖).
fn unit_random<const N: usize>(seed: u64) -> Sh<f64, N> {
    let a = random_sh::<N>(seed);
    a * (1.0 / a.norm())
}

fn quadrature_error_f64<const N: usize>(seed: u64) -> f64 {
    let a = unit_random::<N>(seed);
    let rule = GaussLegendre::<f64, Libm>::new(Sh::<f64, N>::L).unwrap();
    let [b] = project_points::<f64, N, 1>(rule.points(), |d| [a.eval(d)], Summation::Compensated)
        .unwrap();
    max_diff(&a, &b)
}

fn quadrature_error_f32<const N: usize>(seed: u64) -> f64 {
    let a = unit_random::<N>(seed);
    let a32: Sh<f32, N> = a.cast();
    let rule = GaussLegendre::<f32, Libm>::new(Sh::<f32, N>::L).unwrap();
    let [b] = project_points::<f32, N, 1>(rule.points(), |d| [a32.eval(d)], Summation::Compensated)
        .unwrap();
    max_diff(&a32.cast(), &b.cast())
}

#[test]
fn exact_quadrature_reproduces_band_limited_vectors() {
    // Issue targets: f64 ≤ 1e-13, f32 ≤ 1e-6: max abs coefficient error for random functions
    // of unit L2 norm (coefficients uniform in [−1, 1], then normalised), 5 per band limit.
    // The f32 figure is dominated by the f32 evaluation of f and of Y_lm, not by the rule.
    let mut worst64 = [0.0f64; 5];
    let mut worst32 = [0.0f64; 5];
    for seed in 1..=5u64 {
        let e64 = [
            quadrature_error_f64::<{ coeff_count(1) }>(seed),
            quadrature_error_f64::<{ coeff_count(2) }>(seed),
            quadrature_error_f64::<{ coeff_count(4) }>(seed),
            quadrature_error_f64::<{ coeff_count(8) }>(seed),
            quadrature_error_f64::<{ coeff_count(16) }>(seed),
        ];
        let e32 = [
            quadrature_error_f32::<{ coeff_count(1) }>(seed),
            quadrature_error_f32::<{ coeff_count(2) }>(seed),
            quadrature_error_f32::<{ coeff_count(4) }>(seed),
            quadrature_error_f32::<{ coeff_count(8) }>(seed),
            quadrature_error_f32::<{ coeff_count(16) }>(seed),
        ];
        for k in 0..5 {
            worst64[k] = worst64[k].max(e64[k]);
            worst32[k] = worst32[k].max(e32[k]);
        }
    }
    println!(
        "quadrature max error L=1,2,4,8,16: f64 {} f32 {}",
        sci(&worst64),
        sci(&worst32)
    );
    assert!(worst64.iter().all(|&e| e <= 1e-13), "{worst64:?}");
    assert!(worst32.iter().all(|&e| e <= 1e-6), "{worst32:?}");
}

#[test]
fn quadrature_weights_sum_to_four_pi_and_rule_is_symmetric() {
    let rule = GaussLegendre::<f64, Libm>::new(12).unwrap();
    assert_eq!(rule.points().len(), 13 * 25);
    let s: f64 = rule.points().map(|(_, w)| w).sum();
    assert!((s - FOUR_PI).abs() < 1e-13, "{s}");
    for k in 0..13 {
        let (z, w) = rule.node(k).unwrap();
        let (zm, wm) = rule.node(12 - k).unwrap();
        assert_eq!((z, w), (-zm, wm));
    }
}

#[test]
fn f32_accumulation_of_ten_million_samples_does_not_drift() {
    // A constant f = 1 sampled 10⁷ times with weight 4π/10⁷: a_00 = Σ w Y_00 = √(4π) exactly
    // in real arithmetic whatever the directions, so any error is summation error.
    const N_SAMPLES: usize = 10_000_000;
    let w = (FOUR_PI / N_SAMPLES as f64) as f32;
    let exact = FOUR_PI.sqrt() * (w as f64 * N_SAMPLES as f64 / FOUR_PI);
    let mut comp = Accumulator::<f32, 4, 1>::new(Summation::Compensated);
    let mut plain = Accumulator::<f32, 4, 1>::new(Summation::Plain);
    for (d, _) in Fibonacci::<f32, Libm>::new(N_SAMPLES) {
        let y = Sh::<f32, 4>::basis(d);
        comp.add_basis_unchecked(&y, [1.0], w);
        plain.add_basis_unchecked(&y, [1.0], w);
    }
    let rel = |acc: &Accumulator<f32, 4, 1>| ((acc.finish()[0][0] as f64) - exact).abs() / exact;
    let (rc, rp) = (rel(&comp), rel(&plain));
    println!("f32 10^7 samples, a_00 relative error: compensated {rc:.2e}, plain {rp:.2e}");
    // Issue target 1e-5; compensated summation leaves only the f32 rounding of Y_00·w·1.
    assert!(rc <= 1e-5, "{rc}");
    assert!(
        rp > 10.0 * rc,
        "plain summation should drift visibly: {rp} vs {rc}"
    );
    assert_eq!(comp.count(), N_SAMPLES);
}

#[test]
fn accumulator_rejects_bad_samples_and_leaves_state_unchanged() {
    let d = Direction::<f64>::Z;
    let mut acc = Accumulator::<f64, 9, 3>::default();
    acc.add(d, [1.0, 2.0, 3.0], 0.5).unwrap();
    let before = acc.finish();
    assert_eq!(acc.add(d, [f64::NAN, 0.0, 0.0], 1.0), Err(Error::NonFinite));
    assert_eq!(acc.add(d, [1.0; 3], f64::INFINITY), Err(Error::NonFinite));
    assert_eq!(acc.add(d, [1.0; 3], -1.0), Err(Error::OutOfDomain));
    let good = Sample {
        dir: d,
        value: [1.0; 3],
        weight: 1.0,
    };
    let bad = Sample {
        dir: d,
        value: [1.0, f64::INFINITY, 1.0],
        weight: 1.0,
    };
    assert_eq!(acc.add_slice(&[good, good, bad]), Err(Error::NonFinite));
    assert_eq!(acc.count(), 1);
    assert!(acc.finish() == before);
    // Channels are independent scalar projections of the same directions.
    let y = Sh::<f64, 9>::basis(d);
    for (c, b) in before.iter().enumerate() {
        for i in 0..9 {
            assert!((b[i] - 0.5 * (c as f64 + 1.0) * y[i]).abs() < 1e-15);
        }
    }
    assert_eq!(
        Accumulator::<f64, 9, 1>::default().finish_normalized(),
        Err(Error::OutOfDomain)
    );
}

#[test]
fn accumulator_merge_equals_one_pass() {
    let f = random_sh::<16>(7);
    let mut all = Accumulator::<f64, 16, 1>::default();
    let (mut a, mut b) = (all, all);
    for (k, (d, w)) in Fibonacci::<f64, Libm>::new(1000).enumerate() {
        all.add(d, [f.eval(d)], w).unwrap();
        if k % 2 == 0 {
            a.add(d, [f.eval(d)], w).unwrap()
        } else {
            b.add(d, [f.eval(d)], w).unwrap()
        }
    }
    a.merge(&b);
    // 1e-14: the same terms summed in another order, compensated.
    assert!(max_diff(&a.finish()[0], &all.finish()[0]) < 1e-14);
    assert_eq!(a.count(), 1000);
}

/// RMS over seeds of the L2 coefficient error of projecting a fixed L = 3 function.
fn mc_error(n: usize, seeds: u64, f: &Sh<f64, 16>) -> f64 {
    let mut s = 0.0;
    for seed in 0..seeds {
        let pts = UniformSphere::<f64, Libm>::new(n, seed * 7919 + 1);
        let [b] = project_points::<f64, 16, 1>(pts, |d| [f.eval(d)], Summation::Plain).unwrap();
        s += (b - *f).norm_squared();
    }
    (s / seeds as f64).sqrt()
}

#[test]
fn monte_carlo_and_fibonacci_converge_at_their_rates() {
    let f = random_sh::<16>(3);
    let ns = [256usize, 1024, 4096, 16384];
    let mc: Vec<f64> = ns.iter().map(|&n| mc_error(n, 24, &f)).collect();
    let fib: Vec<f64> = ns
        .iter()
        .map(|&n| {
            let [b] = project_points::<f64, 16, 1>(
                Fibonacci::<f64, Libm>::new(n),
                |d| [f.eval(d)],
                Summation::Plain,
            )
            .unwrap();
            (b - f).norm()
        })
        .collect();
    let nf: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    let (smc, sfib) = (loglog_slope(&nf, &mc), loglog_slope(&nf, &fib));
    println!(
        "MC errors {} slope {smc:.3}; Fibonacci {} slope {sfib:.3}",
        sci(&mc),
        sci(&fib)
    );
    // Monte-Carlo: RMS error ∝ n^{-1/2}; averaged over 24 seeds the fitted slope has a
    // standard error of about 0.05, so ±0.12 is > 2σ.
    assert!((smc + 0.5).abs() < 0.12, "{smc}");
    // Spherical Fibonacci on a smooth function: at least n^{-0.9} (measured ≈ n^{-1}), and far
    // below Monte-Carlo at every n.
    assert!(sfib < -0.9, "{sfib}");
    assert!(fib.iter().zip(&mc).all(|(a, b)| a * 5.0 < *b));
    // Same seed, same samples: reproducible.
    assert_eq!(mc_error(256, 3, &f), mc_error(256, 3, &f));
}

#[test]
fn cubemap_texel_directions_follow_the_gl_spec_table() {
    // Every texel centre of a 5×5 cube, mapped back through the spec's lookup table, lands in
    // its own texel; D3D is the same table read in a frame with z mirrored.
    let n = 5;
    for (fi, &face) in Face::ALL.iter().enumerate() {
        for j in 0..n {
            for i in 0..n {
                let d: Direction<f64> =
                    texel_direction::<f64, Libm>(CubeLayout::OpenGl, face, i, j, n);
                let (f2, s, t) = gl_spec_lookup(d.to_array());
                assert_eq!(
                    (f2, (s * n as f64) as usize, (t * n as f64) as usize),
                    (fi, i, j)
                );
                let e: Direction<f64> =
                    texel_direction::<f64, Libm>(CubeLayout::Direct3D, face, i, j, n);
                assert_eq!(e.to_array(), [d.x(), d.y(), -d.z()]);
            }
        }
    }
}

#[test]
fn texel_solid_angles_are_exact_and_sum_to_four_pi() {
    // Against the inclusion–exclusion closed form in f64 for a coarse face, where it is
    // accurate (terms of order 1, result of order 1/n²: relative error ~ 1e-15·n²).
    let a = |x: f64, y: f64| (x * y).atan2((x * x + y * y + 1.0).sqrt());
    let n = 7;
    for j in 0..n {
        for i in 0..n {
            let e = |k: usize| 2.0 * k as f64 / n as f64 - 1.0;
            let exact =
                a(e(i + 1), e(j + 1)) - a(e(i), e(j + 1)) - a(e(i + 1), e(j)) + a(e(i), e(j));
            let w = texel_solid_angle::<f64, Libm>(i, j, n);
            assert!(
                (w - exact).abs() < 1e-14 * exact.max(1.0),
                "{i} {j}: {w} {exact}"
            );
        }
    }
    // Any face size n ≥ 1: a 1×1 face is one sixth of the sphere.
    assert!((texel_solid_angle::<f64, Libm>(0, 0, 1) - FOUR_PI / 6.0).abs() < 1e-15);
    // Issue targets at 512² per face: relative error of Σ Ω ≤ 1e-6 (f32), 1e-12 (f64). The
    // weights themselves are summed in f64 so the test measures the weights.
    let n = 512;
    let (mut s32, mut s64) = (0.0f64, 0.0f64);
    for j in 0..n {
        for i in 0..n {
            s32 += texel_solid_angle::<f32, Libm>(i, j, n) as f64;
            s64 += texel_solid_angle::<f64, Libm>(i, j, n);
        }
    }
    let (r32, r64) = (
        (6.0 * s32 - FOUR_PI).abs() / FOUR_PI,
        (6.0 * s64 - FOUR_PI).abs() / FOUR_PI,
    );
    println!("cube 512²: Σ texel solid angle relative error f32 {r32:.2e}, f64 {r64:.2e}");
    assert!(r32 <= 1e-6 && r64 <= 1e-12, "{r32} {r64}");
}

/// Fill a cube map from f at texel centres found by the spec table (test-side), project.
fn cube_error(n: usize, f: &Sh<f64, 25>) -> f64 {
    let mut faces: Vec<Vec<[f64; 1]>> = vec![vec![[0.0]; n * n]; 6];
    for (fi, face) in faces.iter_mut().enumerate() {
        for j in 0..n {
            for i in 0..n {
                let (u, v) = (
                    (2 * i + 1) as f64 / n as f64 - 1.0,
                    (2 * j + 1) as f64 / n as f64 - 1.0,
                );
                let p = match fi {
                    0 => [1.0, -v, -u],
                    1 => [-1.0, -v, u],
                    2 => [u, 1.0, v],
                    3 => [u, -1.0, -v],
                    4 => [u, -v, 1.0],
                    _ => [-u, -v, -1.0],
                };
                face[i + j * n] = [f.eval(d64(p))];
            }
        }
    }
    let refs: [&[[f64; 1]]; 6] = core::array::from_fn(|k| &faces[k][..]);
    let cube = CubeMap::new(refs, CubeLayout::OpenGl).unwrap();
    let [b] = cube.project::<25>().unwrap();
    (b - *f).norm()
}

#[test]
fn cubemap_projection_recovers_band_limited_function() {
    let f = random_sh::<25>(11);
    let ns = [8usize, 16, 32, 64, 128];
    let errs: Vec<f64> = ns.iter().map(|&n| cube_error(n, &f)).collect();
    // Midpoint rule per texel: O(n^-2).
    assert_second_order("cube map L=4 recovery error, n = 8..128", &ns, &errs);
}

/// Errors measured at sizes doubling each step must fall at least 3× per doubling (second
/// order gives 4×) and fit a log-log slope below −1.9.
fn assert_second_order(what: &str, sizes: &[usize], errs: &[f64]) {
    let slope = loglog_slope(&sizes.iter().map(|&n| n as f64).collect::<Vec<_>>(), errs);
    println!("{what}: {}, rate n^{slope:.2}", sci(errs));
    for w in errs.windows(2) {
        assert!(w[1] * 3.0 < w[0], "{what}: {errs:?}");
    }
    assert!(slope < -1.9, "{what}: {slope}");
}

#[test]
fn f32_cubemap_of_a_constant_projects_to_the_constant() {
    // 512² per face in f32: a_00 of f = 1 is √(4π) (weights exact to ~1e-7 each, compensated
    // summation), higher coefficients vanish by symmetry up to rounding.
    let n = 512;
    let face = vec![[1.0f32]; n * n];
    let cube = CubeMap::new([&face[..]; 6], CubeLayout::OpenGl).unwrap();
    let [a] = cube.project::<4>().unwrap();
    let rel = (a[0] as f64 - FOUR_PI.sqrt()).abs() / FOUR_PI.sqrt();
    println!("f32 512² constant cube: a_00 relative error {rel:.2e}");
    assert!(rel < 1e-6, "{rel}");
    assert!(a[1].abs() < 1e-6 && a[2].abs() < 1e-6 && a[3].abs() < 1e-6);
}

#[test]
fn cubemap_and_equirect_reject_bad_input() {
    let ok = vec![[1.0f32; 3]; 16];
    let small = vec![[1.0f32; 3]; 9];
    let odd = [[1.0f32; 3]; 15];
    let empty: Vec<[f32; 3]> = vec![];
    let l = CubeLayout::OpenGl;
    assert_eq!(
        CubeMap::new([&ok[..], &ok, &ok, &ok, &ok, &small], l).unwrap_err(),
        Error::SizeMismatch
    );
    assert_eq!(
        CubeMap::new([&odd[..]; 6], l).unwrap_err(),
        Error::SizeMismatch
    );
    assert_eq!(
        CubeMap::new([&empty[..]; 6], l).unwrap_err(),
        Error::OutOfDomain
    );
    let mut nan = ok.clone();
    nan[7][1] = f32::NAN;
    let c = CubeMap::new([&ok[..], &ok, &ok, &nan, &ok, &ok], l).unwrap();
    assert_eq!(c.project::<9>().unwrap_err(), Error::NonFinite);
    assert_eq!(
        CubeMap::<f32, 3>::project_with::<Libm, 9>(0, l, Summation::Plain, |_, _, _| [0.0; 3])
            .unwrap_err(),
        Error::OutOfDomain
    );
    assert_eq!(
        EquirectMap::new(&ok, 4, 3).unwrap_err(),
        Error::SizeMismatch
    );
    assert_eq!(
        EquirectMap::new(&empty, 0, 4).unwrap_err(),
        Error::OutOfDomain
    );
    assert_eq!(
        EquirectMap::new(&nan, 8, 2)
            .unwrap()
            .project::<4>()
            .unwrap_err(),
        Error::NonFinite
    );
}

fn equirect_error(w: usize, h: usize, f: &Sh<f64, 25>) -> f64 {
    let mut tex = vec![[0.0f64]; w * h];
    for j in 0..h {
        let th = std::f64::consts::PI * (j as f64 + 0.5) / h as f64;
        for i in 0..w {
            let ph = 2.0 * std::f64::consts::PI * (i as f64 + 0.5) / w as f64;
            tex[i + j * w] = [f.eval(d64([th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()]))];
        }
    }
    let [b] = EquirectMap::new(&tex, w, h)
        .unwrap()
        .project::<25>()
        .unwrap();
    (b - *f).norm()
}

#[test]
fn equirect_weights_are_exact_and_projection_converges() {
    for (w, h) in [(4usize, 2usize), (1024, 512)] {
        let s: f64 = (0..h)
            .map(|j| w as f64 * equirect_row_solid_angle::<f64, Libm>(j, w, h))
            .sum();
        assert!((s - FOUR_PI).abs() < 1e-13, "{s}");
        // Row weight against (2π/W)(cos θ_j − cos θ_{j+1}) computed directly.
        let j = h / 3;
        let t = |k: usize| std::f64::consts::PI * k as f64 / h as f64;
        let direct = 2.0 * std::f64::consts::PI / w as f64 * (t(j).cos() - t(j + 1).cos());
        assert!((equirect_row_solid_angle::<f64, Libm>(j, w, h) - direct).abs() < 1e-15);
    }
    let f = random_sh::<25>(5);
    let hs = [8usize, 16, 32, 64, 128];
    let errs: Vec<f64> = hs.iter().map(|&h| equirect_error(2 * h, h, &f)).collect();
    // Azimuth is exact (uniform φ) once W > 2L; θ uses the midpoint rule per row: O(H^-2).
    assert_second_order(
        "equirect L=4 recovery error, H = 8..128, W = 2H",
        &hs,
        &errs,
    );
}

#[test]
fn least_squares_recovers_band_limited_data_and_rejects_bad_systems() {
    const N: usize = 16;
    let f = random_sh::<N>(9);
    let mut ls = LeastSquares::<f64, N, 2, 64>::new();
    let mut r = Lcg(77);
    for _ in 0..40 {
        let d = d64(r.dir());
        ls.push(Sample {
            dir: d,
            value: [f.eval(d), 2.0 * f.eval(d)],
            weight: 0.5 + r.unit(),
        })
        .unwrap();
    }
    let [a, b] = ls.solve().unwrap();
    // Random points in general position: κ(YᵀWY) ~ 1e2, so the error stays near 1e-14.
    assert!(
        max_diff(&a, &f) < 1e-12 && max_diff(&b, &(f * 2.0)) < 1e-12,
        "{}",
        max_diff(&a, &f)
    );
    assert!(ls.residual_rms::<Libm>(&[a, b])[0] < 1e-12);

    // More samples than capacity: nothing added.
    let extra = [Sample {
        dir: Direction::Z,
        value: [0.0; 2],
        weight: 1.0,
    }; 30];
    assert_eq!(ls.push_slice(&extra), Err(Error::CapacityExceeded));
    assert_eq!(ls.samples().len(), 40);
    let nan = Sample {
        dir: Direction::Z,
        value: [f64::NAN, 0.0],
        weight: 1.0,
    };
    assert_eq!(ls.push(nan), Err(Error::NonFinite));
    assert_eq!(ls.samples().len(), 40);

    // Too few samples, and many samples that cannot separate the bands: all on one circle
    // z = 0 (Y_10 ≡ 0 there), then all at one point.
    let mut few = LeastSquares::<f64, N, 1, 64>::new();
    for _ in 0..10 {
        few.push(Sample {
            dir: d64(r.dir()),
            value: [1.0],
            weight: 1.0,
        })
        .unwrap();
    }
    assert_eq!(few.solve().unwrap_err(), Error::Underdetermined);
    let mut ring = LeastSquares::<f64, N, 1, 64>::new();
    for k in 0..50 {
        let p = k as f64 * 0.37;
        ring.push(Sample {
            dir: d64([p.cos(), p.sin(), 0.0]),
            value: [1.0],
            weight: 1.0,
        })
        .unwrap();
    }
    assert_eq!(ring.solve().unwrap_err(), Error::Underdetermined);
    // A ridge makes it solvable and keeps the data's constant.
    let [g] = ring.solve_regularized(1e-6).unwrap();
    assert!((g.eval(d64([1.0, 0.0, 0.0])) - 1.0).abs() < 1e-3);
    assert_eq!(
        ring.solve_regularized(-1.0).unwrap_err(),
        Error::OutOfDomain
    );
}

#[test]
fn least_squares_in_f32_recovers_a_band_2_function() {
    // 30 random samples of a band-2 function, f32 end to end: the normal matrix has κ ~ 10,
    // so the error is ~ κ·ε·|f| ≈ 1e-6; 1e-5 leaves a margin for unlucky sample sets.
    let f = random_sh::<9>(21);
    let f32s: Sh<f32, 9> = f.cast();
    let mut ls = LeastSquares::<f32, 9, 1, 32>::new();
    let mut r = Lcg(5);
    for _ in 0..30 {
        let d = d32(r.dir());
        ls.push(Sample {
            dir: d,
            value: [f32s.eval(d)],
            weight: 1.0,
        })
        .unwrap();
    }
    let [a] = ls.solve().unwrap();
    assert!(
        max_diff(&a.cast(), &f32s.cast()) < 1e-5,
        "{}",
        max_diff(&a.cast(), &f32s.cast())
    );
}

/// The compile-time modes are the runtime modes with the choice made by the type: bit-identical
/// sums over 1 000 samples (several compensated blocks of 256), three channels.
#[test]
fn compile_time_summation_modes_match_the_runtime_ones() {
    use shkernel::project::{CompensatedSum, PlainSum};
    const N: usize = 16;
    fn run<S: shkernel::project::SumMode>(mode: S) -> ([Sh<f32, N>; 3], f32, Summation) {
        let mut acc = Accumulator::<f32, N, 3, S>::new(mode);
        for (k, (d, w)) in Fibonacci::<f32, Libm>::new(1000).enumerate() {
            let v = k as f32 * 0.01;
            acc.add(d, [1.0, v, -v * v], w).unwrap();
        }
        (acc.finish(), acc.weight_sum(), acc.summation())
    }
    let bits = |r: &([Sh<f32, N>; 3], f32, Summation)| {
        let c: Vec<u32> =
            r.0.iter()
                .flat_map(|s| s.as_array().map(f32::to_bits))
                .collect();
        (c, r.1.to_bits(), r.2)
    };
    assert_eq!(bits(&run(PlainSum)), bits(&run(Summation::Plain)));
    assert_eq!(
        bits(&run(CompensatedSum)),
        bits(&run(Summation::Compensated))
    );
    assert_eq!(run(PlainSum).2, Summation::Plain);
    assert_ne!(bits(&run(PlainSum)).0, bits(&run(CompensatedSum)).0);
}
