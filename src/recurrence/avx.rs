//! [`basis_homogeneous`](super::basis_homogeneous) for `f32` at `5 ≤ L ≤ 8` in AVX-encoded
//! registers of 4 columns (x86-64 processors with AVX, checked at run time): the generic
//! code's bits in about 0.85× its time.
//!
//! Why it is faster, each measured against the generic code (`L = 8`, alternating windows in
//! one process on the README's Zen 5):
//!
//! * **Bands 0 and 1 without the recurrence.** The generic code forms every band the same way,
//!   so `Q̄_0` and `Q̄_1` wait for `w = x² + y² + z²` through the products `(B·w)·Q̄_{−1}` of
//!   their zero lanes (they cannot be folded: `0·w` is NaN for an infinite `w`), and their
//!   multiplies by zero take pipe slots. In the first two bands of a chunk (`l = 4j, 4j + 1`)
//!   every `B` is 0 and the row `Q̄_{l−2}` is the initial zero row, so `(B·w)·Q̄_{l−2} = +0`
//!   for every finite `w` and the kernel takes `+0 − D`, a constant. The seed band `4j` also
//!   has `A = 0` and zero rows, where the generic code's `(A·z)·Q̄_{l−1} − (+0 − D)` is `D` in
//!   the diagonal's lane and `0` with the sign of `z` in the others: two logical operations on
//!   `z`. Bands 0 and 1 are not stored from the rows (the caller's `basis_l1` values are
//!   written instead, as in the generic path).
//! * **The NaN kept.** Where `w` is not finite (a component infinite or NaN, or `|d|` past
//!   `1.8e19`), every lane of the generic code is NaN from band 0 on, through `0·w`. The kernel
//!   subtracts `p = w − w` (`+0` for finite `w`; `x − (+0) = x` for every `x` but NaN) from
//!   `A·z` in band 2 and from the seed of every further chunk, so its rows are NaN from there.
//! * **Whole-vector stores.** Each run of 4 coefficients is one `vmovups` of the register.
//!   Written as four lanes (`put`), LLVM merged the overlapping runs into blends of two
//!   registers and the kernel took 0.95–0.97× the generic code's time instead of 0.86–0.88×.
//! * **`(C_m, S_m)` in vectors.** `(c, s)` in two lanes, each power `x·[c, s] + [−y, y]·[s, c]`
//!   (`a + (−b)` is `a − b` exactly, so the generic code's roundings): as scalars, LLVM's SLP
//!   vectoriser paired their lanes with a dozen shuffles and spilled rows to the stack.
//! * **AVX encoding.** The same kernel compiled for SSE2 only took 0.92–0.93× the generic
//!   code's time: the three-operand forms drop its 60 register copies.
//!
//! Every other value is formed by the generic code's operations in its order, so every output
//! has its bits wherever `w` is finite (tested, with ±0, subnormal and huge components), and
//! bands `l ≥ 2` are NaN wherever `w` is not (bands 0 and 1 are the `basis_l1` values in both).
//! Written with intrinsics, one band a macro with its `l` a literal: the same changes made in
//! the generic code (a `w` per band, and the `− p`) left LLVM spilling rows to the stack, 3×
//! slower.

use core::arch::x86_64::{
    __m128, _mm_add_ps, _mm_and_ps, _mm_movehl_ps, _mm_movelh_ps, _mm_mul_ps, _mm_or_ps,
    _mm_set1_ps, _mm_setzero_ps, _mm_shuffle_ps, _mm_storeu_ps, _mm_sub_ps, _mm_unpacklo_ps,
    _mm_xor_ps,
};

use super::{store_head, Banded};
use crate::sse::{lanes, pick, vector};

/// `t[at .. at + 4]` (zeros if out of range, which no caller is).
#[inline]
#[target_feature(enable = "avx")]
fn load(t: &[f32], at: usize) -> __m128 {
    match t.get(at..).and_then(|r| r.first_chunk::<4>()) {
        Some(a) => vector(*a),
        None => _mm_setzero_ps(),
    }
}

/// `v` into `out[at .. at + 4]` as one vector store (nothing if that is out of range, which no
/// caller is).
#[inline]
#[target_feature(enable = "avx")]
fn store(out: &mut [f32], at: usize, v: __m128) {
    if let Some(o) = out.get_mut(at..).and_then(|o| o.first_chunk_mut::<4>()) {
        // SAFETY: `o` is an exclusive reference to 4 `f32`s, the 16 bytes the unaligned store
        // writes. (The safe form, four lanes, costs 10 %: see the module docs.)
        #[allow(unsafe_code)]
        unsafe {
            _mm_storeu_ps(o.as_mut_ptr(), v);
        }
    }
}

/// `x·a + yn·[a1, a0, a3, a2]`: the next power `(c, s)·(x + i y)` in lanes 0 and 1, with
/// `yn = [−y, y, −y, y]`.
#[inline]
#[target_feature(enable = "avx")]
fn power(xv: __m128, yn: __m128, a: __m128) -> __m128 {
    _mm_add_ps(
        _mm_mul_ps(xv, a),
        _mm_mul_ps(yn, _mm_shuffle_ps::<{ pick(1, 0, 3, 2) }>(a, a)),
    )
}

/// `a·b − c·d`, `c·b + a·d` lane by lane: `(C_m + i S_m)·w⁴` with `(b, d) = w⁴`.
#[inline]
#[target_feature(enable = "avx")]
fn turn(c: __m128, s: __m128, c4: __m128, s4: __m128) -> (__m128, __m128) {
    (
        _mm_sub_ps(_mm_mul_ps(c, c4), _mm_mul_ps(s, s4)),
        _mm_add_ps(_mm_mul_ps(s, c4), _mm_mul_ps(c, s4)),
    )
}

/// All `Y_lm`, `l ≤ L`, at `(x, y, z)` into `out` (`N = (L+1)²`, `5 ≤ L ≤ 8`; other `N` write
/// nothing). The caller checks AVX.
#[target_feature(enable = "avx")]
pub(super) fn basis<const N: usize>(x: f32, y: f32, z: f32, out: &mut [f32; N]) {
    if !(36..=81).contains(&N) {
        return;
    }
    if let Some(o) = out.first_chunk_mut::<4>() {
        crate::generated::eval::basis_l1(x, y, z, o);
    }
    let (ta, tb, td) = (
        &Banded::<N>::A_F32,
        &Banded::<N>::B_F32,
        &Banded::<N>::D_F32,
    );
    let (xv, yv, zv) = (_mm_set1_ps(x), _mm_set1_ps(y), _mm_set1_ps(z));
    // `w = z² + (x² + y²)` in every lane.
    let wv = _mm_add_ps(
        _mm_mul_ps(zv, zv),
        _mm_add_ps(_mm_mul_ps(xv, xv), _mm_mul_ps(yv, yv)),
    );
    let zero = _mm_setzero_ps();
    let p = _mm_sub_ps(wv, wv);
    // Lanes 1–3 of a seed: `0` with the sign of `z`, what `(0·z)·(+0)` gives for finite `z`.
    let signs = _mm_and_ps(zv, vector([0.0, -0.0, -0.0, -0.0]));
    // The two previous rows (slot `l mod 2` holds row `l`), three chunks of 4 columns each.
    let mut rows = [[zero; 3]; 2];
    // `(C_m, S_m)` with the generic code's roundings: `w, w², w³, w⁴` as `(c, s)` pairs (see
    // `power`), then chunks of 4, each the previous one times `w⁴`.
    let yn = _mm_xor_ps(yv, vector([-0.0, 0.0, -0.0, 0.0]));
    let w1 = _mm_unpacklo_ps(xv, yv);
    let w2 = power(xv, yn, w1);
    let w3 = power(xv, yn, w2);
    let w4 = power(xv, yn, w3);
    let (c4, s4) = (
        _mm_shuffle_ps::<{ pick(0, 0, 0, 0) }>(w4, w4),
        _mm_shuffle_ps::<{ pick(1, 1, 1, 1) }>(w4, w4),
    );
    // `[1, x, 0, y]` and `[c2, c3, s2, s3]`, then `[1, x, c2, c3]` and `[0, y, s2, s3]`.
    let (low, high) = (
        _mm_unpacklo_ps(vector([1.0, 0.0, 0.0, 0.0]), w1),
        _mm_unpacklo_ps(w2, w3),
    );
    let (cv0, sv0) = (_mm_movelh_ps(low, high), _mm_movehl_ps(high, low));
    let (cv1, sv1) = turn(cv0, sv0, c4, s4);
    let (cv2, sv2) = turn(cv1, sv1, c4, s4);
    let (cc, ss) = ([cv0, cv1, cv2], [sv0, sv1, sv2]);
    let lmax = N.isqrt() - 1;
    // Band `l` (`l mod 4 = R`, table offset `off`), as `Rows::band` of the generic code. A
    // macro, not a function: a `target_feature` function cannot be `inline(always)`.
    macro_rules! band {
        ($l:literal, $r:literal, $off:literal) => {
            if $l < lmax + 1 {
                let (l, last) = ($l, $l / 4);
                let [s0, s1] = &mut rows;
                let (cur, prev) = if $l % 2 == 0 { (s0, &*s1) } else { (s1, &*s0) };
                let (Some(&q1l), Some(&q2l)) = (prev.get(last), cur.get(last)) else {
                    return;
                };
                let at = $off + 4 * last;
                let (a, d) = (load(ta, at), load(td, at));
                let q = match $r {
                    // The seed `(A·z)·Q̄_{l−1} − (+0 − D)` (`A = 0`, zero rows).
                    0 => {
                        let q = _mm_or_ps(signs, d);
                        if $l == 0 {
                            q
                        } else {
                            _mm_sub_ps(q, p)
                        }
                    }
                    // `(A·z)·Q̄_{l−1} − (+0 − D)`.
                    1 => _mm_sub_ps(_mm_mul_ps(_mm_mul_ps(a, zv), q1l), _mm_sub_ps(zero, d)),
                    _ => {
                        let az = _mm_mul_ps(a, zv);
                        let az = if $l == 2 { _mm_sub_ps(az, p) } else { az };
                        let b = load(tb, at);
                        _mm_sub_ps(
                            _mm_mul_ps(az, q1l),
                            _mm_sub_ps(_mm_mul_ps(_mm_mul_ps(b, wv), q2l), d),
                        )
                    }
                };
                if $l >= 2 {
                    let (Some(&sl), Some(&cl)) = (ss.get(last), cc.get(last)) else {
                        return;
                    };
                    // The diagonal chunk's `−m` run first, whole, from the band's first slot
                    // (its lanes past the started columns land on slots that the stores below
                    // overwrite).
                    let sp = _mm_mul_ps(q, sl);
                    let sp = match $r {
                        0 => _mm_shuffle_ps::<{ pick(0, 0, 0, 0) }>(sp, sp),
                        1 => _mm_shuffle_ps::<{ pick(1, 0, 0, 0) }>(sp, sp),
                        2 => _mm_shuffle_ps::<{ pick(2, 1, 0, 0) }>(sp, sp),
                        _ => _mm_shuffle_ps::<{ pick(3, 2, 1, 0) }>(sp, sp),
                    };
                    store(out, l * l, sp);
                    for j in 0..last {
                        let (Some(q2), Some(&q1), Some(&s)) =
                            (cur.get_mut(j), prev.get(j), ss.get(j))
                        else {
                            return;
                        };
                        let (a, b) = (load(ta, $off + 4 * j), load(tb, $off + 4 * j));
                        let qj = _mm_sub_ps(
                            _mm_mul_ps(_mm_mul_ps(a, zv), q1),
                            _mm_mul_ps(_mm_mul_ps(b, wv), *q2),
                        );
                        *q2 = qj;
                        let sp = _mm_mul_ps(qj, s);
                        store(
                            out,
                            l * l + l - 4 * j - 3,
                            _mm_shuffle_ps::<{ pick(3, 2, 1, 0) }>(sp, sp),
                        );
                    }
                    if let Some(q2) = cur.get_mut(last) {
                        *q2 = q;
                    }
                    for j in 0..last {
                        if let (Some(&q), Some(&c)) = (cur.get(j), cc.get(j)) {
                            store(out, l * l + l + 4 * j, _mm_mul_ps(q, c));
                        }
                    }
                    // The last `+m` run whole (spilling into the next band, which overwrites
                    // it); the last band's has no room and is stored in part below.
                    store(out, l * l + l + 4 * last, _mm_mul_ps(q, cl));
                } else if let Some(q2) = cur.get_mut(last) {
                    *q2 = q;
                }
            }
        };
    }
    band!(0, 0, 0);
    band!(1, 1, 4);
    band!(2, 2, 8);
    band!(3, 3, 12);
    band!(4, 0, 16);
    band!(5, 1, 24);
    band!(6, 2, 32);
    band!(7, 3, 40);
    band!(8, 0, 48);
    // The `+m` tail of the last band: `lmax mod 4 + 1` lanes.
    let (last, hi) = (lmax / 4, lmax % 4);
    let (Some(&q), Some(&c)) = (rows.get(lmax % 2).and_then(|q| q.get(last)), cc.get(last)) else {
        return;
    };
    store_head::<f32, 4>(
        out,
        lmax * lmax + lmax + 4 * last,
        lanes(_mm_mul_ps(q, c)),
        hi,
    );
}

#[cfg(test)]
mod tests {
    extern crate std;
    use std::vec::Vec;

    use crate::recurrence::basis_banded;

    /// Unit vectors (none with a zero component), vectors off the sphere by a few percent, the
    /// poles and the equator with either sign of zero, subnormal, tiny and huge components
    /// (`x² + y² + z²` still finite, even subnormal), and the inputs where it is not: NaN and
    /// infinite components, and components past `1.8e19`.
    fn directions() -> (Vec<[f32; 3]>, Vec<[f32; 3]>) {
        let mut finite: Vec<[f32; 3]> = (0..200)
            .map(|j| {
                let t = 0.37 * j as f64;
                let z = (0.71 * t).cos();
                let s = (1.0 - z * z).sqrt() * (1.0 + 0.01 * (j % 5) as f64);
                [(s * t.cos()) as f32, (s * t.sin()) as f32, z as f32]
            })
            .collect();
        finite.extend([
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [-0.0, 0.0, 1.0],
            [0.0, -0.0, -1.0],
            [0.6, 0.8, 0.0],
            [0.6, -0.8, -0.0],
            [-0.0, -0.0, -0.0],
            [1e-40, -3e-40, 1.0],
            [1e-40, -3e-40, 2e-40],
            [3e12, -2e12, 1e12],
            [1e19, 0.0, 0.0],
            [1e-20, 2e-20, -1e-20],
        ]);
        let not_finite = [
            [f32::NAN, 0.5, 0.5],
            [0.5, f32::NAN, 0.5],
            [0.5, 0.5, f32::NAN],
            [f32::INFINITY, 0.0, 0.5],
            [0.0, f32::NEG_INFINITY, 0.5],
            [0.0, 0.0, f32::INFINITY],
            [2e19, 0.0, 0.0],
            [0.0, 3e19, -0.5],
        ]
        .to_vec();
        (finite, not_finite)
    }

    fn check<const N: usize, const C: usize>() {
        assert!(
            std::is_x86_feature_detected!("avx"),
            "this test compares the AVX copy with the generic code; run it on an AVX machine"
        );
        let (finite, not_finite) = directions();
        let run = |[x, y, z]: [f32; 3]| {
            let mut want = [1.0f32; N];
            basis_banded::<f32, N, C, true>(x, y, z, &mut want);
            if let Some(o) = want.first_chunk_mut::<4>() {
                crate::generated::eval::basis_l1(x, y, z, o);
            }
            let mut got = [2.0f32; N];
            // SAFETY: AVX is present (asserted above).
            #[allow(unsafe_code)]
            unsafe {
                super::basis::<N>(x, y, z, &mut got);
            }
            (want, got)
        };
        for d in finite {
            let (want, got) = run(d);
            for i in 0..N {
                assert_eq!(
                    got[i].to_bits(),
                    want[i].to_bits(),
                    "N = {N} at {d:?}: Y_{i} {} against {}",
                    got[i],
                    want[i]
                );
            }
        }
        for d in not_finite {
            let (want, got) = run(d);
            for i in 0..4 {
                assert_eq!(
                    got[i].to_bits(),
                    want[i].to_bits(),
                    "N = {N} at {d:?}: Y_{i}"
                );
            }
            for i in 4..N {
                assert!(
                    got[i].is_nan() && want[i].is_nan(),
                    "N = {N} at {d:?}: Y_{i} {} against {}",
                    got[i],
                    want[i]
                );
            }
        }
    }

    /// Every band limit the kernel serves: two chunks of 4 (`L = 5, 6, 7`) and three (`L = 8`).
    #[test]
    fn the_avx_copy_matches_the_generic_code_bit_for_bit_where_the_norm_is_finite() {
        check::<{ crate::coeff_count(5) }, 2>();
        check::<{ crate::coeff_count(6) }, 2>();
        check::<{ crate::coeff_count(7) }, 2>();
        check::<{ crate::coeff_count(8) }, 3>();
    }
}
