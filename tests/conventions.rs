//! The basis convention against textbook closed forms, the Condon–Shortley conversion against
//! the band-1 signs DirectXMath/google/Filament use, and complex SH against their textbook
//! formulas.

mod common;

use std::f64::consts::PI;

use shkernel::{Complex, ComplexSh, Direction, Sh};

fn dirs() -> Vec<Direction<f64>> {
    let mut rng = common::Rng(7);
    (0..200)
        .map(|_| {
            let [x, y, z] = rng.unit();
            Direction::new(x, y, z).unwrap()
        })
        .collect()
}

#[test]
fn wikipedia_real_table_without_condon_shortley_phase() {
    // The closed forms of Wikipedia's "table of spherical harmonics" (real, no phase), in f64
    // from π directly. Tolerance 1e-15: a few roundings of values ≤ 1.
    for d in dirs() {
        let (x, y, z) = (d.x(), d.y(), d.z());
        let want = [
            0.5 * (1.0 / PI).sqrt(),
            (3.0 / (4.0 * PI)).sqrt() * y,
            (3.0 / (4.0 * PI)).sqrt() * z,
            (3.0 / (4.0 * PI)).sqrt() * x,
            0.5 * (15.0 / PI).sqrt() * x * y,
            0.5 * (15.0 / PI).sqrt() * y * z,
            0.25 * (5.0 / PI).sqrt() * (3.0 * z * z - 1.0),
            0.5 * (15.0 / PI).sqrt() * x * z,
            0.25 * (15.0 / PI).sqrt() * (x * x - y * y),
            0.25 * (35.0 / (2.0 * PI)).sqrt() * y * (3.0 * x * x - y * y),
            0.5 * (105.0 / PI).sqrt() * x * y * z,
            0.25 * (21.0 / (2.0 * PI)).sqrt() * y * (5.0 * z * z - 1.0),
            0.25 * (7.0 / PI).sqrt() * z * (5.0 * z * z - 3.0),
            0.25 * (21.0 / (2.0 * PI)).sqrt() * x * (5.0 * z * z - 1.0),
            0.25 * (105.0 / PI).sqrt() * z * (x * x - y * y),
            0.25 * (35.0 / (2.0 * PI)).sqrt() * x * (x * x - 3.0 * y * y),
        ];
        let got = Sh::<f64, 16>::basis(d);
        for (i, w) in want.iter().enumerate() {
            assert!((got[i] - w).abs() < 1e-15, "i = {i}: {} vs {w}", got[i]);
        }
    }
}

#[test]
fn condon_shortley_conversion_matches_directxmath_band_one() {
    // DirectXMath's XMSHEvalDirection, google and Filament give band 1 as
    // (−0.4886·y, +0.4886·z, −0.4886·x) and band 2 with −xz (m = 1) and −yz (m = −1).
    let d = Direction::new(0.2f64, -0.3, 0.8).unwrap();
    let ours = Sh::<f64, 9>::basis(d);
    let cs = ours.to_condon_shortley();
    let c1 = (3.0 / (4.0 * PI)).sqrt();
    let c2 = 0.5 * (15.0 / PI).sqrt();
    let want = [
        0.5 / PI.sqrt(),
        -c1 * d.y(),
        c1 * d.z(),
        -c1 * d.x(),
        c2 * d.x() * d.y(),
        -c2 * d.y() * d.z(),
    ];
    for (i, w) in want.iter().enumerate() {
        assert!((cs[i] - w).abs() < 1e-15, "i = {i}");
    }
    assert!((cs[7] + c2 * d.x() * d.z()).abs() < 1e-15);
    // The conversion is an exact involution (sign flips only).
    assert_eq!(Sh::from_condon_shortley(&cs), ours);
    // And it commutes with evaluation: a CS-basis vector evaluated in the CS basis equals ours.
    let f = Sh::<f64, 9>::from_array(core::array::from_fn(|i| (i as f64 * 0.7).cos()));
    let fcs = f.to_condon_shortley();
    assert!((fcs.dot(&cs) - f.dot(&ours)).abs() < 1e-15);
}

#[test]
fn complex_basis_matches_textbook_formulas_with_condon_shortley() {
    // Y_1^1 = −√(3/8π)(x+iy), Y_1^−1 = √(3/8π)(x−iy), Y_2^1 = −√(15/8π) z(x+iy),
    // Y_2^2 = √(15/32π)(x+iy)², Y_2^−2 = √(15/32π)(x−iy)², Y_2^0 = √(5/16π)(3z²−1).
    for d in dirs() {
        let (x, y, z) = (d.x(), d.y(), d.z());
        let p = Complex::new(x, y);
        let y_ = ComplexSh::<f64, 9>::basis(d);
        let want = [
            (3, p.scale(-(3.0 / (8.0 * PI)).sqrt())),
            (1, p.conj().scale((3.0 / (8.0 * PI)).sqrt())),
            (7, p.scale(-(15.0 / (8.0 * PI)).sqrt() * z)),
            (5, p.conj().scale((15.0 / (8.0 * PI)).sqrt() * z)),
            (8, (p * p).scale((15.0 / (32.0 * PI)).sqrt())),
            (4, (p.conj() * p.conj()).scale((15.0 / (32.0 * PI)).sqrt())),
            (
                6,
                Complex::new((5.0 / (16.0 * PI)).sqrt() * (3.0 * z * z - 1.0), 0.0),
            ),
        ];
        for (i, w) in want {
            let e = (y_.coeffs[i] - w).norm_squared().sqrt();
            assert!(e < 1e-15, "i = {i}: {:?} vs {w:?}", y_.coeffs[i]);
        }
    }
}

#[test]
fn real_and_complex_expansions_agree_and_round_trip() {
    let f = Sh::<f64, 49>::from_array(core::array::from_fn(|i| ((i * i) as f64 * 0.37).sin()));
    let c = f.to_complex();
    // A real function: c_l^−m = (−1)^m conj(c_l^m).
    for l in 0..=6usize {
        for m in 1..=l {
            let (p, n) = (c.coeffs[l * l + l + m], c.coeffs[l * l + l - m]);
            let s = if m % 2 == 1 { -1.0 } else { 1.0 };
            assert!((n - p.conj().scale(s)).norm_squared() < 1e-30);
        }
    }
    for d in dirs() {
        let v = c.eval(d);
        assert!((v.re - f.eval(d)).abs() < 1e-13 && v.im.abs() < 1e-13);
    }
    let back = c.to_real();
    for i in 0..49 {
        // Two multiplications by 1/√2 and one addition: ≤ 2 ulp.
        assert!(
            (back[i] - f[i]).abs() <= 2.0 * f64::EPSILON * f[i].abs().max(1e-300),
            "i = {i}"
        );
    }
    // Parseval holds in both bases.
    let cn: f64 = c.coeffs.iter().map(|z| z.norm_squared()).sum();
    assert!((cn - f.norm_squared()).abs() < 1e-13);
}
