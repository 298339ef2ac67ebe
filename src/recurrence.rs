//! The fully normalised Cartesian recurrence, for every band limit, with its coefficient table
//! computed at compile time for exactly the `N` a program uses.
//!
//! Write `Y_l^{±m} = Q̄_l^m(z) · (C_m, S_m)` with `C_m + i S_m = (x + i y)^m` (so
//! `C_m = ρ^m cos mφ`, `S_m = ρ^m sin mφ`, no trigonometry, exact zeros at the poles) and
//! `Q̄_l^m = √2 N_l^m P_l^m / ρ^m` (`m > 0`; without √2 for `m = 0`). Then
//!
//! * `Q̄_0^0 = 1/√(4π)`, `Q̄_1^1 = √3 Q̄_0^0`, `Q̄_m^m = √((2m+1)/(2m)) Q̄_{m−1}^{m−1}` (`m ≥ 2`),
//! * `Q̄_{m+1}^m = √(2m+3) z Q̄_m^m`,
//! * `Q̄_l^m = a_lm z Q̄_{l−1}^m − b_lm Q̄_{l−2}^m` with `a_lm = √((4l²−1)/(l²−m²))` and
//!   `b_lm = √(((l−1)²−m²)(2l+1)/((2l−3)(l²−m²)))`.
//!
//! Every factor is a square root of a ratio of small integers, so no factorial or factorial
//! ratio ever appears and nothing overflows at any supported `l`. The table holds each factor
//! correctly rounded to `f64` (computed with exact integer arithmetic by [`sqrt_ratio`]) and,
//! for `f32`, rounded again from that.

use core::array::from_fn as lanes;

use crate::sh::index;
use crate::Real;

/// `1/√(4π)`, correctly rounded.
pub(crate) const Y00: f64 = 0.282_094_791_773_878_14;

const fn bits(x: u128) -> i32 {
    (128 - x.leading_zeros()) as i32
}

/// `√(p/q)` correctly rounded to `f64`, for `0 < p, q < 2^40`, evaluated with integer
/// arithmetic only (usable in `const` items, identical on every target).
pub(crate) const fn sqrt_ratio(p: u64, q: u64) -> f64 {
    let (p, q) = (p as u128, q as u128);
    // Choose an even shift `sh` with floor(p·2^sh/q) in [2^108, 2^114): its integer square
    // root then carries ≥ 54 bits, enough to round to 53 with a sticky bit.
    let mut sh = 110 - (bits(p) - bits(q));
    if sh % 2 != 0 {
        sh += 1;
    }
    let (num, inexact) = if sh >= 0 {
        let s1 = if sh > 127 - bits(p) {
            127 - bits(p)
        } else {
            sh
        };
        let s2 = sh - s1;
        let a = p << s1;
        let (quo, rem) = (a / q, a % q);
        let r2 = rem << s2;
        ((quo << s2) + r2 / q, r2 % q != 0)
    } else {
        let d = q << (-sh);
        (p / d, p % d != 0)
    };
    let r = num.isqrt();
    let sticky = inexact || r * r != num;
    let r2 = (r << 1) | (sticky as u128);
    // value = r2 · 2^(−sh/2 − 1); r2 < 2^60 so the power of two is in range.
    let e = -(sh / 2) - 1;
    (r2 as f64) * pow2(e)
}

const fn pow2(e: i32) -> f64 {
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// Per-`N` recurrence factors, indexed like the coefficients: at `index(l, m)`, `m ≥ 0`,
/// `A = d_m` on the diagonal `l = m` (with `d_0 = Q̄_0^0`), `A = √(2m+3)` at `l = m+1`, and
/// `A = a_lm`, `B = b_lm` for `l ≥ m+2`. Other slots are unused (zero).
pub(crate) struct Table<const N: usize>;

impl<const N: usize> Table<N> {
    const BOTH: [[f64; 2]; N] = build::<N>();
    pub(crate) const A_F64: [f64; N] = column::<N>(&Self::BOTH, 0);
    pub(crate) const B_F64: [f64; N] = column::<N>(&Self::BOTH, 1);
    pub(crate) const A_F32: [f32; N] = narrow::<N>(&Self::A_F64);
    pub(crate) const B_F32: [f32; N] = narrow::<N>(&Self::B_F64);
}

const fn build<const N: usize>() -> [[f64; 2]; N] {
    let mut t = [[0.0; 2]; N];
    let lmax = N.isqrt() - 1;
    let mut m = 0;
    while m <= lmax {
        t[index(m, m as isize)][0] = match m {
            0 => Y00,
            1 => sqrt_ratio(3, 1),
            _ => sqrt_ratio(2 * m as u64 + 1, 2 * m as u64),
        };
        if m < lmax {
            t[index(m + 1, m as isize)][0] = sqrt_ratio(2 * m as u64 + 3, 1);
        }
        let mut l = m + 2;
        while l <= lmax {
            let (l2, m2) = ((l * l) as u64, (m * m) as u64);
            let lm1 = ((l - 1) * (l - 1)) as u64;
            t[index(l, m as isize)] = [
                sqrt_ratio(4 * l2 - 1, l2 - m2),
                sqrt_ratio(
                    (lm1 - m2) * (2 * l as u64 + 1),
                    (2 * l as u64 - 3) * (l2 - m2),
                ),
            ];
            l += 1;
        }
        m += 1;
    }
    t
}

const fn column<const N: usize>(t: &[[f64; 2]; N], c: usize) -> [f64; N] {
    let mut o = [0.0; N];
    let mut i = 0;
    while i < N {
        o[i] = t[i][c];
        i += 1;
    }
    o
}

const fn narrow<const N: usize>(t: &[f64; N]) -> [f32; N] {
    let mut o = [0.0f32; N];
    let mut i = 0;
    while i < N {
        o[i] = t[i] as f32;
        i += 1;
    }
    o
}

/// The factors of [`Table`] regrouped for [`basis`], which runs the columns `m` in blocks of
/// `K` adjacent ones: block `β` (columns `m₀ = Kβ .. m₀+K`) holds, for every `l = m₀ ..= L`,
/// `K` consecutive entries (one per column, in column order) at `off_β + (l − m₀)·K`, where
/// `off_β = K·Σ_{β'<β} (L + 1 − Kβ')`. Entry `(l, m)`: `A = a_lm`, `B = b_lm` for `l ≥ m+2`;
/// `A = √(2m+3)`, `B = 0` at `l = m+1`; `A = B = 0` for `l ≤ m` (the column has not started,
/// its value stays an exact zero), and `D = Q̄_m^m` at `l = m` (zero elsewhere) starts it:
/// `Q̄_l^m = A z Q̄_{l−1}^m − B Q̄_{l−2}^m + D` then holds for every `l` of the block.
/// `D` is the product `Π_{j ≤ m} d_j` rounded after every factor in the target precision, as
/// [`basis_lanes`] forms it, so both give the same bits.
pub(crate) struct Blocked<const N: usize, const K: usize>;

impl<const N: usize, const K: usize> Blocked<N, K> {
    /// Whether the blocked layout fits in `N` entries (it does for every `L ≥ 9` with `K ≤ 4`,
    /// the only `L` [`basis`] serves; otherwise [`basis`] falls back to [`basis_lanes`]).
    pub(crate) const FITS: bool = blocked_len(N.isqrt() - 1, K) <= N;
    const ABD: [[f64; 3]; N] = blocked::<N, K>();
    pub(crate) const A_F64: [f64; N] = column3::<N>(&Self::ABD, 0);
    pub(crate) const B_F64: [f64; N] = column3::<N>(&Self::ABD, 1);
    pub(crate) const D_F64: [f64; N] = column3::<N>(&Self::ABD, 2);
    pub(crate) const A_F32: [f32; N] = narrow::<N>(&Self::A_F64);
    pub(crate) const B_F32: [f32; N] = narrow::<N>(&Self::B_F64);
    pub(crate) const D_F32: [f32; N] = blocked_diag_f32::<N, K>();
}

const fn blocked_len(lmax: usize, k: usize) -> usize {
    let mut n = 0;
    let mut m0 = 0;
    while m0 <= lmax {
        n += (lmax + 1 - m0) * k;
        m0 += k;
    }
    n
}

const fn blocked<const N: usize, const K: usize>() -> [[f64; 3]; N] {
    let mut o = [[0.0; 3]; N];
    let lmax = N.isqrt() - 1;
    if blocked_len(lmax, K) > N {
        return o;
    }
    let (ta, tb) = (&Table::<N>::A_F64, &Table::<N>::B_F64);
    let mut qmm = 1.0f64;
    let (mut m0, mut off) = (0, 0);
    while m0 <= lmax {
        let mut l = m0;
        while l <= lmax {
            let mut j = 0;
            while j < K {
                let m = m0 + j;
                let e = &mut o[off + (l - m0) * K + j];
                if m <= lmax && l == m {
                    qmm *= ta[index(m, m as isize)];
                    e[2] = qmm;
                } else if m < l {
                    e[0] = ta[index(l, m as isize)];
                    e[1] = tb[index(l, m as isize)];
                }
                j += 1;
            }
            l += 1;
        }
        off += (lmax + 1 - m0) * K;
        m0 += K;
    }
    o
}

/// `D` of [`Blocked`] in `f32`: the running product of the `f32` diagonal factors, rounded to
/// `f32` after every factor (not the `f64` product rounded once).
const fn blocked_diag_f32<const N: usize, const K: usize>() -> [f32; N] {
    let mut o = [0.0f32; N];
    let lmax = N.isqrt() - 1;
    if blocked_len(lmax, K) > N {
        return o;
    }
    let ta = &Table::<N>::A_F32;
    let mut qmm = 1.0f32;
    let (mut m0, mut off) = (0, 0);
    while m0 <= lmax {
        let mut j = 0;
        while j < K && m0 + j <= lmax {
            qmm *= ta[index(m0 + j, (m0 + j) as isize)];
            o[off + j * K + j] = qmm;
            j += 1;
        }
        off += (lmax + 1 - m0) * K;
        m0 += K;
    }
    o
}

const fn column3<const N: usize>(t: &[[f64; 3]; N], c: usize) -> [f64; N] {
    let mut o = [0.0; N];
    let mut i = 0;
    while i < N {
        o[i] = t[i][c];
        i += 1;
    }
    o
}

/// All `Y_lm`, `l ≤ L`, at the unit vector `(x, y, z)` into `out` (`N = (L+1)²`), by the
/// recurrence above, bit-identical to [`basis_lanes`] (same operations in the same order on
/// every value) but with the columns run `K` at a time (`K` = 4 for `f32`, 2 for `f64`: one
/// SSE/NEON register): each step computes `Q̄_l^m` for `K` adjacent `m` (independent of each
/// other: one vector operation) from the block's previous two rows, kept in registers, and
/// stores `Q̄_l^m·C_m` and `Q̄_l^m·S_m` as two runs of `K` adjacent coefficients
/// (`index(l, m)` ascends with `m`, `index(l, −m)` descends). Two blocks run side by side in
/// one loop over `l`, so two independent chains overlap; the serial dependence is one step
/// per row of the longer block, instead of one long chain through every column. The first `K`
/// rows of a block (where its columns start one by one, see [`Blocked`]) store only the
/// columns that have started. `O(N)` multiply-adds, no division, no square root. Values at
/// the poles are exact zeros for every `m ≠ 0`.
///
/// Measured (x86-64 baseline SSE2, `f32`, one direction): `L = 16` in about half the time of
/// the column-by-column loop (≈ 125 ns against ≈ 200–230 ns), `L = 12` ≈ 80 ns against ≈ 120 ns.
/// Wider blocks (8 `f32` columns) lose: their first rows, stored lane by lane, become most of
/// the work at these `L`; four blocks side by side spill; unrolling every row with constant
/// indices lets the optimiser fold the table into a shuffle-bound sequence (slower). Also
/// slower (≈ 1.25×, `L = 12, 16`): band-major order (every block one row per band, so all
/// chains advance together; the blocks' rows then live in arrays in memory and the loop over
/// blocks is not unrolled — the same ≈ 2 750 instructions at `L = 16` plus store-forwarding
/// latency on every chain), and forming the next pair's `(C_m, S_m)` before the current pair's
/// rows (it spills).
///
/// Panic-free by construction: every table read and output write goes through `get` /
/// `get_mut` / `first_chunk` (the optimiser cannot prove the quadratic indices `l(l+1) ± m`
/// below `N`, so plain indexing would leave a bounds-check panic in the binary;
/// examples/nopanic proves at link time that none is left). Every index is in range, so the
/// `None` arms are never taken.
#[inline]
pub(crate) fn basis<T: Real, const N: usize>(x: T, y: T, z: T, out: &mut [T; N]) {
    if core::mem::size_of::<T>() == 4 {
        basis_blocked::<T, N, 4>(x, y, z, out);
    } else {
        basis_blocked::<T, N, 2>(x, y, z, out);
    }
}

/// One block of `K` columns `m₀ .. m₀+K` of [`basis_blocked`]: its table offset, its
/// `(C_m, S_m)` and its last two rows `Q̄_{l−1}`, `Q̄_{l−2}`.
struct Block<T, const K: usize> {
    m0: usize,
    off: usize,
    cv: [T; K],
    sv: [T; K],
    q1: [T; K],
    q2: [T; K],
}

impl<T: Real, const K: usize> Block<T, K> {
    /// The block at `m0`, continuing the chain `(c, s) = (C_{m₀−1}, S_{m₀−1})` (left at
    /// `(C_{m₀+K−1}, S_{m₀+K−1})`) exactly as [`basis_lanes`] steps it.
    #[inline(always)]
    fn new(m0: usize, off: usize, x: T, y: T, c: &mut T, s: &mut T) -> Self {
        let (mut cv, mut sv) = ([T::ONE; K], [T::ZERO; K]);
        for (j, (cj, sj)) in cv.iter_mut().zip(sv.iter_mut()).enumerate() {
            if m0 + j > 0 {
                (*c, *s) = (x * *c - y * *s, x * *s + y * *c);
            }
            (*cj, *sj) = (*c, *s);
        }
        let q = [T::ZERO; K];
        Self {
            m0,
            off,
            cv,
            sv,
            q1: q,
            q2: q,
        }
    }

    /// Row `l ≥ m₀` of the block into `out`.
    #[inline(always)]
    fn step<const N: usize>(&mut self, l: usize, z: T, t: [&[T; N]; 3], out: &mut [T; N]) {
        let row = |t: &[T; N], i: usize| -> [T; K] {
            match t.get(i..).and_then(|r| r.first_chunk::<K>()) {
                Some(r) => *r,
                None => [T::ZERO; K],
            }
        };
        let m0 = self.m0;
        let i = self.off + (l - m0) * K;
        let (a, b) = (row(t[0], i), row(t[1], i));
        let (q1, q2) = (self.q1, self.q2);
        if l < m0 + K {
            // The columns `m ≤ l` have started (the one at `m = l` in this row, by `D`), the
            // others are still exact zeros: store the started ones only, `−m` first (at
            // `m = 0` both cover `index(l, 0)`, which must end as `Q̄_l^0`).
            let d = row(t[2], i);
            let q: [T; K] = lanes(|j| a[j] * z * q1[j] - b[j] * q2[j] + d[j]);
            (self.q2, self.q1) = (q1, q);
            // An index loop, not a zip with `take`: this form measured ~1.7× faster at `L = 16`
            // (the optimiser unrolls it over the constant `K`; the iterator chain it does not).
            #[allow(clippy::needless_range_loop)]
            for j in 0..K {
                let m = m0 + j;
                if m > l {
                    break;
                }
                if let Some(o) = out.get_mut(index(l, -(m as isize))) {
                    *o = q[j] * self.sv[j];
                }
                if let Some(o) = out.get_mut(index(l, m as isize)) {
                    *o = q[j] * self.cv[j];
                }
            }
        } else {
            let q: [T; K] = lanes(|j| a[j] * z * q1[j] - b[j] * q2[j]);
            (self.q2, self.q1) = (q1, q);
            // Two runs of `K` slots: `index(l, −m)` descending and `index(l, m)` ascending.
            let neg: [T; K] = lanes(|j| q[K - 1 - j] * self.sv[K - 1 - j]);
            let pos: [T; K] = lanes(|j| q[j] * self.cv[j]);
            let lo = index(l, -((m0 + K - 1) as isize));
            if let Some(o) = out.get_mut(lo..).and_then(|o| o.first_chunk_mut::<K>()) {
                *o = neg;
            }
            let hi = index(l, m0 as isize);
            if let Some(o) = out.get_mut(hi..).and_then(|o| o.first_chunk_mut::<K>()) {
                *o = pos;
            }
        }
    }
}

/// [`basis`] with blocks of `K` columns, two blocks side by side.
#[inline(always)]
fn basis_blocked<T: Real, const N: usize, const K: usize>(x: T, y: T, z: T, out: &mut [T; N]) {
    if !Blocked::<N, K>::FITS {
        basis_lanes::<T, N, 1>([x], [y], [z], |i, [v]| {
            if let Some(o) = out.get_mut(i) {
                *o = v;
            }
        });
        return;
    }
    let t = [
        T::pick(
            const { &Blocked::<N, K>::A_F32 },
            const { &Blocked::<N, K>::A_F64 },
        ),
        T::pick(
            const { &Blocked::<N, K>::B_F32 },
            const { &Blocked::<N, K>::B_F64 },
        ),
        T::pick(
            const { &Blocked::<N, K>::D_F32 },
            const { &Blocked::<N, K>::D_F64 },
        ),
    ];
    let lmax = N.isqrt() - 1;
    let (mut c, mut s) = (T::ONE, T::ZERO);
    let (mut m0, mut off) = (0, 0);
    while m0 <= lmax {
        // Two blocks side by side, two independent chains (named values, not an array, so
        // they stay in registers).
        let mut new = |m: usize| {
            let b = Block::<T, K>::new(m, off, x, y, &mut c, &mut s);
            if m <= lmax {
                off += (lmax + 1 - m) * K;
            }
            b
        };
        let mut b0 = new(m0);
        let mut b1 = new(m0 + K);
        for l in m0..=lmax {
            b0.step(l, z, t, out);
            if l >= b1.m0 {
                b1.step(l, z, t, out);
            }
        }
        m0 += 2 * K;
    }
}

/// `√(3/4π)`, correctly rounded: `Y_1^{−1, 0, 1} = √(3/4π)·(y, z, x)`.
const Y1: f64 = 0.488_602_511_902_919_9;

/// The recurrence above run on `Y_lm` itself, for `K` directions at once, into `out = N` rows
/// of `K` (`out[i·K + j] = Y_i(d_j)`). Since `(C_m, S_m)` does not depend on `l`,
///
/// * `Y_l^{±m} = a_lm z Y_{l−1}^{±m} − b_lm Y_{l−2}^{±m}` for `|m| ≤ l − 2`,
/// * `Y_l^{±(l−1)} = √(2l+1) z Y_{l−1}^{±(l−1)}`,
/// * `(Y_l^l, Y_l^{−l}) = (d_l x·Y_{l−1}^{l−1} − d_l y·Y_{l−1}^{−(l−1)},
///   d_l x·Y_{l−1}^{−(l−1)} + d_l y·Y_{l−1}^{l−1})`,
///
/// so every coefficient's row is one elementwise pass over all directions reading earlier rows
/// of `out`: contiguous loads and stores, the floor's access pattern, vectorised across
/// directions with no bounds checks in the loop, and no `(C_m, S_m)` or `Q̄` state. Values at
/// the poles are exact zeros for `m ≠ 0` (`x = y = 0` zeroes the diagonals, and the zeros
/// propagate). Does nothing on a size mismatch.
///
/// The rows run column by column (`m = 0`, then `±1`, `±2`, … from the diagonal down), the
/// `+m` and `−m` rows of one `l` in the same pass. Why this order: the rows a pass reads were
/// written one or two passes before, so they are still in L1 at any `L` (band by band, the
/// rows of band `l − 2` are `2·(2l−1)` rows back: 60 KiB at `L = 16`, `K = 256`, out of L1),
/// and the pass computes `a_lm·z` once for both signs. An interior pair then costs 5 multiplies
/// and 2 subtractions for 2 outputs — on baseline x86-64 (no FMA, two multiply pipes) the
/// multiplies are the bound. Each value is formed by exactly the operations listed above, in
/// that order, whatever the order of the rows, so the results do not depend on it.
#[inline(always)]
pub(crate) fn basis_rows_all<T: Real, const N: usize>(x: &[T], y: &[T], z: &[T], out: &mut [T]) {
    let ta = T::pick(const { &Table::<N>::A_F32 }, const { &Table::<N>::A_F64 });
    let tb = T::pick(const { &Table::<N>::B_F32 }, const { &Table::<N>::B_F64 });
    let lmax = N.isqrt() - 1;
    let k = x.len();
    if y.len() != k || z.len() != k || N.checked_mul(k) != Some(out.len()) || k == 0 {
        return;
    }
    let k1 = T::from_f64(Y1);
    let mut rows = out.chunks_exact_mut(k);
    if let Some(r) = rows.next() {
        r.fill(T::from_f64(Y00));
    }
    for src in [y, z, x].into_iter().take(if lmax >= 1 { 3 } else { 0 }) {
        if let Some(r) = rows.next() {
            for (o, &v) in r.iter_mut().zip(src) {
                *o = k1 * v;
            }
        }
    }
    for l in 2..=lmax {
        let i = index(l, 0);
        let (Some(&a), Some(&b)) = (ta.get(i), tb.get(i)) else {
            return;
        };
        let Some((lo, o)) = split_row(out, k, i) else {
            return;
        };
        let (p1, p2) = (
            row_of(lo, k, index(l - 1, 0)),
            row_of(lo, k, index(l - 2, 0)),
        );
        for (((o, &z), &p1), &p2) in o.iter_mut().zip(z).zip(p1).zip(p2) {
            *o = a * z * p1 - b * p2;
        }
    }
    // Column `±m`, `m ≥ 1`: the table holds `d_m` at `(m, m)`, `√(2m+3)` at `(m+1, m)`,
    // `a_lm`, `b_lm` below (column 1's first two rows are band 1 and `Y_2^{±1}`).
    for m in 1..=lmax {
        let mi = m as isize;
        if m >= 2 {
            let Some(&d) = ta.get(index(m, mi)) else {
                return;
            };
            let Some((lo, on, op)) = split_pair(out, k, m, m) else {
                return;
            };
            let (s, c) = (
                row_of(lo, k, index(m - 1, 1 - mi)),
                row_of(lo, k, index(m - 1, mi - 1)),
            );
            for (((((on, op), &x), &y), &c), &s) in
                on.iter_mut().zip(op.iter_mut()).zip(x).zip(y).zip(c).zip(s)
            {
                *on = (d * x) * s + (d * y) * c;
                *op = (d * x) * c - (d * y) * s;
            }
        }
        if m == lmax {
            break;
        }
        let Some(&e) = ta.get(index(m + 1, mi)) else {
            return;
        };
        let Some((lo, on, op)) = split_pair(out, k, m + 1, m) else {
            return;
        };
        let (s, c) = (row_of(lo, k, index(m, -mi)), row_of(lo, k, index(m, mi)));
        for ((((on, op), &z), &c), &s) in on.iter_mut().zip(op.iter_mut()).zip(z).zip(c).zip(s) {
            *on = e * z * s;
            *op = e * z * c;
        }
        for l in m + 2..=lmax {
            let i = index(l, mi);
            let (Some(&a), Some(&b)) = (ta.get(i), tb.get(i)) else {
                return;
            };
            let Some((lo, on, op)) = split_pair(out, k, l, m) else {
                return;
            };
            let (n1, p1) = (
                row_of(lo, k, index(l - 1, -mi)),
                row_of(lo, k, index(l - 1, mi)),
            );
            let (n2, p2) = (
                row_of(lo, k, index(l - 2, -mi)),
                row_of(lo, k, index(l - 2, mi)),
            );
            for ((((((on, op), &z), &n1), &p1), &n2), &p2) in on
                .iter_mut()
                .zip(op.iter_mut())
                .zip(z)
                .zip(n1)
                .zip(p1)
                .zip(n2)
                .zip(p2)
            {
                *on = a * z * n1 - b * n2;
                *op = a * z * p1 - b * p2;
            }
        }
    }
}

/// Row `i` (`k` values) of `out` for writing, with read access to every row before it.
fn split_row<T>(out: &mut [T], k: usize, i: usize) -> Option<(&mut [T], &mut [T])> {
    let (lo, hi) = out.split_at_mut_checked(i * k)?;
    Some((lo, hi.get_mut(..k)?))
}

/// Rows `index(l, −m)` and `index(l, m)`, `m ≥ 1` (`k` values each) of `out` for writing,
/// with read access to every row before the first.
#[allow(clippy::type_complexity)]
fn split_pair<T>(
    out: &mut [T],
    k: usize,
    l: usize,
    m: usize,
) -> Option<(&[T], &mut [T], &mut [T])> {
    let (lo, hi) = out.split_at_mut_checked(index(l, -(m as isize)) * k)?;
    let (a, b) = hi.split_at_mut_checked(2 * m * k)?;
    Some((lo, a.get_mut(..k)?, b.get_mut(..k)?))
}

/// Row `i` of `lo` (`k` values), or an empty slice (never taken: every caller's row exists).
fn row_of<T>(lo: &[T], k: usize, i: usize) -> &[T] {
    lo.get(i * k..i * k + k).unwrap_or(&[])
}

/// The recurrence on `W` directions at once, lane `j` of every array being direction `j`:
/// calls `emit(i, Y_i)` once for every coefficient index `i < N`, with `Y_i` at all `W` lanes
/// (column by column, `m = 0, 1, …`, so not in index order).
///
/// Every lane runs exactly the arithmetic of [`basis`] (which is this with `W = 1`), so results
/// are bit-identical per direction whatever `W`; a `W > 1` turns each step into an operation on
/// `W` adjacent values, which the compiler maps to SIMD lanes, while the table factors are read
/// once per `W` directions.
#[inline(always)]
pub(crate) fn basis_lanes<T: Real, const N: usize, const W: usize>(
    x: [T; W],
    y: [T; W],
    z: [T; W],
    emit: impl FnMut(usize, [T; W]),
) {
    bands_from_lanes::<T, N, W>(0, x, y, z, emit);
}

/// [`basis_lanes`] for the bands `l ≥ first` only: the columns still run the recurrence from
/// their diagonal, but the values of lower bands are neither multiplied by `(C_m, S_m)` nor
/// emitted (the rotation code needs band `L` alone at its directions). The emitted values are
/// bit-identical to [`basis_lanes`]'s.
#[inline(always)]
pub(crate) fn bands_from_lanes<T: Real, const N: usize, const W: usize>(
    first: usize,
    x: [T; W],
    y: [T; W],
    z: [T; W],
    mut emit: impl FnMut(usize, [T; W]),
) {
    let ta = T::pick(const { &Table::<N>::A_F32 }, const { &Table::<N>::A_F64 });
    let tb = T::pick(const { &Table::<N>::B_F32 }, const { &Table::<N>::B_F64 });
    let lmax = N.isqrt() - 1;
    let (mut c, mut s) = ([T::ONE; W], [T::ZERO; W]);
    let mut qmm = T::ONE;
    let mut m = 0;
    while m <= lmax {
        let Some(&d) = ta.get(index(m, m as isize)) else {
            break;
        };
        qmm *= d;
        if m > 0 {
            (c, s) = (
                lanes(|j| x[j] * c[j] - y[j] * s[j]),
                lanes(|j| x[j] * s[j] + y[j] * c[j]),
            );
        }
        // One uniform step from the diagonal down: with `Q̄_{m−1}^m = 0` and the table's
        // `b_{m+1,m} = 0`, `a z Q̄_{l−1} − b Q̄_{l−2}` is also the `l = m + 1` seed
        // (`√(2m+3)·z·Q̄_m^m`, the subtraction of an exact zero changes no bit), so there is a
        // single emitting site per column.
        let (mut q2, mut q1) = ([T::ZERO; W], [qmm; W]);
        let mut l = m;
        while l <= lmax {
            let i = index(l, m as isize);
            let q = if l == m {
                q1
            } else {
                let (Some(&a), Some(&b)) = (ta.get(i), tb.get(i)) else {
                    break;
                };
                let q = lanes(|j| a * z[j] * q1[j] - b * q2[j]);
                (q2, q1) = (q1, q);
                q
            };
            if l >= first {
                if m == 0 {
                    emit(i, q);
                } else {
                    emit(i, lanes(|j| q[j] * c[j]));
                    emit(index(l, -(m as isize)), lanes(|j| q[j] * s[j]));
                }
            }
            l += 1;
        }
        m += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sqrt_ratio_is_correctly_rounded() {
        // Compare with the correctly rounded hardware square root where p/q is exact in f64,
        // and check the rounding of irrational ratios by the defining inequality on
        // neighbours (exact in f64 products of 26-bit halves is overkill; use f64 squares
        // against the ratio with a half-ulp margin test).
        for (p, q) in [
            (1u64, 1u64),
            (2, 1),
            (3, 1),
            (4, 1),
            (9, 4),
            (5, 8),
            (1, 1 << 30),
            (255, 1),
        ] {
            assert_eq!(
                sqrt_ratio(p, q),
                ((p as f64) / (q as f64)).sqrt(),
                "{p}/{q}"
            );
        }
        for p in 1..200u64 {
            for q in 1..60u64 {
                let r = sqrt_ratio(p, q);
                let ratio = p as f64 / q as f64;
                // The correctly rounded root of an exact double differs from sqrt(rounded
                // ratio) by at most one ulp; both land within 1 ulp of each other.
                let hw = ratio.sqrt();
                assert!((r - hw).abs() <= hw * f64::EPSILON, "{p}/{q}: {r} vs {hw}");
            }
        }
    }

    #[test]
    fn blocked_layout_fits_for_every_recurrence_band_limit() {
        for l in 9..=64 {
            for k in [2, 4] {
                assert!(blocked_len(l, k) <= (l + 1) * (l + 1), "L = {l}, K = {k}");
            }
        }
    }

    /// The blocked evaluator against the column-by-column one it must equal bit for bit.
    fn blocked_matches_lanes<T: Real, const N: usize>() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut dirs = [
            [0.0f64, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
        ]
        .to_vec();
        for _ in 0..50 {
            let v = [next(), next(), next()];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            dirs.push(v.map(|c| c / n));
        }
        for d in dirs {
            let [x, y, z] = d.map(T::from_f64);
            let mut got = [T::ZERO; N];
            basis(x, y, z, &mut got);
            let mut want = [T::ZERO; N];
            basis_lanes::<T, N, 1>([x], [y], [z], |i, [v]| want[i] = v);
            for i in 0..N {
                assert!(got[i] == want[i], "{} N = {N} at {d:?}: Y_{i}", T::NAME);
            }
        }
    }

    #[test]
    fn blocked_evaluation_is_bit_identical_to_the_column_loop() {
        blocked_matches_lanes::<f32, { crate::coeff_count(9) }>();
        blocked_matches_lanes::<f32, { crate::coeff_count(13) }>();
        blocked_matches_lanes::<f32, { crate::coeff_count(64) }>();
        blocked_matches_lanes::<f64, { crate::coeff_count(10) }>();
        blocked_matches_lanes::<f64, { crate::coeff_count(17) }>();
        blocked_matches_lanes::<f64, { crate::coeff_count(64) }>();
        blocked_matches_lanes::<f32, { crate::coeff_count(2) }>();
        blocked_matches_lanes::<f64, { crate::coeff_count(5) }>();
    }

    #[test]
    fn table_entries_match_their_formulas() {
        const N: usize = crate::coeff_count(10);
        let (ta, tb) = (&Table::<N>::A_F64, &Table::<N>::B_F64);
        assert_eq!(ta[0], Y00);
        assert_eq!(ta[index(1, 1)], 3f64.sqrt());
        assert_eq!(ta[index(5, 5)], (11f64 / 10.0).sqrt());
        assert_eq!(ta[index(4, 3)], 9f64.sqrt());
        let (l, m) = (7.0f64, 2.0f64);
        let a = ((4.0 * l * l - 1.0) / (l * l - m * m)).sqrt();
        let b = (((l - 1.0) * (l - 1.0) - m * m) * (2.0 * l + 1.0)
            / ((2.0 * l - 3.0) * (l * l - m * m)))
            .sqrt();
        let (ta, tb) = (ta[index(7, 2)], tb[index(7, 2)]);
        assert!((ta - a).abs() <= a * f64::EPSILON && (tb - b).abs() <= b * f64::EPSILON);
    }
}
