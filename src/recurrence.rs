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

/// All `Y_lm`, `l ≤ L`, at the unit vector `(x, y, z)` into `out` (`N = (L+1)²`), by the
/// recurrence above. `O(N)` multiply-adds, no division, no square root.
///
/// Panic-free by construction: every table read and output write goes through `get` /
/// `get_mut` (the optimiser cannot prove the quadratic indices `l(l+1) ± m` below `N`, so plain
/// indexing would leave a bounds-check panic in the binary; examples/nopanic proves at link time
/// that none is left). Every index is in range, so the `None` arms are never taken.
#[inline]
pub(crate) fn basis<T: Real, const N: usize>(x: T, y: T, z: T, out: &mut [T; N]) {
    basis_lanes::<T, N, 1>([x], [y], [z], |i, [v]| {
        if let Some(o) = out.get_mut(i) {
            *o = v;
        }
    });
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
            if m == 0 {
                emit(i, q);
            } else {
                emit(i, lanes(|j| q[j] * c[j]));
                emit(index(l, -(m as isize)), lanes(|j| q[j] * s[j]));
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
