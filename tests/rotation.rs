//! Rotation: every method (sampling, Ivanic–Ruedenberg, ZXZXZ) against evaluation at the inverse-rotated direction and against the
//! quadrature reference `D_l[n][m] = ∫ Y_ln(ω) Y_lm(Rᵀω) dω`; group properties; the Z and
//! zonal fast paths; typed errors for bad input.

mod common_rot;

use common_rot::*;
use shkernel::rotation::block_len;
use shkernel::{Direction, Error, Libm, Rotation, Sh, ShRotation, Zonal};

fn rotation(q: [f64; 4]) -> Rotation<f64> {
    Rotation::from_matrix(quat_matrix(q)).expect("a rotation")
}

fn max_abs(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[derive(Clone, Copy, Debug)]
enum Method {
    Default,
    Sampling,
    Ivanic,
    Zxzxz,
}

const METHODS: [Method; 3] = [Method::Sampling, Method::Ivanic, Method::Zxzxz];

fn rotate<const N: usize>(r: &Rotation<f64>, f: &Sh<f64, N>, m: Method) -> Sh<f64, N> {
    match m {
        Method::Default => r.rotate(f),
        Method::Sampling => r.rotate_sampling(core::array::from_ref(f))[0],
        Method::Ivanic => r.rotate_ivanic(core::array::from_ref(f))[0],
        Method::Zxzxz => r.rotate_zxzxz(core::array::from_ref(f))[0],
    }
}

/// max over rotations and directions of |g(ω) − f(Rᵀω)| / ‖a‖, f64.
fn eval_error_f64<const N: usize>(m: Method, rotations: usize, seed: u64) -> f64 {
    let mut rng = Rng::new(seed);
    let mut worst: f64 = 0.0;
    for _ in 0..rotations {
        let rm = quat_matrix(rng.quaternion());
        let r = Rotation::from_matrix(rm).unwrap();
        let f = random_sh::<N>(&mut rng);
        let g = rotate(&r, &f, m);
        for _ in 0..8 {
            let w = rng.direction();
            let e = (g.eval(dir(w)) - f.eval(dir(mul_t(&rm, w)))).abs();
            worst = worst.max(e / f.norm());
        }
    }
    worst
}

#[test]
fn rotate_then_evaluate_f64_both_methods() {
    // Bound from the issue: 1e-13·‖a‖. Pointwise errors are the coefficient error times
    // ‖Y(ω)‖ = (L+1)/√(4π) ≤ 3.7 here, plus the evaluation's own ≤ 2e-15 rounding.
    macro_rules! check {
        ($($l:literal),*) => {$(
            for m in [Method::Default, Method::Sampling, Method::Ivanic, Method::Zxzxz] {
                let e = eval_error_f64::<{ n($l) }>(m, 40, $l);
                println!("f64 L={} {:?}: {e:.2e}", $l, m);
                assert!(e <= 1e-13, "L={} {:?}: {e:e}", $l, m);
            }
        )*};
    }
    check!(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12);
}

#[test]
fn rotate_then_evaluate_f32() {
    // Bound from the issue: 1e-6·‖a‖ for L ≤ 8. The reference is the exact (f64) rotation of the
    // same f32 coefficients by the f64 matrix whose rounding gave the f32 rotation; the
    // error budget is the matrix rounding (≈ l·ε₃₂ per band) plus κ₂·ε₃₂ from the solve.
    fn run<const N: usize>(seed: u64) -> f64 {
        let mut rng = Rng::new(seed);
        let mut worst: f64 = 0.0;
        let mut per_method = [0.0f64; 4];
        for _ in 0..60 {
            let rm = quat_matrix(rng.quaternion());
            let r32 = Rotation::<f32>::from_matrix(rm.map(|row| row.map(|v| v as f32))).unwrap();
            let f32v = Sh::<f32, N>::from_array(core::array::from_fn(|_| rng.uniform() as f32));
            let f = f32v.cast::<f64>();
            for (k, g32) in [
                r32.rotate(&f32v),
                r32.rotate_ivanic(&[f32v])[0],
                r32.rotate_sampling(&[f32v])[0],
                r32.rotate_zxzxz(&[f32v])[0],
            ]
            .into_iter()
            .enumerate()
            {
                let g = g32.cast::<f64>();
                for _ in 0..6 {
                    let w = rng.direction();
                    let e = (g.eval(dir(w)) - f.eval(dir(mul_t(&rm, w)))).abs();
                    worst = worst.max(e / f.norm());
                    per_method[k] = per_method[k].max(e / f.norm());
                }
            }
        }
        println!(
            "f32 L={}: default / ivanic / sampling / zxzxz {:?}",
            Sh::<f32, N>::L,
            per_method.map(|e| format!("{e:.2e}"))
        );
        worst
    }
    let errs = [
        run::<{ n(1) }>(1),
        run::<{ n(2) }>(2),
        run::<{ n(4) }>(4),
        run::<{ n(6) }>(6),
        run::<{ n(8) }>(8),
    ];
    println!(
        "f32 L = 1, 2, 4, 6, 8: {:?}",
        errs.map(|e| format!("{e:.2e}"))
    );
    for (e, l) in errs.iter().zip([1, 2, 4, 6, 8]) {
        assert!(*e <= 1e-6, "L={l}: {e:e} ({errs:?})");
    }
}

/// `q₁ q₂` for quaternions `[w, x, y, z]`.
fn qmul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    let [w1, x1, y1, z1] = a;
    let [w2, x2, y2, z2] = b;
    [
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    ]
}

#[test]
fn f32_zxzxz_at_every_band_limit_and_near_the_poles() {
    // Every f32 band limit of the ZXZXZ default (`L = 3…7` take the x86-64 register kernel,
    // `L = 2` by name), against the f64 sampling method with the unrounded matrix, on random
    // rotations and on `R_z(φ₁) R_x(β) R_z(φ₂)` with `β` next to 0 and π: `β = 1e-3, 1e-6` and
    // their complements put a half-angle norm below 1 (the rescaled branch), `β = 1e-12`
    // below 2^-60 (the replaced one), `β = 0` and `π` are exact. Coefficient error relative to
    // `‖a‖`, bound `4(L+1)·ε₃₂`: matrix rounding moves `D_l` by about `l·ε`, the powers
    // `e^{imθ}` carry up to `m` roundings and each of the five orthogonal stages about one
    // (L2 norm of the error; the worst seen over 2 000 random rotations is 1.6e-6 at `L = 7`,
    // half the bound).
    fn run<const N: usize>(seed: u64) -> f64 {
        let lmax = Sh::<f32, N>::L;
        let mut rng = Rng::new(seed);
        let mut qs: Vec<[f64; 4]> = (0..40).map(|_| rng.quaternion()).collect();
        let pi = std::f64::consts::PI;
        for beta in [0.0, 1e-12, 1e-6, 1e-3, pi - 1e-3, pi - 1e-6, pi - 1e-12, pi] {
            let (p1, p2) = (rng.uniform() * 6.0, rng.uniform() * 6.0);
            let z = |t: f64| [(t / 2.0).cos(), 0.0, 0.0, (t / 2.0).sin()];
            let x = [(beta / 2.0).cos(), (beta / 2.0).sin(), 0.0, 0.0];
            qs.push(qmul(qmul(z(p1), x), z(p2)));
        }
        let mut worst: f64 = 0.0;
        // Three coefficient scales per rotation: intermediates must neither overflow for huge
        // coefficients nor lose bits to underflow for tiny ones (`2^±100`, well inside f32's
        // range; the carried `ρ` stays in `[√3, 8]`).
        let scales = [1.0, 2f32.powi(100), 2f32.powi(-100)];
        for (q, scale) in qs.iter().flat_map(|&q| scales.map(|s| (q, s))) {
            let rm = quat_matrix(q);
            let r32 = Rotation::<f32>::from_matrix(rm.map(|row| row.map(|v| v as f32))).unwrap();
            let f32v = Sh::<f32, N>::from_array(core::array::from_fn(|_| {
                (rng.uniform() as f32 - 0.5) * scale
            }));
            let f = f32v.cast::<f64>();
            let reference = rotation(q).rotate_sampling(&[f])[0];
            for g32 in [r32.rotate(&f32v), r32.rotate_zxzxz(&[f32v])[0]] {
                let g = g32.cast::<f64>();
                let d2: f64 = g
                    .coeffs
                    .iter()
                    .zip(&reference.coeffs)
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum();
                let e = d2.sqrt() / f.norm();
                assert!(e.is_finite());
                worst = worst.max(e);
            }
        }
        let bound = 4.0 * (lmax + 1) as f64 * f32::EPSILON as f64;
        assert!(worst <= bound, "L={lmax}: {worst:e} > {bound:e}");
        worst
    }
    let errs = [
        run::<{ n(2) }>(12),
        run::<{ n(3) }>(13),
        run::<{ n(4) }>(14),
        run::<{ n(5) }>(15),
        run::<{ n(6) }>(16),
        run::<{ n(7) }>(17),
    ];
    println!("f32 ZXZXZ L = 2…7: {:?}", errs.map(|e| format!("{e:.2e}")));
}

fn check_against_reference<const N: usize, const K: usize>(r: &Rotation<f64>, tol: f64) {
    let reference = reference_blocks::<N>(&r.matrix3());
    let s: ShRotation<f64, N, K> = r.matrix_sampling();
    let i: ShRotation<f64, N, K> = r.matrix_ivanic();
    let z: ShRotation<f64, N, K> = r.matrix_zxzxz();
    for (l, d) in reference.iter().enumerate() {
        let es = max_abs(s.band(l).unwrap(), d);
        let ei = max_abs(i.band(l).unwrap(), d);
        let ez = max_abs(z.band(l).unwrap(), d);
        assert!(
            es <= tol && ei <= tol && ez <= tol,
            "l={l}: sampling {es:e}, IR {ei:e}, ZXZXZ {ez:e}"
        );
    }
    // The one-vector paths (not the matrices: sampling's band 2 is its own kernel there) of
    // ZXZXZ and sampling against the reference blocks: a random f, ‖f‖ ≤ √N, tol·‖f‖.
    let mut rng = Rng::new(N as u64);
    let f = random_sh::<N>(&mut rng);
    for (name, g) in [
        ("ZXZXZ", r.rotate_zxzxz(&[f])[0]),
        ("sampling", r.rotate_sampling(&[f])[0]),
    ] {
        for (l, d) in reference.iter().enumerate() {
            let (o, w) = (l * l, 2 * l + 1);
            for a in 0..w {
                let want: f64 = (0..w).map(|b| d[a * w + b] * f[o + b]).sum();
                assert!(
                    (g[o + a] - want).abs() <= tol * f.norm(),
                    "l={l} {name} vector: {:e}",
                    (g[o + a] - want).abs()
                );
            }
        }
    }
}

#[test]
fn both_methods_match_quadrature_reference() {
    // Quadrature with ≤ 13·26 nodes of products of O(1) values: rounding ≤ 1e-15 per entry;
    // the methods' own error is κ·ε-sized. 2e-14 leaves a factor ~10 of margin.
    let mut rng = Rng::new(99);
    for _ in 0..6 {
        let r = rotation(rng.quaternion());
        check_against_reference::<{ n(4) }, { block_len(4) }>(&r, 2e-14);
        check_against_reference::<{ n(12) }, { block_len(12) }>(&r, 2e-14);
    }
    // Sampling's stored tables go to band 16; check its top bands too.
    let r = rotation(rng.quaternion());
    check_against_reference::<{ n(16) }, { block_len(16) }>(&r, 3e-14);
}

#[test]
fn special_rotations_match_reference() {
    // 180° turns (about axes and a diagonal) and turns within 1e-7 rad of the identity.
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let quats = [
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, s, s, 0.0],
        [(1.0f64 - 2.5e-15).sqrt(), 5e-8, 0.0, 0.0],
        [(1.0f64 - 1e-15).sqrt(), 1e-8, -2e-8, 2e-8],
    ];
    for q in quats {
        let r = Rotation::from_quaternion(q[0], q[1], q[2], q[3]).unwrap();
        check_against_reference::<{ n(8) }, { block_len(8) }>(&r, 2e-14);
        check_against_reference::<{ n(12) }, { block_len(12) }>(&r, 2e-14);
    }
}

fn blocks_product(a: &[f64], b: &[f64], w: usize) -> Vec<f64> {
    let mut c = vec![0.0; w * w];
    for i in 0..w {
        for j in 0..w {
            c[i * w + j] = (0..w).map(|k| a[i * w + k] * b[k * w + j]).sum();
        }
    }
    c
}

fn identity(w: usize) -> Vec<f64> {
    (0..w * w)
        .map(|k| if k % (w + 1) == 0 { 1.0 } else { 0.0 })
        .collect()
}

#[test]
fn group_properties() {
    const N: usize = n(12);
    const K: usize = block_len(12);
    let mut rng = Rng::new(7);
    // Identity: exact, every method.
    let f = random_sh::<N>(&mut rng);
    let id = Rotation::<f64>::IDENTITY;
    assert!(
        id.rotate(&f) == f
            && id.rotate_ivanic(&[f])[0] == f
            && id.rotate_sampling(&[f])[0] == f
            && id.rotate_zxzxz(&[f])[0] == f
    );
    assert_eq!(id.matrix_zxzxz::<N, K>(), ShRotation::identity());
    assert_eq!(id.matrix::<N, K>(), ShRotation::identity());
    for _ in 0..5 {
        let (r1, r2) = (rotation(rng.quaternion()), rotation(rng.quaternion()));
        let axis = Direction::new(rng.uniform(), rng.uniform(), rng.uniform()).unwrap();
        let theta = 3.0 * rng.uniform();
        let fwd = Rotation::from_axis_angle(axis, theta).unwrap();
        let back = Rotation::from_axis_angle(axis, -theta).unwrap();
        for m in METHODS {
            // R(θ) then R(−θ): orthogonal blocks with ‖f‖ ≈ 3.6 and κ·ε errors: 1e-13.
            let rt = rotate(&back, &rotate(&fwd, &f, m), m);
            assert!(max_abs(rt.as_array(), f.as_array()) <= 1e-13, "{m:?}");
            // Parseval per band.
            let g = rotate(&r1, &f, m);
            for l in 0..=12 {
                assert!(
                    (g.band_energy(l) - f.band_energy(l)).abs()
                        <= 1e-13 * f.band_energy(l).max(1.0)
                );
            }
        }
        for build in [
            Rotation::matrix_sampling::<N, K>,
            Rotation::matrix_ivanic::<N, K>,
            Rotation::matrix_zxzxz::<N, K>,
        ] {
            let (d1, d2, d12) = (build(&r1), build(&r2), build(&(r1 * r2)));
            let inv = build(&r1.inverse());
            for l in 0..=12 {
                let w = 2 * l + 1;
                let (a, b, ab) = (
                    d1.band(l).unwrap(),
                    d2.band(l).unwrap(),
                    d12.band(l).unwrap(),
                );
                // D(R1 R2) = D(R1) D(R2) and D orthogonal (DᵀD = I via D(Rᵀ) = D(R)ᵀ... checked
                // directly as D(R)·D(R⁻¹) = I); sums of w ≤ 25 products of O(1): 1e-13.
                assert!(
                    max_abs(&blocks_product(a, b, w), ab) <= 1e-13,
                    "composition l={l}"
                );
                let mut at = vec![0.0; w * w];
                for i in 0..w {
                    for j in 0..w {
                        at[i * w + j] = a[j * w + i];
                    }
                }
                assert!(
                    max_abs(&blocks_product(&at, a, w), &identity(w)) <= 1e-13,
                    "orthogonal l={l}"
                );
                assert!(
                    max_abs(&blocks_product(a, inv.band(l).unwrap(), w), &identity(w)) <= 1e-13
                );
            }
        }
        // then = composition in application order.
        let g1 = r2.rotate(&r1.rotate(&f));
        let g2 = r1.then(&r2).rotate(&f);
        assert!(max_abs(g1.as_array(), g2.as_array()) <= 1e-13);
    }
}

#[test]
fn channels_and_matrix_agree_with_single_vector() {
    const N: usize = n(6);
    let mut rng = Rng::new(3);
    let r = rotation(rng.quaternion());
    let rgb: [Sh<f64, N>; 3] = core::array::from_fn(|_| random_sh(&mut rng));
    let together = r.rotate_channels(&rgb);
    let m: ShRotation<f64, N, { block_len(6) }> = r.matrix();
    let by_matrix = m.apply_channels(&rgb);
    for c in 0..3 {
        // Same operations in the same order per channel: bit-identical.
        assert!(together[c] == r.rotate(&rgb[c]));
        // The default (ZXZXZ at L = 6) against the sampled matrix (A⁻¹C) f: two methods'
        // rounding, sums of ≤ 13 products of O(1) values each, 1e-14.
        assert!(max_abs(by_matrix[c].as_array(), together[c].as_array()) <= 1e-14);
        let mut inplace = rgb[c];
        r.rotate_in_place(&mut inplace);
        assert!(inplace == together[c]);
    }
    // ZXZXZ: the angles are shared, each channel goes through the same per-band code.
    let zx = r.rotate_zxzxz(&rgb);
    let zm: ShRotation<f64, N, { block_len(6) }> = r.matrix_zxzxz();
    for c in 0..3 {
        assert!(zx[c] == r.rotate_zxzxz(&[rgb[c]])[0]);
        // Z Xᵀ Z X Z f against the same product on the columns e_m: rounding of two 13-term
        // sums and five rotations, 1e-14.
        assert!(max_abs(zm.apply(&rgb[c]).as_array(), zx[c].as_array()) <= 1e-14);
    }
    // At L = 12 the default is ZXZXZ (3 ≤ L ≤ ZXZXZ_TABLE_MAX_L); the recurrence's channel path
    // (the default above 16) shares the band matrices: both bit-identical to one channel at a
    // time.
    let big: [Sh<f64, { n(12) }>; 3] = core::array::from_fn(|_| random_sh(&mut rng));
    let together = r.rotate_channels(&big);
    let ir = r.rotate_ivanic(&big);
    for c in 0..3 {
        assert!(together[c] == r.rotate_zxzxz(&[big[c]])[0]);
        assert!(together[c] == r.rotate(&big[c]));
        assert!(ir[c] == r.rotate_ivanic(&[big[c]])[0]);
    }
    let huge: [Sh<f64, { n(18) }>; 2] = core::array::from_fn(|_| random_sh(&mut rng));
    let together = r.rotate_channels(&huge);
    for c in 0..2 {
        assert!(together[c] == r.rotate_ivanic(&[huge[c]])[0]);
    }
}

#[test]
fn ivanic_high_band_limits() {
    // The recurrence up to L = 64 (f64). Round trip R then Rᵀ (coefficients only): measured
    // 3e-15·‖f‖ at L = 32 and 1.6e-12·‖f‖ at L = 64 (the recurrence's rounding grows past
    // l ≈ 32, see `ivanic_orthogonality_up_to_64`); bounds 1e-13 and 5e-12. Rotate-then-evaluate: the
    // evaluation itself is only good to ε·(l+1)²·√((2l+1)/4π) per value (≈ 3e-12 at l = 64,
    // see `basis_into`), summed over a band's 129 values with |a| ≤ 1 against ‖a‖ ≈ 37: so the
    // pointwise check is bounded by 1e-13 at L = 32 and 2e-11 at 64 (measured 6e-15, 4e-12).
    fn run<const N: usize>(seed: u64) -> (f64, f64) {
        let mut rng = Rng::new(seed);
        let (mut trip, mut eval): (f64, f64) = (0.0, 0.0);
        for _ in 0..3 {
            let rm = quat_matrix(rng.quaternion());
            let r = Rotation::from_matrix(rm).unwrap();
            let f = random_sh::<N>(&mut rng);
            let g = r.rotate_ivanic(&[f])[0];
            let back = r.inverse().rotate_ivanic(&[g])[0];
            trip = trip.max(max_abs(back.as_array(), f.as_array()) / f.norm());
            for _ in 0..4 {
                let w = rng.direction();
                let e = (g.eval(dir(w)) - f.eval(dir(mul_t(&rm, w)))).abs();
                eval = eval.max(e / f.norm());
            }
        }
        (trip, eval)
    }
    let (t32, e32) = run::<{ n(32) }>(32);
    let (t64, e64) = run::<{ n(64) }>(64);
    println!("round trip {t32:e} {t64:e}, eval {e32:e} {e64:e}");
    assert!(t32 <= 1e-13 && t64 <= 5e-12, "{t32:e} {t64:e}");
    assert!(e32 <= 1e-13 && e64 <= 2e-11, "{e32:e} {e64:e}");
    // Above the stored tables the sampling entry point hands the top bands to the recurrence.
    let mut rng = Rng::new(20);
    let r = rotation(rng.quaternion());
    let f = random_sh::<{ n(20) }>(&mut rng);
    let (a, b) = (r.rotate_sampling(&[f])[0], r.rotate_ivanic(&[f])[0]);
    assert!(max_abs(a.as_array(), b.as_array()) <= 1e-13);
    // Likewise the ZXZXZ entry point above its stored X tables.
    let c = r.rotate_zxzxz(&[f])[0];
    assert!(max_abs(c.as_array(), b.as_array()) <= 1e-13);
    let mz: ShRotation<f64, { n(20) }, { block_len(20) }> = r.matrix_zxzxz();
    assert!(max_abs(mz.apply(&f).as_array(), b.as_array()) <= 1e-13);
}

#[test]
fn z_fast_path_agrees_with_general_path() {
    const N: usize = n(16);
    let mut rng = Rng::new(5);
    for _ in 0..20 {
        let f = random_sh::<N>(&mut rng);
        let a = 4.0 * rng.uniform();
        let fast = Rotation::rotate_z_with::<Libm, N>(a, &f).unwrap();
        let general = Rotation::from_axis_angle(Direction::Z, a)
            .unwrap()
            .rotate_ivanic(&[f])[0];
        // Both κ-free; 16 complex-power steps plus the recurrence's rounding: 1e-13·‖f‖.
        assert!(max_abs(fast.as_array(), general.as_array()) <= 1e-13 * f.norm());
        let sampled = Rotation::from_axis_angle(Direction::Z, a)
            .unwrap()
            .rotate_sampling(&[f])[0];
        assert!(max_abs(fast.as_array(), sampled.as_array()) <= 1e-13 * f.norm());
        // ZXZXZ of a z rotation: β = 0 exactly, so only Z(α + γ) acts (b = 0 is the replaced
        // branch); same bound.
        let zx = Rotation::from_axis_angle(Direction::Z, a)
            .unwrap()
            .rotate_zxzxz(&[f])[0];
        assert!(max_abs(fast.as_array(), zx.as_array()) <= 1e-13 * f.norm());
    }
    // A quarter turn moves +x to +y: the lobe Y_11 ∝ x becomes Y_1,−1 ∝ y.
    let mut f = Sh::<f64, 4>::zero();
    f[3] = 1.0;
    let g = Rotation::rotate_z_with::<Libm, 4>(std::f64::consts::FRAC_PI_2, &f).unwrap();
    assert!((g[1] - 1.0).abs() < 1e-15 && g[3].abs() < 1e-15);
    assert_eq!(
        Rotation::rotate_z_with::<Libm, 4>(f64::NAN, &f),
        Err(Error::NonFinite)
    );
}

#[test]
fn zonal_rotation_matches_closed_form() {
    // f(ω) = Σ z_l √((2l+1)/4π) P_l(a·ω); rotated by R it is the same with axis R a. P_l by its
    // own recurrence here. Rounding of a 9-term sum of O(1) values: 1e-14.
    let mut rng = Rng::new(11);
    let zonal: Vec<f64> = (0..=8).map(|_| rng.uniform()).collect();
    let z = Zonal::<f64, 9>::from_array(core::array::from_fn(|l| zonal[l]));
    for _ in 0..10 {
        let r = rotation(rng.quaternion());
        let a = rng.direction();
        let g: Sh<f64, { n(8) }> = r.rotate_zonal(&z, dir(a));
        let ra = r.apply(dir(a)).to_array();
        for _ in 0..10 {
            let w = rng.direction();
            let t: f64 = (0..3).map(|k| ra[k] * w[k]).sum();
            let (mut p0, mut p1) = (1.0, t);
            let mut want = zonal[0] * (1.0 / (4.0 * std::f64::consts::PI)).sqrt();
            for (l, &zl) in zonal.iter().enumerate().skip(1) {
                want += zl * ((2 * l + 1) as f64 / (4.0 * std::f64::consts::PI)).sqrt() * p1;
                let lf = l as f64;
                (p0, p1) = (p1, ((2.0 * lf + 1.0) * t * p1 - lf * p0) / (lf + 1.0));
            }
            assert!(
                (g.eval(dir(w)) - want).abs() <= 1e-14,
                "{} {want}",
                g.eval(dir(w))
            );
        }
    }
}

#[test]
fn bad_input_gives_typed_errors() {
    let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut m = id;
    m[1][2] = f64::NAN;
    assert_eq!(Rotation::from_matrix(m), Err(Error::NonFinite));
    m[1][2] = f64::INFINITY;
    assert_eq!(Rotation::from_matrix(m), Err(Error::NonFinite));
    let scaled = id.map(|r| r.map(|v| v * 1.001));
    assert_eq!(Rotation::from_matrix(scaled), Err(Error::NotOrthonormal));
    let sheared = [[1.0, 1e-6, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert_eq!(Rotation::from_matrix(sheared), Err(Error::NotOrthonormal));
    let reflection = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
    assert_eq!(
        Rotation::from_matrix(reflection),
        Err(Error::NotProperRotation)
    );
    // Within the stated tolerance is accepted (f32: 256 ε ≈ 3e-5).
    let near = [[1.0f32 + 1e-5, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert!(Rotation::from_matrix(near).is_ok());
    let far = [[1.0f32 + 1e-4, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert_eq!(Rotation::from_matrix(far), Err(Error::NotOrthonormal));
    assert_eq!(
        Rotation::from_quaternion(1.0, 0.1, 0.0, 0.0),
        Err(Error::NotUnitQuaternion)
    );
    assert_eq!(
        Rotation::from_quaternion(0.0, 0.0, 0.0, 0.0),
        Err(Error::NotUnitQuaternion)
    );
    assert_eq!(
        Rotation::from_quaternion(f64::NAN, 0.0, 0.0, 0.0),
        Err(Error::NonFinite)
    );
    assert_eq!(
        Rotation::from_axis_angle(Direction::X, f64::INFINITY),
        Err(Error::NonFinite)
    );
    // The quaternion and matrix constructors describe the same rotation.
    let mut rng = Rng::new(1);
    let q = rng.quaternion();
    let a = Rotation::from_quaternion(q[0], q[1], q[2], q[3])
        .unwrap()
        .matrix3();
    assert!(max_abs(a.as_flattened(), quat_matrix(q).as_flattened()) <= 1e-15);
    // A lobe at d moves to R d: the rotated basis function peaks at R d.
    let r = rotation(q);
    let d = dir(rng.direction());
    let g = r.rotate(&Sh::<f64, { n(3) }>::basis(d));
    let rd = r.apply(d);
    let peak = Sh::<f64, { n(3) }>::basis(d).eval(d);
    assert!((g.eval(rd) - peak).abs() < 1e-13);
}

#[test]
fn ivanic_orthogonality_up_to_64() {
    // ‖D_lᵀD_l − I‖_max of the recurrence's blocks, f64. Measured over these rotations:
    // ≤ 5e-14 up to l = 32, then growing about 1.2× per band (≈ 1e-12 at l = 48, ≈ 3e-11 at
    // l = 64): the bounds are 1e-13 (l ≤ 32) and 1e-10 (l ≤ 64), a factor 2–3 above the
    // measurements. The matrix (2.9 MB) is built on a thread with a large stack.
    std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(|| {
            let mut rng = Rng::new(64);
            for _ in 0..3 {
                let r = rotation(rng.quaternion());
                let m: Box<ShRotation<f64, { n(64) }, { block_len(64) }>> =
                    Box::new(r.matrix_ivanic());
                for l in (0..=64).step_by(4) {
                    let w = 2 * l + 1;
                    let a = m.band(l).unwrap();
                    let mut at = vec![0.0; w * w];
                    for i in 0..w {
                        for j in 0..w {
                            at[i * w + j] = a[j * w + i];
                        }
                    }
                    let e = max_abs(&blocks_product(&at, a, w), &identity(w));
                    let bound = if l <= 32 { 1e-13 } else { 1e-10 };
                    assert!(e <= bound, "l={l}: {e:e}");
                }
            }
        })
        .unwrap()
        .join()
        .unwrap();
}

/// `is_identity` is exact equality with `I` (±0 alike), NaN is never the identity, and only the
/// exact identity short-cuts (a turn of 1e-30 rad is rotated, not returned unchanged).
#[test]
fn identity_test_is_exact_equality() {
    let i = [[1.0f32, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert!(Rotation::from_matrix(i).unwrap().is_identity());
    assert!(Rotation::<f32>::from_quaternion(-1.0, 0.0, -0.0, 0.0)
        .unwrap()
        .is_identity());
    // Off the diagonal a subnormal or a tiny entry, on it the float just below 1, and NaN.
    let below_one = f32::from_bits(1.0f32.to_bits() - 1);
    for (r, c) in [(0, 1), (2, 2), (1, 0), (1, 1)] {
        let moved = if r == c {
            vec![below_one, f32::NAN]
        } else {
            vec![f32::MIN_POSITIVE * 1e-6, 1e-30, f32::NAN]
        };
        for v in moved {
            let mut m = i;
            m[r][c] = v;
            assert!(
                !Rotation::from_matrix_unchecked(m).is_identity(),
                "{r} {c} {v}"
            );
        }
    }
    let tiny = Rotation::<f64>::from_quaternion(1.0, 0.0, 0.0, 5e-31).unwrap();
    assert!(!tiny.is_identity());
    let f = Sh::<f64, 9>::from_array(core::array::from_fn(|k| k as f64 - 4.0));
    // Y_2,±2 pick up the angle 1e-30 as 2·(±2)·1e-30·f: representable, so the output moves.
    assert_ne!(tiny.rotate(&f), f);
    assert_eq!(Rotation::<f64>::IDENTITY.rotate(&f), f);
}
