//! Rotation on the target: round trips, composition, band norms, a rotated delta against the
//! basis at the rotated direction, and rotated values `g(R d) = f(d)`.
//!
//! Error model for the tolerances: the default method (sampling, `L ≤ 8`) evaluates band `l` of
//! `f` at `2l+1` rotated directions (each `Y` within the crate's band bound, relative
//! `(l+1)²ε`; a dot product of `2l+1` terms adds `(2l+1)ε`) and solves with a stored `A_l⁻¹`
//! (another `(2l+1)ε`), amplified by `κ₂(A_l) ≤ 4` (the documented bound of the stored sets).
//! So band `l` of one rotation is within `4·((l+1)² + 2(2l+1))·ε·‖f_l‖` per coefficient.
#![no_std]
#![no_main]

use shkernel::{coeff_count, Direction, Real, Rotation, Sh};
use shkernel_firmware::check::{band_of, band_tolerance, close};
use shkernel_firmware::fixtures::{coeffs, rotations};
use shkernel_firmware::println;

const KAPPA: f64 = 4.0;

/// One out-of-line copy of `Rotation::rotate` per `(T, N)`: the kernel inlines its generated
/// per-band code at every call site, which would otherwise repeat it in every check and
/// overflow the micro:bit's 256 KiB of flash.
#[inline(never)]
fn rot<T: Real, const N: usize>(r: &Rotation<T>, f: &Sh<T, N>) -> Sh<T, N> {
    r.rotate(f)
}

fn band_norm<T: Real, const N: usize>(f: &Sh<T, N>, l: usize) -> f64 {
    libm::sqrt(f.band_energy(l).to_f64())
}

/// The per-coefficient bound of one rotation of band `l` (module docs).
fn rot_tol<T: Real>(l: usize, norm: f64) -> f64 {
    let lf = l as f64;
    KAPPA * ((lf + 1.0) * (lf + 1.0) + 2.0 * (2.0 * lf + 1.0)) * T::EPSILON.to_f64() * norm
}

/// `got` and `want` agree coefficient by coefficient within `k` rotations' error of `f`.
fn close_sh<T: Real, const N: usize>(
    got: &Sh<T, N>,
    want: &Sh<T, N>,
    f: &Sh<T, N>,
    k: f64,
) -> bool {
    let mut ok = true;
    for i in 0..N {
        let l = band_of(i);
        let tol = k * rot_tol::<T>(l, band_norm(f, l));
        ok &= close("coeff", i, got[i].to_f64(), want[i].to_f64(), tol);
    }
    ok
}

fn round_trip<T: Real, const N: usize>() -> bool {
    rotations::<T>().iter().enumerate().all(|(k, r)| {
        let f = coeffs::<T, N>(17 + k as u32);
        let back = rot(&r.inverse(), &rot(r, &f));
        close_sh(&back, &f, &f, 2.0)
    })
}

fn composition<T: Real, const N: usize>() -> bool {
    let rs = rotations::<T>();
    let f = coeffs::<T, N>(5);
    (0..rs.len()).all(|k| {
        let (a, b) = (&rs[k], &rs[(k + 1) % rs.len()]);
        let two_steps = rot(b, &rot(a, &f));
        let composed = rot(&a.then(b), &f);
        // Each side is two rotations' worth (the composed matrix rounds once more).
        close_sh(&two_steps, &composed, &f, 4.0)
    })
}

fn band_norms_preserved<T: Real, const N: usize>() -> bool {
    let l_max = Sh::<T, N>::L;
    rotations::<T>().iter().all(|r| {
        let f = coeffs::<T, N>(99);
        let g = rot(r, &f);
        (0..=l_max).all(|l| {
            let n = band_norm(&f, l);
            // ‖Δg_l‖₂ ≤ √(2l+1)·(per-coefficient bound).
            let tol = libm::sqrt(2.0 * l as f64 + 1.0) * rot_tol::<T>(l, n);
            close("band norm", l, band_norm(&g, l), n, tol)
        })
    })
}

/// `rotate(basis(d)) = basis(R d)`: the projection of a delta at `d`, rotated, is the delta at
/// `R d` (addition theorem) — checked against the basis, itself checked against the mpmath
/// reference in `eval.rs`. `R d` is a unit vector to about 3ε, so the basis there carries the
/// band bound with that extra input error.
fn rotated_delta<T: Real, const N: usize>() -> bool {
    let d = Direction::new_unchecked(T::from_f64(0.48), T::from_f64(-0.6), T::from_f64(0.64));
    rotations::<T>().iter().all(|r| {
        let y = Sh::<T, N>::basis(d);
        let got = rot(r, &y);
        let want = Sh::<T, N>::basis(r.apply(d));
        (0..N).all(|i| {
            let l = band_of(i);
            let eps = T::EPSILON.to_f64();
            let tol = rot_tol::<T>(l, band_norm(&y, l)) + band_tolerance::<T>(l, 3.0 * eps);
            close("delta", i, got[i].to_f64(), want[i].to_f64(), tol)
        })
    })
}

/// `g(R d) = f(d)` for `g = rotate(f)`: the defining property, at several directions. Each
/// side's evaluation is within `Σ|a_i|·(band bound) + Nε·Σ|a_i Y_i|`; the rotation error adds
/// `Σ_l ‖Δg_l‖₂·‖Y_l‖₂` with `‖Y_l‖₂ = √((2l+1)/4π)` (Unsöld).
fn rotated_values<T: Real, const N: usize>() -> bool {
    let f = coeffs::<T, N>(3);
    let eval_tol = |a: &Sh<T, N>| {
        let n = N as f64 * T::EPSILON.to_f64();
        (0..N)
            .map(|i| {
                libm::fabs(a[i].to_f64())
                    * (band_tolerance::<T>(band_of(i), 3.0 * T::EPSILON.to_f64()) + n)
            })
            .sum::<f64>()
    };
    let dirs = [
        [0.48, -0.6, 0.64],
        [0.0, 0.0, 1.0],
        [-0.36, 0.48, -0.8],
        [0.6, 0.8, 0.0],
    ];
    rotations::<T>().iter().all(|r| {
        let g = rot(r, &f);
        let rot: f64 = (0..=Sh::<T, N>::L)
            .map(|l| {
                let lf = l as f64;
                libm::sqrt(2.0 * lf + 1.0)
                    * rot_tol::<T>(l, band_norm(&f, l))
                    * libm::sqrt((2.0 * lf + 1.0) / (4.0 * core::f64::consts::PI))
            })
            .sum();
        dirs.iter().enumerate().all(|(k, v)| {
            // Unit in decimal, so unit to rounding in T (covered by the 3ε input error).
            let d =
                Direction::new_unchecked(T::from_f64(v[0]), T::from_f64(v[1]), T::from_f64(v[2]));
            let tol = eval_tol(&f) + eval_tol(&g) + rot;
            close(
                "g(Rd)",
                k,
                g.eval(r.apply(d)).to_f64(),
                f.eval(d).to_f64(),
                tol,
            )
        })
    })
}

/// The identity and a rejected non-rotation: cheap guards the other checks rely on.
fn checked_constructors() -> bool {
    let f = coeffs::<f32, { coeff_count(4) }>(8);
    let same = rot(&Rotation::<f32>::default(), &f) == f;
    let reflection =
        Rotation::<f32>::from_matrix([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    let not_unit = Rotation::<f32>::from_quaternion(1.1, 0.0, 0.0, 0.0);
    if !same {
        println!("  identity changed the coefficients");
    }
    same && reflection.is_err() && not_unit.is_err()
}

const L2: usize = coeff_count(2);
const L4: usize = coeff_count(4);
const L8: usize = coeff_count(8);

shkernel_firmware::main!(
    "rotate",
    &[
        ("f32_l2_round_trip", round_trip::<f32, L2>),
        ("f32_l4_round_trip", round_trip::<f32, L4>),
        ("f32_l8_round_trip", round_trip::<f32, L8>),
        ("f64_l4_round_trip", round_trip::<f64, L4>),
        ("f32_l4_composition", composition::<f32, L4>),
        (
            "f32_l8_band_norms_preserved",
            band_norms_preserved::<f32, L8>
        ),
        (
            "f32_l4_rotated_delta_is_basis_at_rotated_direction",
            rotated_delta::<f32, L4>
        ),
        (
            "f64_l4_rotated_delta_is_basis_at_rotated_direction",
            rotated_delta::<f64, L4>
        ),
        ("f32_l4_rotated_values", rotated_values::<f32, L4>),
        ("f32_checked_constructors", checked_constructors),
    ]
);
