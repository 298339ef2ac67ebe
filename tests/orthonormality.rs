//! ∫ Y_i Y_j dω = δ_ij for every band limit L ≤ 32 (f64), by a product rule exact for the
//! integrand: Y_i Y_j is a polynomial of degree ≤ 2L on the sphere, integrated exactly by
//! L+1 Gauss–Legendre nodes in z times 2L+1 equally spaced φ (tests/common, independent of the
//! library). Tolerance 1e-13 (the bar): each Gram entry sums ~(L+1)(2L+1) products of
//! values ≤ 1 with weights summing to 4π, so rounding alone contributes ≈ 1e-15.

mod common;

use shkernel::{coeff_count, Direction, Sh};

fn max_gram_error<const N: usize>() -> f64 {
    let l = Sh::<f64, N>::L;
    let rule = common::sphere_rule(2 * l);
    // Column i holds √w_p·Y_i(p) over the rule's points, so G_ij is one contiguous dot product.
    let mut cols = vec![vec![0.0f64; rule.len()]; N];
    for (p, &([x, y, z], w)) in rule.iter().enumerate() {
        let b = Sh::<f64, N>::basis(Direction::new_unchecked(x, y, z));
        for i in 0..N {
            cols[i][p] = w.sqrt() * b[i];
        }
    }
    let mut worst = 0.0f64;
    for i in 0..N {
        for j in i..N {
            let g: f64 = cols[i].iter().zip(&cols[j]).map(|(a, b)| a * b).sum();
            worst = worst.max((g - if i == j { 1.0 } else { 0.0 }).abs());
        }
    }
    worst
}

macro_rules! all_l {
    ($($l:literal)*) => {{
        let mut worst = 0.0f64;
        $( let e = max_gram_error::<{ coeff_count($l) }>();
           assert!(e <= 1e-13, "L = {}: max |G − I| = {e:.3e}", $l);
           worst = worst.max(e); )*
        worst
    }};
}

#[test]
fn orthonormal_for_every_l_up_to_32() {
    let worst = all_l!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32);
    println!("max |∫Y_iY_j − δ_ij| over L ≤ 32: {worst:.3e}");
}
