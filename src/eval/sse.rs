//! All `Y_lm`, `l ≤ 4`, at one direction in SSE registers: x86-64, `f32`, `L = 4`, what
//! [`basis_into`](crate::basis_into) runs there.
//!
//! ## Layout
//!
//! The polynomials are those of the generated `basis_l4`: `Y_l^{±m} = Q̄_l^m·(c_m, s_m)`,
//! `c_m + i s_m = (x + iy)^m`, `Q̄_l^m = z^p·q_l^m(t, u)` with `t = z²`, `u = x² + y²` and
//! `q` homogeneous of degree `n = ⌊(l − m)/2⌋` (see `codegen/src/eval.rs`). `Y_00` is a
//! constant, stored as one; outputs 1…24 are six registers, each the product of a monomial
//! register and a polynomial register, whose lanes are:
//!
//! | outputs | monomials | polynomials |
//! |---|---|---|
//! | 1–4 | `y, z, x, s2` | `Q̄_1^1, Q̄_1^0, Q̄_1^1, Q̄_2^2` (constants) |
//! | 5–8 | `zy, q_2^0, zx, c2` | `q_2^1, 1, q_2^1, Q̄_2^2` (constants) |
//! | 9–12 | `s3, zs2, y, z` | `Q̄_3^3, q_3^2, q_3^1, q_3^0` |
//! | 13–16 | `x, zc2, c3, s4` | `q_3^1, q_3^2, Q̄_3^3, Q̄_4^4` |
//! | 17–20 | `zs3, s2, zy, t − σ₂u` | `q_4^3, q_4^2, q_4^1, c(t − σ₁u)` |
//! | 21–24 | `zx, c2, zc3, c4` | `q_4^1, q_4^2, q_4^3, Q̄_4^4` |
//!
//! * **Monomials.** `a = [x, c2, y, s2]`; `[c3, c4, s3, s4] = a·c2 + [y, s2, x, c2]·[−s2, −s2,
//!   s2, s2]` is one complex multiply for both powers; `z·a` and `z·[c3, c4, s3, s4]` give the
//!   `z^p` factors. Each monomial register is one shuffle of two of these registers and six
//!   pairwise interleaves of them.
//! * **Polynomials.** The seven that are not constants (`q_2^0, q_3^0, q_3^1, q_4^1, q_4^2` and
//!   two linear factors of `q_4^0`) are two registers of `A·t + B·u`; each polynomial register
//!   is one shuffle of those with a constant register. `q_4^0 = c t² + c' t u + c'' u²` is
//!   factored as `c(t − σ₁u)(t − σ₂u)` (the roots `σ` are real and positive because `P_4`
//!   has four real zeros), so its second factor rides in the monomial lane of `Y_40` and no
//!   `u²` term is needed. The rows `A, B` and the constants are built at compile time from
//!   the generated [`HOMOGENEOUS`](crate::generated::eval::HOMOGENEOUS) table and the roots
//!   from the same generator (double-double, then rounded): one source for the numbers.
//!
//! That is about 50 arithmetic and shuffle instructions for the 25 outputs (73 in all with
//! moves, loads and stores), against about 130 from the scalar `basis_l4`, which LLVM's SLP
//! vectoriser packs into registers with more than 60 shuffles and moves.
//!
//! ## Accuracy
//!
//! Every value is still a homogeneous polynomial of degree `l` in `x, y, z`, so off the sphere
//! `Y_lm(s·d) = s^l·Y_lm(d)` (exactly for `s` a power of two). The roundings differ from the
//! generated code's in three places: `c2 = x² − y²` (not `(x − y)(x + y)`), `c4 + i s4` as
//! `(c2 + i s2)²`, and the factored `q_4^0`; the f32 error against the 60-digit reference of
//! `tests/reference.rs` is 3.5e-7 at `L = 4` (3.6e-7 before; bar 4e-7). A NaN component
//! reaches exactly the coefficients whose polynomial depends on it, as in the generated code:
//! constant-polynomial lanes are products of monomials and constants only.
//!
//! The intrinsics are safe functions with `#[target_feature(enable = "sse2")]`; the one
//! `unsafe` is the call into them (see [`basis_l4`]). Other targets, `f64` and every other
//! `L` run the generated code.

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod kernel {
    use core::arch::x86_64::{
        __m128, _mm_add_ps, _mm_move_ss, _mm_movelh_ps, _mm_mul_ps, _mm_set1_ps, _mm_set_ss,
        _mm_shuffle_ps, _mm_unpackhi_ps, _mm_unpacklo_ps, _mm_xor_ps,
    };

    use crate::generated::eval::{HOMOGENEOUS, Q40_ROOTS as ROOTS};
    use crate::sse::{lanes, pick, vector};

    /// `Q̄_l^m` over `z^p` as `[A, B]` of `A·t + B·u` (`n = 1`), and for `q_4^0` its factor
    /// `c(t − σ₁u)`.
    const fn form(l: usize, m: usize) -> [f64; 2] {
        let c = HOMOGENEOUS[l][m];
        match (l - m) / 2 {
            1 => [c[1], c[0]],
            2 => [c[2], -c[2] * ROOTS.0],
            _ => panic!("constant lanes (n = 0) are `k`"),
        }
    }

    /// The other factor of `q_4^0`, `t − σ₂u`.
    const SECOND_FACTOR: [f64; 2] = [1.0, -ROOTS.1];

    /// The constant `Q̄_l^m` over `z^p` of a lane with `n = 0`.
    const fn k(l: usize, m: usize) -> f32 {
        assert!(l - m < 2);
        HOMOGENEOUS[l][m][0] as f32
    }

    /// The rows `[A, B]` of four lanes' forms, in `f32`.
    const fn rows(f: [[f64; 2]; 4]) -> [[f32; 4]; 2] {
        let mut r = [[0.0; 4]; 2];
        let mut j = 0;
        while j < 4 {
            r[0][j] = f[j][0] as f32;
            r[1][j] = f[j][1] as f32;
            j += 1;
        }
        r
    }

    /// `A·t + B·u` for the rows `r`.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn forms(r: [[f32; 4]; 2], t: __m128, u: __m128) -> __m128 {
        _mm_add_ps(_mm_mul_ps(vector(r[0]), t), _mm_mul_ps(vector(r[1]), u))
    }

    /// All `Y_lm`, `l ≤ 4`, at the unit vector `(x, y, z)`.
    #[target_feature(enable = "sse2")]
    #[inline]
    pub(super) fn basis_l4(x: f32, y: f32, z: f32, o: &mut [f32; 25]) {
        let s = _mm_set_ss;
        let (xx, yy) = (x * x, y * y);
        let (u, c2, s2) = (xx + yy, xx - yy, (x + x) * y);
        let (c2s, s2s) = (s(c2), s(s2));
        let zb = _mm_set1_ps(z);
        let (t, u) = (_mm_mul_ps(zb, zb), _mm_set1_ps(u));

        let a = _mm_movelh_ps(_mm_unpacklo_ps(s(x), c2s), _mm_unpacklo_ps(s(y), s2s));
        let s2b = _mm_shuffle_ps::<0>(s2s, s2s);
        let sign = _mm_xor_ps(s2b, vector([-0.0, -0.0, 0.0, 0.0])); // [−s2, −s2, s2, s2]
        let r = _mm_add_ps(
            _mm_mul_ps(a, _mm_shuffle_ps::<0>(c2s, c2s)),
            _mm_mul_ps(_mm_shuffle_ps::<{ pick(2, 3, 0, 1) }>(a, a), sign),
        ); // [c3, c4, s3, s4]
        let (b, zr) = (_mm_mul_ps(zb, a), _mm_mul_ps(zb, r));

        // [q_3^1, q_3^0, q_2^0, t − σ₂u] and [q_4^1, q_4^2, c(t − σ₁u), 0].
        let f = forms(
            const { rows([form(3, 1), form(3, 0), form(2, 0), SECOND_FACTOR]) },
            t,
            u,
        );
        let g = forms(
            const { rows([form(4, 1), form(4, 2), form(4, 0), [0.0; 2]]) },
            t,
            u,
        );
        let p9 = const { [k(3, 3), k(3, 2), 0.0, 0.0] };
        let p9 = _mm_shuffle_ps::<{ pick(0, 1, 0, 1) }>(vector(p9), f);
        let p13 = _mm_move_ss(vector(const { [0.0, k(3, 2), k(3, 3), k(4, 4)] }), f);
        let p21 = const { [0.0, 0.0, k(4, 3), k(4, 4)] };
        let p21 = _mm_shuffle_ps::<{ pick(0, 1, 2, 3) }>(g, vector(p21));
        let p17 = _mm_shuffle_ps::<{ pick(2, 1, 0, 2) }>(p21, g);

        let ba = _mm_unpacklo_ps(b, a); // [zx, x, zc2, c2]
        let zrr = _mm_unpacklo_ps(zr, r); // [zc3, c3, zc4, c4]
        let rb = _mm_unpackhi_ps(r, b); // [s3, zy, s4, zs2]
        let zra = _mm_unpackhi_ps(zr, a); // [zs3, y, zs4, s2]
        let bf = _mm_unpackhi_ps(b, f); // [zy, q_2^0, zs2, t − σ₂u]
        let az = _mm_unpackhi_ps(a, zb); // [y, z, s2, z]

        let k1 = vector(const { [k(1, 1), k(1, 0), k(1, 1), k(2, 2)] });
        let k5 = vector(const { [k(2, 1), 1.0, k(2, 1), k(2, 2)] });
        let m = [
            _mm_mul_ps(_mm_shuffle_ps::<{ pick(0, 1, 0, 3) }>(az, a), k1),
            _mm_mul_ps(_mm_shuffle_ps::<{ pick(0, 1, 0, 3) }>(bf, ba), k5),
            _mm_mul_ps(_mm_shuffle_ps::<{ pick(0, 3, 0, 1) }>(rb, az), p9),
            _mm_mul_ps(_mm_shuffle_ps::<{ pick(1, 2, 0, 3) }>(ba, r), p13),
            _mm_mul_ps(_mm_shuffle_ps::<{ pick(0, 3, 0, 3) }>(zra, bf), p17),
            _mm_mul_ps(_mm_shuffle_ps::<{ pick(0, 3, 0, 3) }>(ba, zrr), p21),
        ];
        o[0] = const { k(0, 0) };
        for (i, v) in m.into_iter().enumerate() {
            o[1 + 4 * i..5 + 4 * i].copy_from_slice(&lanes(v));
        }
    }
}

/// All `Y_lm`, `l ≤ 4`, at the unit vector `(x, y, z)` into `o` by the kernel, and `true`,
/// where it applies (x86-64; a constant); otherwise `false` and nothing is written.
#[inline(always)]
pub(crate) fn basis_l4(x: f32, y: f32, z: f32, o: &mut [f32; 25]) -> bool {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    {
        // SAFETY: the kernel's only requirement is SSE2, which this `cfg` guarantees (it is
        // part of every x86-64 target); `target_feature` functions are unsafe to call only
        // because the compiler cannot see that from a function without the attribute.
        #[allow(unsafe_code)]
        unsafe {
            kernel::basis_l4(x, y, z, o);
        }
        true
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    {
        let _ = (x, y, z, o);
        false
    }
}

#[cfg(all(test, target_arch = "x86_64", target_feature = "sse2"))]
mod tests {
    extern crate std;
    use std::vec::Vec;

    use super::basis_l4;
    use crate::generated::eval::{basis_l4 as generated, HOMOGENEOUS, Q40_ROOTS};

    /// Unit vectors on a golden-angle spiral (no coordinate exactly zero), the axes, and
    /// points 1e-3 … 1e-30 from a pole, rounded to `f32`.
    fn directions() -> Vec<[f32; 3]> {
        let mut d: Vec<[f32; 3]> = (0..4000)
            .map(|i| {
                let z = 1.0 - (2.0 * i as f64 + 1.0) / 4000.0;
                let (r, phi) = ((1.0 - z * z).sqrt(), 2.399963229728653 * i as f64 + 0.1);
                [(r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32]
            })
            .collect();
        for a in [
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ] {
            d.push(a);
        }
        for e in [1e-3f32, 1e-8, 1e-20, 1e-30] {
            d.push([e, -0.5 * e, 1.0]);
            d.push([-0.6 * e, 0.8 * e, -1.0]);
        }
        d
    }

    fn kernel(d: [f32; 3]) -> [f32; 25] {
        let mut o = [f32::NAN; 25];
        assert!(
            basis_l4(d[0], d[1], d[2], &mut o),
            "the kernel applies on x86-64"
        );
        o
    }

    #[test]
    fn roots_factor_q40() {
        let [c0, c1, c2] = HOMOGENEOUS[4][0];
        let (s1, s2) = Q40_ROOTS;
        assert!(s1 > s2 && s2 > 0.0, "two positive roots: {s1}, {s2}");
        // Both are roots to within the rounding of evaluating the quadratic (|terms| ≤ 8).
        for s in [s1, s2] {
            assert!((c2 * s * s + c1 * s + c0).abs() <= 8.0 * f64::EPSILON * (1.0 + s * s));
        }
        // q_4^0 = c(t − σ₁u)(t − σ₂u) as polynomials in (t, u): compare at three (t, u).
        for (t, u) in [(1.0, 0.0), (0.0, 1.0), (0.3, 0.7)] {
            let expanded = c2 * t * t + c1 * t * u + c0 * u * u;
            let factored = c2 * (t - s1 * u) * (t - s2 * u);
            assert!(
                (expanded - factored).abs() <= 16.0 * f64::EPSILON,
                "{t}, {u}"
            );
        }
    }

    /// Against the generated polynomials evaluated in `f64` at the same `f32` input (so the
    /// only difference is the kernel's `f32` rounding): within 2.5e-7. The crate's f32 bar for
    /// `L ≤ 4` is 4e-7 against the true `Y_lm` of the exact input, which also absorbs the
    /// rounding of the direction to unit length; without that, the kernel's worst case over
    /// 400 000 spiral points measured 1.7e-7.
    #[test]
    fn agrees_with_the_generated_polynomials_in_f64() {
        let mut worst = 0.0f64;
        for d in directions() {
            let mut want = [0.0f64; 25];
            generated(d[0] as f64, d[1] as f64, d[2] as f64, &mut want);
            for (i, (&v, &w)) in kernel(d).iter().zip(&want).enumerate() {
                let e = (v as f64 - w).abs();
                assert!(e <= 2.5e-7, "{d:?} i={i}: {v} against {w}");
                worst = worst.max(e);
            }
        }
        assert!(worst > 0.0, "f32 rounding must show somewhere");
    }

    /// Every `Y_lm` is a homogeneous polynomial of degree `l`, and scaling the input by a power
    /// of two scales every intermediate exactly, so `Y_lm(2^k d) = 2^(kl) Y_lm(d)` bit for bit.
    #[test]
    fn homogeneous_bit_for_bit_under_powers_of_two() {
        for d in directions().into_iter().step_by(7) {
            let y = kernel(d);
            for k in [-3i32, -1, 1, 3] {
                let s = 2f32.powi(k);
                let ys = kernel(d.map(|c| c * s));
                for l in 0..=4usize {
                    for i in l * l..(l + 1) * (l + 1) {
                        let want = y[i] * 2f32.powi(k * l as i32);
                        assert_eq!(ys[i].to_bits(), want.to_bits(), "{d:?} k={k} i={i}");
                    }
                }
            }
        }
    }

    /// A NaN component reaches exactly the coefficients the generated code lets it reach
    /// (those whose polynomial depends on that component).
    #[test]
    fn nan_reaches_what_the_generated_code_reaches() {
        for c in 0..3 {
            let mut d = [0.48f32, -0.6, 0.64];
            d[c] = f32::NAN;
            let mut want = [0.0f32; 25];
            generated(d[0], d[1], d[2], &mut want);
            let got = kernel(d);
            for i in 0..25 {
                assert_eq!(
                    got[i].is_nan(),
                    want[i].is_nan(),
                    "NaN in {c}, i={i}: {got:?}"
                );
            }
        }
    }
}
