//! The stored sampling sets: condition numbers recomputed here (own Jacobi eigensolver on
//! `AᵀA`, `A` from the crate's evaluation at the stored directions) meet the documented bound
//! and match the generator's figures, the directions are unit, and the stored `A⁻¹` inverts
//! `A` in both precisions. The ZXZXZ method's `X_l = D_l(R_x(90°))` are orthogonal, match the
//! quadrature reference, and have exact zeros off their parity pattern.

#[path = "common_rot/mod.rs"]
mod common_rot;

use shkernel::rotation::{
    sampling_condition_number, sampling_table, zxzxz_table, SAMPLING_TABLE_MAX_L, ZXZXZ_TABLE_MAX_L,
};
use shkernel::{Direction, Sh};

/// Eigenvalues of a symmetric matrix (cyclic Jacobi, written for this test).
fn eigenvalues(mut a: Vec<f64>, n: usize) -> Vec<f64> {
    for _ in 0..60 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i * n + j].powi(2))
            .sum();
        if off < 1e-30 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p * n + q];
                if apq.abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (x, y) = (a[k * n + p], a[k * n + q]);
                    a[k * n + p] = c * x - s * y;
                    a[k * n + q] = s * x + c * y;
                }
                for k in 0..n {
                    let (x, y) = (a[p * n + k], a[q * n + k]);
                    a[p * n + k] = c * x - s * y;
                    a[q * n + k] = s * x + c * y;
                }
            }
        }
    }
    let mut w: Vec<f64> = (0..n).map(|i| a[i * n + i]).collect();
    w.sort_by(f64::total_cmp);
    w
}

/// `A_in = Y_ln(p_i)` of band `l` at the stored f64 directions, via the full basis to 16.
fn matrix_a(l: usize, dirs: &[f64]) -> Vec<f64> {
    let w = 2 * l + 1;
    let mut a = vec![0.0; w * w];
    for i in 0..w {
        let d = Direction::new_unchecked(dirs[3 * i], dirs[3 * i + 1], dirs[3 * i + 2]);
        let y = Sh::<f64, 289>::basis(d);
        a[i * w..(i + 1) * w].copy_from_slice(&y.coeffs[l * l..l * l + w]);
    }
    a
}

#[test]
fn condition_numbers_meet_the_documented_bound() {
    assert_eq!(SAMPLING_TABLE_MAX_L, 16);
    for l in 2..=SAMPLING_TABLE_MAX_L {
        let (dirs, _) = sampling_table::<f64>(l).unwrap();
        let w = 2 * l + 1;
        let a = matrix_a(l, dirs);
        let mut ata = vec![0.0; w * w];
        for i in 0..w {
            for j in 0..w {
                ata[i * w + j] = (0..w).map(|k| a[k * w + i] * a[k * w + j]).sum();
            }
        }
        let ev = eigenvalues(ata, w);
        let kappa = (ev[w - 1] / ev[0]).sqrt();
        println!("l = {l:2}: kappa = {kappa:.4}");
        // Documented bound: κ₂ ≤ 4 for every stored band (the target is l ≤ 12).
        assert!(kappa <= 4.0, "l={l}: {kappa}");
        // The generator's figure (its own eigensolver on the Legendre Gram matrix, a different
        // matrix with the same spectrum up to (2l+1)/4π): agree to 1e-10 relative.
        let stored = sampling_condition_number(l).unwrap();
        assert!(
            (kappa - stored).abs() <= 1e-10 * stored,
            "l={l}: {kappa} vs {stored}"
        );
    }
    assert_eq!(sampling_condition_number(1), Some(1.0));
    assert!(sampling_condition_number(SAMPLING_TABLE_MAX_L + 1).is_none());
    assert!(sampling_table::<f32>(1).is_none() && sampling_table::<f64>(17).is_none());
}

#[test]
fn stored_inverse_inverts_and_directions_are_unit() {
    for l in 2..=SAMPLING_TABLE_MAX_L {
        let w = 2 * l + 1;
        let (dirs, inv) = sampling_table::<f64>(l).unwrap();
        let (dirs32, inv32) = sampling_table::<f32>(l).unwrap();
        for i in 0..w {
            let n2: f64 = (0..3).map(|k| dirs[3 * i + k].powi(2)).sum();
            // Normalised in f64 by the generator: |p|² = 1 to a few ulp.
            assert!((n2 - 1.0).abs() <= 4.0 * f64::EPSILON);
        }
        let a = matrix_a(l, dirs);
        let (mut e64, mut e32): (f64, f64) = (0.0, 0.0);
        for r in 0..w {
            for c in 0..w {
                let want = if r == c { 1.0 } else { 0.0 };
                let p64: f64 = (0..w).map(|k| inv[r * w + k] * a[k * w + c]).sum();
                let p32: f64 = (0..w).map(|k| inv32[r * w + k] as f64 * a[k * w + c]).sum();
                e64 = e64.max((p64 - want).abs());
                e32 = e32.max((p32 - want).abs());
            }
        }
        // A⁻¹ is the correctly rounded inverse (double-double), so A⁻¹A − I is the rounding of
        // a w-term sum with entries |A⁻¹ A| ≲ κ: ≤ 1e-14. The f32 copy is rounded once more:
        // w·κ·ε₃₂/2 ≤ 33·4·6e-8 ≈ 8e-6.
        assert!(e64 <= 1e-14, "l={l}: {e64:e}");
        assert!(e32 <= 8e-6, "l={l}: {e32:e}");
        for (a, b) in dirs.iter().zip(dirs32) {
            assert_eq!(*a as f32, *b);
        }
    }
}

#[test]
fn zxzxz_tables_are_the_quarter_turn_about_x() {
    assert_eq!(ZXZXZ_TABLE_MAX_L, 16);
    // R_x(90°): y → z, z → −y.
    let rx = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]];
    let reference = common_rot::reference_blocks::<{ common_rot::n(16) }>(&rx);
    for (l, d) in reference.iter().enumerate().skip(2) {
        let w = 2 * l + 1;
        let (mut x, mut x32) = (vec![0.0f64; w * w], vec![0.0f32; w * w]);
        assert!(zxzxz_table::<f64>(l, &mut x) && zxzxz_table::<f32>(l, &mut x32));
        // The f32 table is the f64 one rounded once.
        for (a, b) in x.iter().zip(&x32) {
            assert_eq!(*a as f32, *b);
        }
        // An independent computation: D_l(R_x) = ∫ Y_ln(ω) Y_lm(R_xᵀω) dω by exact quadrature
        // (sums of ≤ 17·34 products of O(1) values: rounding ≤ 1e-14); the stored values
        // are correctly rounded, so 2e-14.
        let err = x
            .iter()
            .zip(d)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err <= 2e-14, "l={l}: {err:e}");
        let mut nonzero = 0;
        for n in 0..w {
            for m in 0..w {
                // Parity pattern: zeros off it are exact, and the quadrature agrees that they
                // vanish.
                let class = |k: usize| 2 * usize::from(k < l) + ((l + k.abs_diff(l)) & 1);
                let swap = |c: usize| ((c & 1) << 1) | (c >> 1);
                if class(n) != swap(class(m)) {
                    assert_eq!(x[n * w + m], 0.0, "l={l} ({n}, {m})");
                    assert!(d[n * w + m].abs() <= 2e-14);
                } else if x[n * w + m] != 0.0 {
                    nonzero += 1;
                }
                // Orthogonal: X Xᵀ = I, w-term sums of O(1) products: 1e-14.
                let g: f64 = (0..w).map(|k| x[n * w + k] * x[m * w + k]).sum();
                let want = if n == m { 1.0 } else { 0.0 };
                assert!((g - want).abs() <= 1e-14, "l={l} XXᵀ ({n}, {m}): {g:e}");
            }
        }
        println!("l = {l:2}: {nonzero} non-zero entries of {}", w * w);
        // About a quarter of the entries: the four blocks hold ⌈w²/4⌉.
        assert!(nonzero <= (w * w).div_ceil(4), "l={l}: {nonzero}");
    }
    let mut out = [0.0f64; 9];
    assert!(!zxzxz_table::<f64>(1, &mut out) && !zxzxz_table::<f64>(17, &mut [0.0; 35 * 35]));
    assert!(!zxzxz_table::<f64>(2, &mut out), "wrong length");
}
