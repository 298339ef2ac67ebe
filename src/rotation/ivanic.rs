//! The Ivanic–Ruedenberg recurrence (J. Phys. Chem. 100, 6342 (1996), with the errata of
//! J. Phys. Chem. A 102, 9099 (1998)): band `l` of the rotation matrix from band `l − 1` and
//! band 1, a constant number of multiply-adds per entry, no tables beyond `√k` for
//! `k ≤ 2·MAX_L`.
//!
//! With `D¹` the band-1 matrix (in this crate's `(y, z, x)` order, so a plain permutation of
//! `R`'s entries) and `D^{l−1}` the previous band,
//!
//! * `P(i, a, b) = D¹[i][0]·D^{l−1}[a][b]` for `|b| < l`,
//!   `P(i, a, l) = D¹[i][1]·D^{l−1}[a][l−1] − D¹[i][−1]·D^{l−1}[a][1−l]`,
//!   `P(i, a, −l) = D¹[i][1]·D^{l−1}[a][1−l] + D¹[i][−1]·D^{l−1}[a][l−1]`;
//! * `D^l[m][n] = u·U + v·V + w·W` with `U = P(0, m, n)`,
//!   `V = P(1, 1, n) + P(−1, −1, n)` (`m = 0`),
//!   `V = √(1+δ_{m1})·P(1, m−1, n) − (1−δ_{m1})·P(−1, 1−m, n)` (`m > 0`),
//!   `V = (1−δ_{m,−1})·P(1, m+1, n) + √(1+δ_{m,−1})·P(−1, −m−1, n)` (`m < 0`),
//!   `W = P(1, m+1, n) + P(−1, −m−1, n)` (`m > 0`), `W = P(1, m−1, n) − P(−1, 1−m, n)` (`m < 0`);
//! * `u = √((l+m)(l−m)/d)`, `v = ½√((1+δ_{m0})(l+|m|−1)(l+|m|)/d)·(1−2δ_{m0})`,
//!   `w = −½√((l−|m|−1)(l−|m|)/d)·(1−δ_{m0})`, `d = (l+n)(l−n)` for `|n| < l`, `2l(2l−1)`
//!   otherwise.
//!
//! Every factor splits into a part depending on `m` and one on `n`, products of `√k` with
//! `k ≤ 2l`, so a band costs `O(l)` table look-ups and divisions besides its `(2l+1)²` entries.

use crate::recurrence::sqrt_ratio;
use crate::Real;

/// Largest `k` with a stored `√k`: `2·MAX_L`.
const SQRT_LEN: usize = 2 * 64 + 1;

const fn sqrt_table() -> [f64; SQRT_LEN] {
    let mut t = [0.0; SQRT_LEN];
    let mut k = 1;
    while k < SQRT_LEN {
        t[k] = sqrt_ratio(k as u64, 1);
        k += 1;
    }
    t
}

// `static`, not `const`: one copy in memory, never materialised on the stack per use.
static SQRT_F64: [f64; SQRT_LEN] = sqrt_table();
static SQRT_F32: [f32; SQRT_LEN] = {
    let src = sqrt_table();
    let mut t = [0.0f32; SQRT_LEN];
    let mut k = 0;
    while k < SQRT_LEN {
        t[k] = src[k] as f32;
        k += 1;
    }
    t
};

/// `√k` for `k ≤ 2·MAX_L`, correctly rounded in `f64` (and rounded once more for `f32`); 0
/// above (never reached: a checked look-up, so that no caller has a panic path).
#[inline(always)]
pub(crate) fn sqrt_int<T: Real>(k: usize) -> T {
    T::pick(&SQRT_F32, &SQRT_F64)
        .get(k)
        .copied()
        .unwrap_or(T::ZERO)
}

/// Band `l ≥ 2` of the rotation matrix into `cur` (row-major `(2l+1)²`, `cur[(m+l)(2l+1) +
/// n+l]`) from band 1 `d1` (row-major 3×3) and band `l − 1` in `prev` (row-major `(2l−1)²`).
///
/// Each row `m` of `D^l` combines at most five rows `a` of `D^{l−1}` (`a = m`, `m ± 1`,
/// `−m ± 1`), each term `c·P(i, a, n)` with a factor `c` (the `m`-part of `u, v, w`) and a
/// band-1 row `i`. On the interior columns `|n| < l`, `P(i, a, n) = D¹[i][0]·D^{l−1}[a][n]`, so
/// the row is a short linear combination of rows of `D^{l−1}` scaled by the `n`-part
/// `1/√d(n)`: a vectorisable loop. The two edge columns use the `n = ±l` forms of `P`.
pub(crate) fn band<T: Real>(l: usize, d1: &[T; 9], prev: &[T], cur: &mut [T]) {
    // Out-of-contract calls (`l` outside `2..=64`, short buffers) write nothing: one check
    // per band, and from here on every index below is provably in range, so the optimiser
    // removes every bounds check (no panic path, see examples/nopanic).
    if !(2..=(SQRT_LEN - 1) / 2).contains(&l) {
        return;
    }
    let w = 2 * l + 1;
    let wp = 2 * l - 1;
    let li = l as isize;
    let (Some(prev), Some(cur)) = (prev.get(..wp * wp), cur.get_mut(..w * w)) else {
        return;
    };
    // Band-1 row `i` (`D¹[i][−1..=1]`); every call site passes a literal `i`.
    let r1 = |i: isize| -> [T; 3] {
        match i {
            -1 => [d1[0], d1[1], d1[2]],
            0 => [d1[3], d1[4], d1[5]],
            _ => [d1[6], d1[7], d1[8]],
        }
    };
    // Row `a` of `D^{l−1}` (`|a| < l`, so always present; an empty row otherwise).
    let row = |a: isize| -> &[T] {
        prev.chunks_exact(wp)
            .nth((a + li - 1) as usize)
            .unwrap_or(&[])
    };
    // `0 ≤ k ≤ 2l ≤ 128` at every call below (a checked look-up: the optimiser cannot follow
    // that through the isize arithmetic; once per row or column, never per entry).
    let sq = |k: isize| sqrt_int::<T>(k as usize);
    let half = T::HALF;
    // 1/√d(n) for the interior columns n = 1−l..=l−1, and for the edges.
    let mut inv_d = [T::ZERO; SQRT_LEN];
    for (j, v) in inv_d.iter_mut().take(wp).enumerate() {
        let n = j as isize - li + 1;
        *v = T::ONE / (sq(li + n) * sq(li - n));
    }
    let inv_edge = T::ONE / (sq(2 * li) * sq(2 * li - 1));
    for (m, out) in (-li..=li).zip(cur.chunks_exact_mut(w)) {
        let am = m.abs();
        // Terms (band-1 row D¹[i], previous-band row a, factor c); unused slots keep c = 0 on
        // a valid row so that every row runs the same branch-free five-term loop.
        let mut terms = [(r1(0), 0isize, T::ZERO); 5];
        let mut used = 0;
        let mut push = |i: [T; 3], a: isize, c: T| {
            if let Some(t) = terms.get_mut(used) {
                *t = (i, a, c);
            }
            used += 1;
        };
        if am < li {
            push(r1(0), m, sq(li + m) * sq(li - m));
        }
        let v = half * sq(li + am - 1) * sq(li + am);
        match m {
            0 => {
                let v0 = -(sq(2) * v);
                push(r1(1), 1, v0);
                push(r1(-1), -1, v0);
            }
            1 => push(r1(1), 0, v * sq(2)),
            -1 => push(r1(-1), 0, v * sq(2)),
            _ if m > 0 => {
                push(r1(1), m - 1, v);
                push(r1(-1), 1 - m, -v);
            }
            _ => {
                push(r1(1), m + 1, v);
                push(r1(-1), -m - 1, v);
            }
        }
        if m != 0 && am + 1 < li {
            let wf = -half * sq(li - am - 1) * sq(li - am);
            if m > 0 {
                push(r1(1), m + 1, wf);
                push(r1(-1), -m - 1, wf);
            } else {
                push(r1(1), m - 1, wf);
                push(r1(-1), 1 - m, -wf);
            }
        }
        let rows = [
            row(terms[0].1),
            row(terms[1].1),
            row(terms[2].1),
            row(terms[3].1),
            row(terms[4].1),
        ];
        // Edge columns n = −l (first) and n = l (last); `out` has `w ≥ 5` entries.
        let Some((out_lo, rest)) = out.split_first_mut() else {
            continue;
        };
        let Some((out_hi, out_mid)) = rest.split_last_mut() else {
            continue;
        };
        let (mut lo, mut hi) = (T::ZERO, T::ZERO);
        for (&(r, _, c), ra) in terms.iter().zip(&rows) {
            if let (Some(&first), Some(&last)) = (ra.first(), ra.last()) {
                hi += c * (r[2] * last - r[0] * first);
                lo += c * (r[2] * first + r[0] * last);
            }
        }
        *out_lo = lo * inv_edge;
        *out_hi = hi * inv_edge;
        let k: [T; 5] = core::array::from_fn(|t| terms[t].2 * terms[t].0[1]);
        let [ra, rb, rc, rd, re] = rows;
        // Interior columns: one zip over the `wp` entries of every operand, no index.
        let ops = ra.iter().zip(rb).zip(rc).zip(rd).zip(re).zip(&inv_d);
        for (o, (((((&a, &b), &c), &d), &e), &id)) in out_mid.iter_mut().zip(ops) {
            let acc = k[0] * a + k[1] * b + k[2] * c + k[3] * d + k[4] * e;
            *o = acc * id;
        }
    }
}
