//! [`basis_banded`](super::basis_banded) for `f32` in AVX2 registers, for `9 ≤ L ≤ 24`:
//! chunks of 8 columns instead of 4, the same operations lane by lane, so the same bits.
//!
//! Why: the banded recurrence spends five multiplies per chunk of a band (`A·z`, `·Q̄_{l−1}`,
//! `B·Q̄_{l−2}`, `·C_m`, `·S_m`), and 8-column chunks nearly halve the chunks (`L = 16`: 27
//! chunk-bands of 8 against 45 of 4). Measured against the generic code (one direction,
//! 15 alternating windows in one process, median per `L`, two sweeps on a busy host):
//! 0.25–0.56× its time at every `L` from 9 to 24. Not used elsewhere, because it does not pay
//! there: at `L = 5 … 8` it took 1.03–1.14× the time of the generic code (whose bands are
//! unrolled there too; with `HOM`, and also with a two-band step that halves the chain from
//! band to band, so the multiplies do not set the pace there), and from `L = 28` its rows no
//! longer fit in the 16 registers and it took twice the time.
//!
//! Why hand-written: the generic code compiled for AVX with `[f32; 8]` chunks came out slower
//! at `L = 6 … 12` (LLVM's SLP vectoriser left bands in scalar code, or built each
//! lane-reversed store from several shuffles). Here a chunk is one register and a
//! lane-reversed chunk one `vpermps` (AVX2: AVX alone has no permute across the two halves).
//! Every band is written out with its `l` a literal, so that chunk counts, table offsets and
//! inner loops fold to constants (as a loop over `l`, LLVM kept the inner loops and their
//! bounds checks, 2.6× slower at `L = 8`), and each band is a macro, not a function (a
//! `target_feature` function cannot be `inline(always)`, LLVM did not inline it, and the rows
//! went through memory: 2.4× slower).
//!
//! Identical results: every lane computes `(A·z)·Q̄_{l−1} − (B·Q̄_{l−2} − D)` (the generic
//! code without `HOM`; no `D` term below the diagonal's chunk) and the products `Q̄·C_m`,
//! `Q̄·S_m`, in the generic code's order, and `(C_m, S_m)` comes in groups of 4 along the
//! generic code's chain of `w⁴` steps, two groups per register. Tested bit for bit against
//! the generic code, NaN and infinite components included.
//!
//! The table is the generic code's ([`Banded`]): a row holds whole groups of 4, so a chunk of 8
//! whose diagonal lies in its first half (`l mod 8 < 4`) loads 4 entries and zeros (`A = B =
//! D = 0`, what the row would hold for `m > l`).

use core::arch::x86_64::{
    __m128, __m256, __m256i, _mm256_castps256_ps128, _mm256_extractf128_ps, _mm256_mul_ps,
    _mm256_permutevar8x32_ps, _mm256_set1_ps, _mm256_set_m128, _mm256_setr_epi32, _mm256_setr_ps,
    _mm256_setzero_ps, _mm256_sub_ps, _mm_add_ps, _mm_mul_ps, _mm_set1_ps, _mm_setr_ps, _mm_sub_ps,
};

use super::{put, store_head, Banded};
use crate::sse::lanes;

/// `v` as 8 values (written to consecutive memory, the lanes merge into one store).
#[inline]
#[target_feature(enable = "avx2")]
fn lanes8(v: __m256) -> [f32; 8] {
    let (lo, hi) = (
        lanes(_mm256_castps256_ps128(v)),
        lanes(_mm256_extractf128_ps::<1>(v)),
    );
    [lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]]
}

/// `t[at .. at + 8]`, or with `HALF` `t[at .. at + 4]` and four zeros (zeros if out of range,
/// which no caller is).
#[inline]
#[target_feature(enable = "avx2")]
fn load<const HALF: bool>(t: &[f32], at: usize) -> __m256 {
    let row = t.get(at..).unwrap_or(&[]);
    if HALF {
        match row.first_chunk::<4>() {
            Some(a) => _mm256_setr_ps(a[0], a[1], a[2], a[3], 0.0, 0.0, 0.0, 0.0),
            None => _mm256_setzero_ps(),
        }
    } else {
        match row.first_chunk::<8>() {
            Some(a) => _mm256_setr_ps(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]),
            None => _mm256_setzero_ps(),
        }
    }
}

/// `v` into `out[at .. at + 8]` (nothing if that is out of range).
#[inline]
#[target_feature(enable = "avx2")]
fn store(out: &mut [f32], at: usize, v: __m256) {
    put(out, at, lanes8(v));
}

/// The lane selector of `vpermps` that reverses lanes `0 ..= r` into lanes `r ..= 0` (lane
/// `i` takes lane `r − i`; lanes past `r` take lane 0, as the generic code's `saturating_sub`).
const fn reverse_head(r: i32) -> [i32; 8] {
    let mut o = [0; 8];
    let mut i = 0;
    while i < 8 {
        o[i] = if r >= i as i32 { r - i as i32 } else { 0 };
        i += 1;
    }
    o
}

#[inline]
#[target_feature(enable = "avx2")]
fn selector(s: [i32; 8]) -> __m256i {
    _mm256_setr_epi32(s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7])
}

/// `a·b − c·d`, `a·d + c·b` lane by lane: one step of `(C_m + i S_m)·w⁴` with `(b, d) = w⁴`.
#[inline]
#[target_feature(enable = "avx2")]
fn turn(c: __m128, s: __m128, c4: __m128, s4: __m128) -> (__m128, __m128) {
    (
        _mm_sub_ps(_mm_mul_ps(c, c4), _mm_mul_ps(s, s4)),
        _mm_add_ps(_mm_mul_ps(s, c4), _mm_mul_ps(c, s4)),
    )
}

/// The largest band limit [`basis`] runs (its bands are written out up to it).
pub(super) const MAX_L: usize = 24;

/// All `Y_lm`, `l ≤ L ≤ MAX_L`, at `(x, y, z)` into `out`, `C = ⌈(L+1)/8⌉` chunks per row.
/// The caller checks AVX2 and that the table fits (`Banded::<N>::FITS`).
#[target_feature(enable = "avx2")]
pub(super) fn basis<const N: usize, const C: usize>(x: f32, y: f32, z: f32, out: &mut [f32; N]) {
    let zv = _mm256_set1_ps(z);
    let zero = [_mm256_setzero_ps(); C];
    // The two previous rows (slot `l mod 2` holds row `l`) and the chunks of `(C_m, S_m)`.
    let (mut rows, mut cc, mut ss) = ([zero; 2], zero, zero);
    let (ta, tb, td) = (
        &Banded::<N>::A_F32,
        &Banded::<N>::B_F32,
        &Banded::<N>::D_F32,
    );
    let reverse = selector(reverse_head(7));
    // Band `l` (`l mod 8 = R`, table offset `off`), as `Rows::band` of the generic code. A
    // macro, not a function: a `target_feature` function cannot be `inline(always)`, and
    // LLVM did not inline it (the rows then went through memory).
    macro_rules! band {
        ($l:literal, $r:literal, $off:expr) => {{
            let (l, off) = ($l, $off);
            let last = l / 8;
            let [s0, s1] = &mut rows;
            let (cur, prev) = if $r % 2 == 0 { (s0, &*s1) } else { (s1, &*s0) };
            let (Some(&q2l), Some(&q1l), Some(&sl), Some(&cl)) =
                (cur.get(last), prev.get(last), ss.get(last), cc.get(last))
            else {
                return;
            };
            let at = off + 8 * last;
            let (a, b, d) = if $r < 4 {
                (
                    load::<true>(ta, at),
                    load::<true>(tb, at),
                    load::<true>(td, at),
                )
            } else {
                (
                    load::<false>(ta, at),
                    load::<false>(tb, at),
                    load::<false>(td, at),
                )
            };
            let q = _mm256_sub_ps(
                _mm256_mul_ps(_mm256_mul_ps(a, zv), q1l),
                _mm256_sub_ps(_mm256_mul_ps(b, q2l), d),
            );
            // The diagonal chunk's `−m` run first, whole, from the band's first slot (its
            // lanes past the started columns land on slots that the stores below overwrite).
            store(
                out,
                l * l,
                _mm256_permutevar8x32_ps(_mm256_mul_ps(q, sl), selector(reverse_head($r))),
            );
            for j in 0..last {
                let (Some(q2), Some(&q1), Some(&s)) = (cur.get_mut(j), prev.get(j), ss.get(j))
                else {
                    return;
                };
                let (a, b) = (
                    load::<false>(ta, off + 8 * j),
                    load::<false>(tb, off + 8 * j),
                );
                let qj = _mm256_sub_ps(
                    _mm256_mul_ps(_mm256_mul_ps(a, zv), q1),
                    _mm256_mul_ps(b, *q2),
                );
                *q2 = qj;
                store(
                    out,
                    l * l + l - 8 * j - 7,
                    _mm256_permutevar8x32_ps(_mm256_mul_ps(qj, s), reverse),
                );
            }
            if let Some(q2) = cur.get_mut(last) {
                *q2 = q;
            }
            // Indexed, not `iter().zip().take(last)`: as an iterator chain LLVM left this loop
            // rolled, reading the rows back through the stack, from `L = 16` on (2× slower at
            // `L = 24`).
            for j in 0..last {
                if let (Some(&q), Some(&c)) = (cur.get(j), cc.get(j)) {
                    store(out, l * l + l + 8 * j, _mm256_mul_ps(q, c));
                }
            }
            // The last `+m` run whole (spilling into the next band, which overwrites it); the
            // last band's has no room and is stored in part below.
            store(out, l * l + l + 8 * last, _mm256_mul_ps(q, cl));
        }};
    }
    // `(C_m, S_m)` as the generic code forms it: `w, w², w³` written out, then groups of 4,
    // each the previous times `w⁴`.
    let (c2, s2) = (x * x - y * y, x * y + y * x);
    let (c3, s3) = (x * c2 - y * s2, x * s2 + y * c2);
    let (c4, s4) = (x * c3 - y * s3, x * s3 + y * c3);
    let (c4, s4) = (_mm_set1_ps(c4), _mm_set1_ps(s4));
    let (mut cv, mut sv) = (_mm_setr_ps(1.0, x, c2, c3), _mm_setr_ps(0.0, y, s2, s3));
    let lmax = N.isqrt() - 1;
    let mut off = 0;
    // Every band written out with its `l` a literal, so that its chunk count, offsets and
    // loops fold to constants (as a loop over `l`, LLVM leaves the bands' inner loops rolled,
    // with their bounds checks, and the kernel runs 2.6× slower at `L = 8`).
    macro_rules! bands {
        ($($l:literal $r:literal),*) => {$(
            if $l < lmax + 1 {
                if $r == 0 {
                    let (c_lo, s_lo) = (cv, sv);
                    (cv, sv) = turn(cv, sv, c4, s4);
                    if let (Some(c), Some(s)) = (cc.get_mut($l / 8), ss.get_mut($l / 8)) {
                        (*c, *s) = (_mm256_set_m128(cv, c_lo), _mm256_set_m128(sv, s_lo));
                    }
                    (cv, sv) = turn(cv, sv, c4, s4);
                }
                band!($l, $r, off);
                off += 4 * ($l / 4 + 1);
            }
        )*};
    }
    bands!(0 0, 1 1, 2 2, 3 3, 4 4, 5 5, 6 6, 7 7, 8 0, 9 1, 10 2, 11 3, 12 4, 13 5, 14 6, 15 7,
           16 0, 17 1, 18 2, 19 3, 20 4, 21 5, 22 6, 23 7, 24 0);
    // The last band's updates of the offset and of `(C_m, S_m)` are not read.
    let _ = (off, cv, sv);
    // The `+m` tail of the last band: `lmax mod 8 + 1` lanes.
    let (last, hi) = (lmax / 8, lmax % 8);
    let (Some(q), Some(c)) = (rows.get(lmax % 2).and_then(|q| q.get(last)), cc.get(last)) else {
        return;
    };
    let at = lmax * lmax + lmax + 8 * last;
    store_head(out, at, lanes8(_mm256_mul_ps(*q, *c)), hi);
}

#[cfg(test)]
mod tests {
    extern crate std;
    use std::vec::Vec;

    use crate::recurrence::basis_banded;

    /// Unit vectors (none with a zero component), the poles, subnormal distances from them,
    /// vectors off the sphere by a few percent, huge and tiny ones, and NaN and infinite
    /// components: everything the arithmetic can meet.
    fn directions() -> Vec<[f32; 3]> {
        let mut d: Vec<[f32; 3]> = (0..200)
            .map(|j| {
                let t = 0.37 * j as f64;
                let z = (0.71 * t).cos();
                let s = (1.0 - z * z).sqrt() * (1.0 + 0.01 * (j % 5) as f64);
                [(s * t.cos()) as f32, (s * t.sin()) as f32, z as f32]
            })
            .collect();
        d.extend([
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [-0.0, 0.0, 1.0],
            [1e-40, -3e-40, 1.0],
            [3e12, -2e12, 1e12],
            [1e-20, 2e-20, -1e-20],
            [f32::NAN, 0.5, 0.5],
            [0.5, 0.5, f32::NAN],
            [f32::INFINITY, 0.0, 0.5],
        ]);
        d
    }

    fn check<const N: usize, const C4: usize, const C8: usize>() {
        assert!(
            std::is_x86_feature_detected!("avx2"),
            "this test compares the AVX2 copy with the generic code; run it on an AVX2 machine"
        );
        for [x, y, z] in directions() {
            let mut want = [1.0f32; N];
            basis_banded::<f32, N, C4, false>(x, y, z, &mut want);
            let mut got = [2.0f32; N];
            // SAFETY: AVX2 is present (asserted above).
            #[allow(unsafe_code)]
            unsafe {
                super::basis::<N, C8>(x, y, z, &mut got);
            }
            for i in 0..N {
                assert_eq!(
                    got[i].to_bits(),
                    want[i].to_bits(),
                    "N = {N} at {:?}: Y_{i} {} against {}",
                    [x, y, z],
                    got[i],
                    want[i]
                );
            }
        }
    }

    /// Every `l mod 8` as the last band, one to four chunks of 8, and the largest `L`.
    #[test]
    fn the_avx2_copy_matches_the_generic_code_bit_for_bit() {
        check::<{ crate::coeff_count(4) }, 2, 1>();
        check::<{ crate::coeff_count(7) }, 2, 1>();
        check::<{ crate::coeff_count(8) }, 3, 2>();
        check::<{ crate::coeff_count(9) }, 3, 2>();
        check::<{ crate::coeff_count(10) }, 3, 2>();
        check::<{ crate::coeff_count(11) }, 3, 2>();
        check::<{ crate::coeff_count(12) }, 4, 2>();
        check::<{ crate::coeff_count(13) }, 4, 2>();
        check::<{ crate::coeff_count(14) }, 4, 2>();
        check::<{ crate::coeff_count(15) }, 4, 2>();
        check::<{ crate::coeff_count(16) }, 5, 3>();
        check::<{ crate::coeff_count(20) }, 6, 3>();
        check::<{ crate::coeff_count(23) }, 6, 3>();
        check::<{ crate::coeff_count(24) }, 7, 4>();
    }
}
