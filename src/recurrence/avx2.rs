//! [`basis_banded`](super::basis_banded) for `f32` in AVX2 registers, for `9 ≤ L ≤ 24`, and
//! with `HOM` (the homogeneous form of [`basis_homogeneous`](super::basis_homogeneous)) for
//! `5 ≤ L ≤ 8`: chunks of 8 columns instead of 4, the same operations lane by lane, so the
//! same bits.
//!
//! Why: the banded recurrence spends five multiplies per chunk of a band (`A·z`, `·Q̄_{l−1}`,
//! `B·Q̄_{l−2}`, `·C_m`, `·S_m`; six with `HOM`), and 8-column chunks nearly halve the chunks
//! (`L = 16`: 27 chunk-bands of 8 against 45 of 4). Measured against the generic code (one
//! direction, alternating windows in one process, median per `L`): 0.74–0.84× its time at
//! `L = 5 … 8` (four runs, one of them disturbed: 0.86–1.0), and at `L = 9 … 24` 0.25–0.56×
//! already in the first version of this kernel, which stored each run as eight lanes; its
//! whole-register stores since take 0.79–0.90× of that version's time at `L = 9, 12, 16, 24`
//! (five runs). From `L = 28` its rows no longer fit in the 16 registers and it took twice the
//! time.
//!
//! Why hand-written: the generic code compiled for AVX with `[f32; 8]` chunks came out slower
//! at `L = 6 … 12` (LLVM's SLP vectoriser left bands in scalar code, or built each
//! lane-reversed store from several shuffles). Here a chunk is one register and a
//! lane-reversed chunk one `vpermps` (AVX2: AVX alone has no permute across the two halves).
//! Every band is written out with its `l` a literal, so that chunk counts, table offsets and
//! inner loops fold to constants (as a loop over `l`, LLVM kept the inner loops and their
//! bounds checks, 2.6× slower at `L = 8`), and each band is a macro, not a function (a
//! `target_feature` function cannot be `inline(always)`, LLVM did not inline it, and the rows
//! went through memory: 2.4× slower). Each run of 8 is one unaligned store of the register: as
//! eight lanes, LLVM merged the overlapping runs into blends (the `+m` run of one band spills
//! into the next) or stored lanes one by one.
//!
//! Identical results: every lane computes `(A·z)·Q̄_{l−1} − (B·Q̄_{l−2} − D)` (with `HOM`,
//! `(A·z)·Q̄_{l−1} − ((B·w)·Q̄_{l−2} − D)`, `w = z² + (x² + y²)`; no `D` term below the
//! diagonal's chunk) and the products `Q̄·C_m`, `Q̄·S_m`, in the generic code's order, and
//! `(C_m, S_m)` comes in groups of 4 along the generic code's chain of `w⁴` steps, two groups
//! per register. Where the generic code starts a group of 4 from zero rows (band `8j + 4`),
//! the rows it reads here have their last 4 lanes set to `+0` (otherwise a zero came out with
//! the other sign at `z = −0`, `Y_5^{−4}` for one). Tested bit for bit against the generic
//! code, NaN and infinite components included.
//!
//! With `HOM`, bands 0 and 1 are `basis_l1`'s, as in the generic path, and the chain of bands
//! starts earlier. The generic code forms every band alike, so `Q̄_0` and `Q̄_1` wait for `w`
//! through the products `(B·w)·Q̄_{−1}` of their zero lanes (they cannot be folded: `0·w` is NaN
//! for an infinite `w`). In the first two bands of a chunk (`l = 8j, 8j + 1`) every `B` is 0 and
//! the row `Q̄_{l−2}` is the initial zero row, so `(B·w)·Q̄_{l−2} = +0` for every finite `w`
//! and the kernel takes `+0 − D`; in the first, `A = 0` too and the generic code's value is
//! `D` in the diagonal's lane and `0` with the sign of `z` elsewhere, two logical operations on
//! `z`. Where `w` is not finite (a component infinite or NaN, or `|d|` past `1.8e19`), the
//! generic code is NaN in every lane from band 0 on; the kernel subtracts `p = w − w` (`+0` for
//! finite `w`, and `x − (+0) = x` for every `x` but NaN) from `A·z` in band 2 and from the
//! first band of every further chunk, so its bands `l ≥ 2` are NaN there too (tested). The
//! same changes made in the generic code left LLVM spilling its rows (3× slower at `L = 8`);
//! written for 4-column AVX registers they took 0.83–0.88× the generic code's time at `L = 8`,
//! and this 8-column form 0.86–0.93× that.
//!
//! The table is the generic code's ([`Banded`]): a row holds whole groups of 4, so a chunk of 8
//! whose diagonal lies in its first half (`l mod 8 < 4`) loads 4 entries and zeros (`A = B =
//! D = 0`, what the row would hold for `m > l`).

use core::arch::x86_64::{
    __m128, __m256, __m256i, _mm256_and_ps, _mm256_castps256_ps128, _mm256_castsi256_ps,
    _mm256_extractf128_ps, _mm256_mul_ps, _mm256_or_ps, _mm256_permutevar8x32_ps, _mm256_set1_ps,
    _mm256_set_m128, _mm256_setr_epi32, _mm256_setr_ps, _mm256_setzero_ps, _mm256_storeu_ps,
    _mm256_sub_ps, _mm_add_ps, _mm_mul_ps, _mm_set1_ps, _mm_setr_ps, _mm_sub_ps,
};

use super::{store_head, Banded};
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
    if let Some(o) = out.get_mut(at..).and_then(|o| o.first_chunk_mut::<8>()) {
        // SAFETY: `o` is an exclusive reference to 8 `f32`s, the 32 bytes the unaligned store
        // writes. (The safe form, eight lanes stored, is slower: see the module docs.)
        #[allow(unsafe_code)]
        unsafe {
            _mm256_storeu_ps(o.as_mut_ptr(), v);
        }
    }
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

/// All `Y_lm`, `l ≤ L ≤ MAX_L`, at `(x, y, z)` into `out`, `C = ⌈(L+1)/8⌉` chunks per row;
/// with `HOM` the homogeneous form, bands 0 and 1 from `basis_l1` as in the generic code. The
/// caller checks AVX2 and that the table fits (`Banded::<N>::FITS`).
#[target_feature(enable = "avx2")]
pub(super) fn basis<const N: usize, const C: usize, const HOM: bool>(
    x: f32,
    y: f32,
    z: f32,
    out: &mut [f32; N],
) {
    if HOM {
        if let Some(o) = out.first_chunk_mut::<4>() {
            crate::generated::eval::basis_l1(x, y, z, o);
        }
    }
    let zv = _mm256_set1_ps(z);
    // For `HOM` only (without it the generic code's `w` is 1, `B·1` is `B`, and `bw` returns
    // `B`): `w = z² + (x² + y²)`, `p = w − w` (`+0`, or NaN where `w` is not finite) and `0`
    // with the sign of `z` in all lanes but the first (see the module docs).
    let wv = _mm256_set1_ps(z * z + (x * x + y * y));
    let p = _mm256_sub_ps(wv, wv);
    let signs = _mm256_and_ps(
        zv,
        _mm256_setr_ps(0.0, -0.0, -0.0, -0.0, -0.0, -0.0, -0.0, -0.0),
    );
    let bw = |b: __m256| if HOM { _mm256_mul_ps(b, wv) } else { b };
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
        ($l:literal, $r:literal, $off:expr) => {'band: {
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
            let q = match $r {
                // With `HOM`, a chunk's first band: `(A·z)·Q̄_{l−1} − ((B·w)·Q̄_{l−2} − D)` with
                // `A = B = 0` and zero rows, `D` or `0` with the sign of `z` (NaN from `p`).
                0 if HOM => {
                    let q = _mm256_or_ps(signs, d);
                    if $l == 0 {
                        q
                    } else {
                        _mm256_sub_ps(q, p)
                    }
                }
                // Its second: `B = 0` and a zero row `Q̄_{l−2}`, so `(B·w)·Q̄_{l−2} = +0`.
                1 if HOM => _mm256_sub_ps(
                    _mm256_mul_ps(_mm256_mul_ps(a, zv), q1l),
                    _mm256_sub_ps(_mm256_setzero_ps(), d),
                ),
                _ => {
                    let az = _mm256_mul_ps(a, zv);
                    let az = if HOM && $l == 2 { _mm256_sub_ps(az, p) } else { az };
                    _mm256_sub_ps(
                        _mm256_mul_ps(az, q1l),
                        _mm256_sub_ps(_mm256_mul_ps(bw(b), q2l), d),
                    )
                }
            };
            // The rows of bands `8j + 2` and `8j + 3` with their last 4 lanes `+0`: bands
            // `8j + 4` and `8j + 5` read them where the generic code starts a fresh group of 4
            // from its zero rows (otherwise a zero could come out with the other sign, as
            // `Y_5^{−4}` did at `z = −0`).
            let q = if $r == 2 || $r == 3 {
                _mm256_and_ps(q, _mm256_castsi256_ps(_mm256_setr_epi32(-1, -1, -1, -1, 0, 0, 0, 0)))
            } else {
                q
            };
            // With `HOM`, bands 0 and 1 are `basis_l1`'s (written above).
            if HOM && $l < 2 {
                if let Some(q2) = cur.get_mut(last) {
                    *q2 = q;
                }
                break 'band;
            }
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
                    _mm256_mul_ps(bw(b), *q2),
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

    use crate::recurrence::{basis_banded, homogeneous_banded};

    /// Unit vectors (none with a zero component), vectors off the sphere by a few percent, the
    /// poles and the equator with either sign of zero, subnormal, tiny and huge components
    /// (`x² + y² + z²` still finite, even subnormal), then the inputs where it is not: NaN and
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

    /// The generic code (with `HOM`, the path `basis_homogeneous` takes without AVX2: bands 0
    /// and 1 from `basis_l1`) and the AVX2 copy at `d`.
    fn both<const N: usize, const C4: usize, const C8: usize, const HOM: bool>(
        [x, y, z]: [f32; 3],
    ) -> ([f32; N], [f32; N]) {
        let mut want = [1.0f32; N];
        if HOM {
            homogeneous_banded::<f32, N, C4>(x, y, z, &mut want);
        } else {
            basis_banded::<f32, N, C4, false>(x, y, z, &mut want);
        }
        let mut got = [2.0f32; N];
        // SAFETY: AVX2 is present (the callers assert it with `need_avx2`).
        #[allow(unsafe_code)]
        unsafe {
            super::basis::<N, C8, HOM>(x, y, z, &mut got);
        }
        (want, got)
    }

    fn need_avx2() {
        assert!(
            std::is_x86_feature_detected!("avx2"),
            "this test compares the AVX2 copy with the generic code; run it on an AVX2 machine"
        );
    }

    fn same_bits<const N: usize>(d: [f32; 3], (want, got): ([f32; N], [f32; N])) {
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

    fn check<const N: usize, const C4: usize, const C8: usize>() {
        need_avx2();
        let (finite, not_finite) = directions();
        for d in finite.into_iter().chain(not_finite) {
            same_bits(d, both::<N, C4, C8, false>(d));
        }
    }

    /// With `HOM`: the same bits wherever `x² + y² + z²` is finite, and NaN in every band
    /// `l ≥ 2` in both where it is not (bands 0 and 1 are `basis_l1`'s in both).
    fn check_homogeneous<const N: usize, const C4: usize, const C8: usize>() {
        need_avx2();
        let (finite, not_finite) = directions();
        for d in finite {
            same_bits(d, both::<N, C4, C8, true>(d));
        }
        for d in not_finite {
            let (want, got) = both::<N, C4, C8, true>(d);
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

    /// The band limits `basis_homogeneous` serves (`L = 5 … 8`; at `L = 8` the second chunk's
    /// first band), and `L = 9, 10` for that chunk's second and third bands.
    #[test]
    fn the_homogeneous_avx2_copy_matches_the_generic_code_where_the_norm_is_finite() {
        check_homogeneous::<{ crate::coeff_count(5) }, 2, 1>();
        check_homogeneous::<{ crate::coeff_count(6) }, 2, 1>();
        check_homogeneous::<{ crate::coeff_count(7) }, 2, 1>();
        check_homogeneous::<{ crate::coeff_count(8) }, 3, 2>();
        check_homogeneous::<{ crate::coeff_count(9) }, 3, 2>();
        check_homogeneous::<{ crate::coeff_count(10) }, 3, 2>();
    }
}
