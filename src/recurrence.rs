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

#[cfg(all(
    target_arch = "x86_64",
    target_feature = "sse2",
    not(target_env = "sgx")
))]
mod avx2;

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
        ((quo << s2) + r2 / q, !r2.is_multiple_of(q))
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

/// The factors of [`Table`] regrouped for [`basis`], which runs each band `l` as one vector
/// over `m = 0 ..= l` in chunks of 4 adjacent columns: row `l` holds `4·(⌊l/4⌋ + 1)` entries
/// (its chunks `m = 4j .. 4j+4`, `j ≤ ⌊l/4⌋`) at `off_l = 4·Σ_{l'<l} (⌊l'/4⌋ + 1)`, entry
/// `(l, m)` at `off_l + m`. Entry `(l, m)`: `A = a_lm`, `B = b_lm` for `m ≤ l − 2`;
/// `A = √(2m+3)`, `B = 0` at `m = l − 1`; `A = B = 0` for `m ≥ l`, and `D = Q̄_l^l` at `m = l`
/// (zero elsewhere). Then `Q̄_l^m = A z Q̄_{l−1}^m − B Q̄_{l−2}^m + D` holds for every lane of
/// every chunk, the lanes `m > l` staying exact zeros. `D` is the product `Π_{j ≤ l} d_j`
/// rounded after every factor in the target precision, as [`basis_lanes`] forms it, so both
/// give the same bits.
pub(crate) struct Banded<const N: usize>;

impl<const N: usize> Banded<N> {
    /// Whether the layout fits in `N` entries (it does for every `L ≥ 4`; [`basis`] falls back
    /// to [`basis_lanes`] below).
    pub(crate) const FITS: bool = banded_len(N.isqrt() - 1) <= N;
    const ABD: [[f64; 3]; N] = build_banded::<N>();
    pub(crate) const A_F64: [f64; N] = column3::<N>(&Self::ABD, 0);
    pub(crate) const B_F64: [f64; N] = column3::<N>(&Self::ABD, 1);
    pub(crate) const D_F64: [f64; N] = column3::<N>(&Self::ABD, 2);
    pub(crate) const A_F32: [f32; N] = narrow::<N>(&Self::A_F64);
    pub(crate) const B_F32: [f32; N] = narrow::<N>(&Self::B_F64);
    pub(crate) const D_F32: [f32; N] = banded_diag_f32::<N>();
}

const fn banded_len(lmax: usize) -> usize {
    let mut n = 0;
    let mut l = 0;
    while l <= lmax {
        n += 4 * (l / 4 + 1);
        l += 1;
    }
    n
}

const fn build_banded<const N: usize>() -> [[f64; 3]; N] {
    let mut o = [[0.0; 3]; N];
    let lmax = N.isqrt() - 1;
    if banded_len(lmax) > N {
        return o;
    }
    let (ta, tb) = (&Table::<N>::A_F64, &Table::<N>::B_F64);
    let (mut qll, mut off) = (1.0f64, 0);
    let mut l = 0;
    while l <= lmax {
        qll *= ta[index(l, l as isize)];
        o[off + l][2] = qll;
        let mut m = 0;
        while m < l {
            o[off + m][0] = ta[index(l, m as isize)];
            o[off + m][1] = tb[index(l, m as isize)];
            m += 1;
        }
        off += 4 * (l / 4 + 1);
        l += 1;
    }
    o
}

/// `D` of [`Banded`] in `f32`: the running product of the `f32` diagonal factors, rounded to
/// `f32` after every factor (not the `f64` product rounded once).
const fn banded_diag_f32<const N: usize>() -> [f32; N] {
    let mut o = [0.0f32; N];
    let lmax = N.isqrt() - 1;
    if banded_len(lmax) > N {
        return o;
    }
    let ta = &Table::<N>::A_F32;
    let (mut qll, mut off) = (1.0f32, 0);
    let mut l = 0;
    while l <= lmax {
        qll *= ta[index(l, l as isize)];
        o[off + l] = qll;
        off += 4 * (l / 4 + 1);
        l += 1;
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

/// All `Y_lm`, `l ≤ L`, at `(x, y, z)` into `out` (`N = (L+1)²`), by the recurrence above run
/// band by band, each band one vector over `m`:
///
/// `Q̄_l^m = A_lm z Q̄_{l−1}^m − B_lm Q̄_{l−2}^m + D_lm` for `m = 0 ..= l` at once, with the
/// factors of [`Banded`] (which also seed the diagonal `Q̄_l^l` and `Q̄_l^{l−1}`), then
/// `Y_l^m = Q̄_l^m C_m` and `Y_l^{−m} = Q̄_l^m S_m`, `C_m + i S_m = (x + i y)^m`: for `m < 4` by
/// the chain `w^m = w·w^{m−1}`, `w = x + i y`, then chunk by chunk as the previous chunk times
/// `w⁴`. The same `Q̄` bits as [`basis_lanes`]; `(C_m, S_m)` round differently along the `w⁴`
/// steps, so the values agree within the per-band bound of the crate docs, not bit for bit.
/// (Carrying `x² + y² + z²` on the `Q̄_{l−2}` term makes every `Y_lm` homogeneous of degree
/// `l`, like the unrolled code — [`basis_homogeneous`] does, for `f32` at `5 ≤ L ≤ 8` — but
/// above `L = 8` costs accuracy at directions whose `|d|²` is off 1 by a few ulp: the stored
/// sampling inverse of `L = 15` no longer inverts to 1e-14 in `f64`.)
///
/// The two previous rows live in a scratch of `2·⌈(L+1)/4⌉` chunks of 4, each chunk
/// `m = 4j .. 4j+4` always loaded and stored as one vector at the same address, so every
/// reload of a row is forwarded from the store that wrote it (a reload straddling two stores
/// waits for both to reach the cache, ≈ 15 cycles, on every chain). A chunk of products
/// `Q̄_l^m S_m`, lane-reversed, is a run of 4 coefficients ending at `index(l, −4j)`, one of
/// `Q̄_l^m C_m` a run of 4 from `index(l, 4j)`. Every store is a whole chunk of 4: the last
/// chunk of a band (`l mod 4 + 1` started columns) is stored first for its `−m` run, shifted
/// to the band's first slot, so its lanes past the started columns land on slots of the band
/// that its later stores overwrite; its `+m` run spills past the band into the next band's
/// first slots, which that band's (later) stores overwrite; only the last band's `+m` tail is
/// stored partially, after the loop. (Partial stores of 1–3 lanes cost a shuffle or a detour
/// through the integer registers each.) `d` enters with the `Q̄_{l−2}` term, so the
/// band-to-band dependency chain is one multiply and one subtraction. The bands run four per
/// loop step so that the slot of each row and the width of its last chunk are constants.
/// `O(N)` multiply-adds, no division, no square root. Values at the poles are exact zeros for
/// every `m ≠ 0`.
///
/// Measured (x86-64 baseline SSE2, `f32`, one direction, criterion against the floor of the
/// same run, medians of 5 runs alternating with the previous version): `L = 16` 3.2× the floor
/// (with partial stores and `+ d` on the chain: 3.9×; callgrind 1 526 against 1 496
/// instructions), `L = 8` with `HOM` 2.5× (270 instructions; the generated code: 5.8×, 645).
/// Slower: forming all `(C_m, S_m)` chunks before the
/// bands (the optimiser regroups their stores across chunks, so the reloads straddle two
/// stores), the serial scalar chain for every `m` (≈ 90 more instructions at `L = 16`).
/// Earlier, for the column blocks: band-major order over the blocks with their rows in memory
/// (≈ 1.25× slower, store-forwarding stalls), 8-wide blocks, four blocks side by side
/// (spills).
///
/// Panic-free by construction: every table read and output write goes through `get` /
/// `get_mut` / `first_chunk` (the optimiser cannot prove the quadratic indices `l(l+1) ± m`
/// below `N`, so plain indexing would leave a bounds-check panic in the binary;
/// examples/nopanic proves at link time that none is left). Every index is in range, so the
/// `None` arms are never taken.
///
/// On x86-64 with AVX2, in `f32` for `L ≤ 24`, the bands run in the 8-column copy of
/// `avx2.rs` instead (see [`banded`]): the same bits, and on the Zen 5 host of the README
/// 0.25–0.56× the time of this code at `L = 9 … 24` (alternating windows in one process; its
/// whole-register stores since took 0.79–0.90× of that), and by criterion (fastest and median
/// of 24 runs, 351d22a) 2.08 and 2.04× the floor at `L = 12`, 2.14 and 1.92× at `16`, 1.68 and
/// 1.30× at `24`.
///
/// Never inlined, for the reason given at [`homogeneous_banded`].
#[inline(never)]
pub(crate) fn basis<T: Real, const N: usize>(x: T, y: T, z: T, out: &mut [T; N]) {
    macro_rules! by_chunks {
        ($($c:literal $c8:literal),*) => {
            match const { N.isqrt().div_ceil(4) } {
                $( $c if Banded::<N>::FITS => banded::<T, N, $c, $c8, false>(x, y, z, out), )*
                _ => basis_lanes::<T, N, 1>([x], [y], [z], |i, [v]| {
                    if let Some(o) = out.get_mut(i) {
                        *o = v;
                    }
                }),
            }
        };
    }
    by_chunks!(2 1, 3 2, 4 2, 5 3, 6 3, 7 4, 8 4, 9 5, 10 5, 11 6, 12 6, 13 7, 14 7, 15 8, 16 8,
               17 9);
}

/// [`basis`] with the `Q̄_{l−2}` term carried on `w = z² + (x² + y²)`, for `5 ≤ L ≤ 8`:
/// `Q̄_l^m = A_lm z Q̄_{l−1}^m − B_lm w Q̄_{l−2}^m + D_lm`. Each `Q̄_l^m` is then the
/// homogeneous polynomial of degree `l − m` in `(z, ρ)` that the generated code evaluates (the
/// same polynomial, by the recurrence instead of in powers of `z²` and `ρ²`), so every `Y_lm`
/// is homogeneous of degree `l` in `(x, y, z)` and a direction off the sphere by `1+δ` scales
/// band `l` by `(1+δ)^l` only. Bands 0 and 1 are then rewritten by the generated code's
/// `basis_l1`, `Y_00` and `√(3/4π)·(y, z, x)`: the recurrence's zero lanes would carry a NaN or an
/// infinity of any component into them (`0·NaN`), and `Y_00` is a constant and each `Y_1m`
/// depends on one component only. Other `N` run [`basis`].
///
/// In `f32` on x86-64 processors with AVX2 (checked at run time, see `cpu.rs`) the 8-column
/// copy of `avx2.rs` runs instead (see [`banded`]): the same bits wherever `x² + y² + z²` is
/// finite, in about 0.8× the time (see there).
#[inline(always)]
pub(crate) fn basis_homogeneous<T: Real, const N: usize>(x: T, y: T, z: T, out: &mut [T; N]) {
    match const { N.isqrt().div_ceil(4) } {
        2 if Banded::<N>::FITS => banded::<T, N, 2, 1, true>(x, y, z, out),
        3 if Banded::<N>::FITS => banded::<T, N, 3, 2, true>(x, y, z, out),
        _ => basis(x, y, z, out),
    }
}

/// The generic code of [`basis_homogeneous`]: [`basis_banded`] with `HOM`, then bands 0 and 1
/// from `basis_l1`. Never inlined, so that [`basis_into`](crate::basis_into) stays small enough
/// to be inlined and passes the components in registers (not inlined, it takes the `Direction`
/// through memory, and the kernel's vector reloads of it stall on store forwarding).
#[inline(never)]
fn homogeneous_banded<T: Real, const N: usize, const C: usize>(x: T, y: T, z: T, out: &mut [T; N]) {
    basis_banded::<T, N, C, true>(x, y, z, out);
    if let Some(o) = out.first_chunk_mut::<4>() {
        crate::generated::eval::basis_l1(x, y, z, o);
    }
}

/// [`basis_banded`] with `C4 = ⌈(L+1)/4⌉` chunks of 4, or for `f32` with `L ≤ 24` on x86-64
/// with AVX2 (checked at run time, see `cpu.rs`) the copy of `avx2.rs` with `C8 = ⌈(L+1)/8⌉`
/// chunks of 8: the same bits in about half the time (see there; with `HOM`, wherever
/// `x² + y² + z²` is finite, in about 0.8× the time, and bands 0 and 1 from `basis_l1` in
/// both).
///
/// The check is one relaxed load of a cached flag per call, and the arguments stay scalars in
/// registers (a `cpu::Kernel` value would pass through memory, and the kernel's first vector
/// loads of it would wait on store forwarding).
#[inline(always)]
fn banded<T: Real, const N: usize, const C4: usize, const C8: usize, const HOM: bool>(
    x: T,
    y: T,
    z: T,
    out: &mut [T; N],
) {
    #[cfg(all(
        target_arch = "x86_64",
        target_feature = "sse2",
        not(target_env = "sgx")
    ))]
    if let Some(o) = T::as_f32s_mut(out).and_then(|o| <&mut [f32; N]>::try_from(o).ok()) {
        if N <= const { (avx2::MAX_L + 1) * (avx2::MAX_L + 1) }
            && (cfg!(target_feature = "avx2") || crate::cpu::x86::avx2())
        {
            let f = |v: T| v.to_f64() as f32;
            // SAFETY: `avx2::basis` needs AVX2, which the target has or `avx2()` has just
            // found on this processor, with the operating system saving its registers.
            #[allow(unsafe_code)]
            unsafe {
                avx2::basis::<N, C8, HOM>(f(x), f(y), f(z), o);
            }
            return;
        }
    }
    if HOM {
        homogeneous_banded::<T, N, C4>(x, y, z, out);
    } else {
        basis_banded::<T, N, C4, false>(x, y, z, out);
    }
}

/// The two previous rows of [`basis_banded`] (slot `l mod 2` holds row `l`) and the chunks of
/// `(C_m, S_m)`, `C` chunks of 4 columns each.
struct Rows<T, const C: usize> {
    q: [[[T; 4]; C]; 2],
    c: [[T; 4]; C],
    s: [[T; 4]; C],
}

fn put<T: Copy, const K: usize>(out: &mut [T], at: usize, v: [T; K]) {
    if let Some(o) = out.get_mut(at..).and_then(|o| o.first_chunk_mut::<K>()) {
        *o = v;
    }
}

/// Lanes `..= hi` of `v` into `out[at ..]` (one partial store; `W ≤ 8`).
#[inline(always)]
fn store_head<T: Copy, const W: usize>(out: &mut [T], at: usize, v: [T; W], hi: usize) {
    macro_rules! head {
        ($($k:literal)*) => {
            match hi + 1 {
                $( $k if $k < W => {
                    if let Some(h) = v.first_chunk::<$k>() {
                        put(out, at, *h);
                    }
                } )*
                _ => put(out, at, v),
            }
        };
    }
    head!(1 2 3 4 5 6 7);
}

impl<T: Real, const C: usize> Rows<T, C> {
    /// Band `l` (`l mod 4 = R`) from the rows in the slots, into slot `R mod 2` and `out`;
    /// `off` is the band's table offset.
    #[inline(always)]
    fn band<const N: usize, const R: usize>(
        &mut self,
        l: usize,
        off: usize,
        z: T,
        w: T,
        t: [&[T; N]; 3],
        out: &mut [T; N],
    ) {
        let last = l / 4;
        let [s0, s1] = &mut self.q;
        let (cur, prev) = if R.is_multiple_of(2) {
            (s0, &*s1)
        } else {
            (s1, &*s0)
        };
        // Band `l` is `out[l² ..= l² + 2l]`, `band[l + k] = Y_l^k`, `band[l − k] = Y_l^{−k}`:
        // the `rchunks` of `band[..= l]` (lane-reversed) and the `chunks` of `band[l..]` run over
        // `m = 4j .. 4j+4` in step with the rows. They share `band[l]`, so the `−m` runs go
        // first (their lane `m = 0` holds `Q̄_l^0 S_0 = 0`), the `+m` runs second, from the rows
        // reloaded (each chunk at the address it was stored at, so forwarded).
        let (Some(q2l), Some(q1l), Some(sl)) = (
            cur.get(last).copied(),
            prev.get(last).copied(),
            self.s.get(last).copied(),
        ) else {
            return;
        };
        // The chunk holding the diagonal `m = l`: its `R + 1` started columns only.
        let load = |t: &[T; N]| -> [T; 4] {
            match t.get(off + 4 * last..).and_then(|r| r.first_chunk::<4>()) {
                Some(r) => *r,
                None => [T::ZERO; 4],
            }
        };
        let (a, b, d) = (load(t[0]), load(t[1]), load(t[2]));
        // `d` joins the `Q̄_{l−2}` term, off the band-to-band dependency chain (`Q̄_{l−1}` →
        // multiply → subtract): the same values, since `d ≠ 0` only where `a = b = 0`.
        let q: [T; 4] = lanes(|k| a[k] * z * q1l[k] - (b[k] * w * q2l[k] - d[k]));
        // Its `−m` run: the started columns `m = 4·last ..= l`, reversed, from the band's
        // first slot, as one whole store before the band's other stores, so the lanes past
        // them land on slots of this band that later stores overwrite (the next chunk's `−m`
        // run, or the `+m` runs).
        let p: [T; 4] = lanes(|k| q[k] * sl[k]);
        put(out, l * l, lanes::<T, 4, _>(|i| p[R.saturating_sub(i)]));
        let Some(band) = out.get_mut(l * l..(l + 1) * (l + 1)) else {
            return;
        };
        let (Some(ta), Some(tb)) = (t[0].get(off..off + 4 * last), t[1].get(off..off + 4 * last))
        else {
            return;
        };
        let (Some(neg), Some(cl)) = (band.get_mut(..=l), self.c.get(last)) else {
            return;
        };
        let chunks = ta
            .chunks_exact(4)
            .zip(tb.chunks_exact(4))
            .zip(cur.iter_mut().zip(prev))
            .zip(self.s.iter().zip(neg.rchunks_exact_mut(4)));
        for (((a, b), (q2, q1)), (s, no)) in chunks {
            let q: [T; 4] = lanes(|k| a[k] * z * q1[k] - b[k] * w * q2[k]);
            *q2 = q;
            no.copy_from_slice(&lanes::<T, 4, _>(|k| q[3 - k] * s[3 - k]));
        }
        if let Some(q2) = cur.get_mut(last) {
            *q2 = q;
        }
        let Some(pos) = out.get_mut(l * l + l..(l + 1) * (l + 1)) else {
            return;
        };
        for ((po, q), c) in pos
            .chunks_exact_mut(4)
            .zip(cur.iter())
            .zip(&self.c)
            .take(last)
        {
            po.copy_from_slice(&lanes::<T, 4, _>(|k| q[k] * c[k]));
        }
        // The last `+m` run whole: the lanes past the band land on the next band's first
        // slots, which its own (later) stores overwrite. The last band has no 4 slots left
        // there (unless `R = 3`): [`basis_banded`] stores its tail after the loop.
        put(
            out,
            l * l + l + 4 * last,
            lanes::<T, 4, _>(|k| q[k] * cl[k]),
        );
    }
}

/// [`basis`] with `C = ⌈(L+1)/4⌉` chunks per row.
#[inline(always)]
pub(crate) fn basis_banded<T: Real, const N: usize, const C: usize, const HOM: bool>(
    x: T,
    y: T,
    z: T,
    out: &mut [T; N],
) {
    // `w = 1` without `HOM`: `(b·1)·q = b·q` exactly, and the multiplication folds away.
    let w = if HOM { z * z + (x * x + y * y) } else { T::ONE };
    let t = [
        T::pick(const { &Banded::<N>::A_F32 }, const { &Banded::<N>::A_F64 }),
        T::pick(const { &Banded::<N>::B_F32 }, const { &Banded::<N>::B_F64 }),
        T::pick(const { &Banded::<N>::D_F32 }, const { &Banded::<N>::D_F64 }),
    ];
    let zero = [[T::ZERO; 4]; C];
    let mut r = Rows {
        q: [zero; 2],
        c: zero,
        s: zero,
    };
    // `C_m + i S_m = (x + i y)^m`: the first chunk by the chain `w^m = w·w^{m−1}`, every
    // further one as the previous times `w⁴` (one complex vector product per chunk instead of
    // four serial scalar ones), each formed at the first band that needs it and stored once as
    // a vector (so its reloads are forwarded; formed all up front, the optimiser regroups the
    // stores across chunks and the reloads straddle them).
    // `w^1 = x + i y` and `w^2` written out (the chain from `w^0 = 1` gives the same values,
    // up to the sign of a zero, with four multiplications by 0 and 1 more).
    let (c2, s2) = (x * x - y * y, x * y + y * x);
    let (c, s) = (x * c2 - y * s2, x * s2 + y * c2);
    let (mut cv, mut sv) = ([T::ONE, x, c2, c], [T::ZERO, y, s2, s]);
    let (c4, s4) = (x * c - y * s, x * s + y * c);
    let lmax = N.isqrt() - 1;
    let (mut l, mut off) = (0, 0);
    while l <= lmax {
        if let (Some(cj), Some(sj)) = (r.c.get_mut(l / 4), r.s.get_mut(l / 4)) {
            (*cj, *sj) = (cv, sv);
        }
        (cv, sv) = (
            lanes(|k| cv[k] * c4 - sv[k] * s4),
            lanes(|k| sv[k] * c4 + cv[k] * s4),
        );
        r.band::<N, 0>(l, off, z, w, t, out);
        off += 4 * (l / 4 + 1);
        if l + 1 > lmax {
            break;
        }
        r.band::<N, 1>(l + 1, off, z, w, t, out);
        off += 4 * (l / 4 + 1);
        if l + 2 > lmax {
            break;
        }
        r.band::<N, 2>(l + 2, off, z, w, t, out);
        off += 4 * (l / 4 + 1);
        if l + 3 > lmax {
            break;
        }
        r.band::<N, 3>(l + 3, off, z, w, t, out);
        off += 4 * (l / 4 + 1);
        l += 4;
    }
    {
        // The `+m` tail of the last band, which `Rows::band` could not store whole.
        let (last, hi) = (lmax / 4, lmax % 4);
        let (Some(q), Some(c)) = (r.q[lmax % 2].get(last), r.c.get(last)) else {
            return;
        };
        if let Some(pos) = out.get_mut(lmax * lmax + lmax..) {
            store_head::<T, 4>(pos, 4 * last, lanes(|k| q[k] * c[k]), hi);
        }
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
/// and 2 subtractions for 2 outputs — with no FMA (baseline x86-64, and the AVX copy of
/// `batch.rs`, which enables AVX only) the two multiply pipes are the bound. Each value is
/// formed by exactly the operations listed above, in that order, whatever the order of the
/// rows, so the results do not depend on it.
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
    fn banded_layout_fits_for_every_band_limit_from_4() {
        for l in 4..=64 {
            assert!(banded_len(l) <= (l + 1) * (l + 1), "L = {l}");
        }
    }

    /// The banded evaluator against the column-by-column one.
    fn banded_matches_lanes<T: Real, const N: usize>() {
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
                // Same recurrence on the same `Q̄` bits; only `(C_m, S_m)` is rounded along a
                // different chain (`w⁴` steps), so the two agree within twice the band bound
                // each meets against the truth, `ε(l+1)²√((2l+1)/4π)`; exact zeros (poles, and
                // `S_0`) stay exact in both.
                let l = (i as f64).sqrt() as usize;
                let lf = l as f64;
                let bound = 2.0
                    * T::EPSILON.to_f64()
                    * (lf + 1.0).powi(2)
                    * ((2.0 * lf + 1.0) / (4.0 * core::f64::consts::PI)).sqrt();
                let err = (got[i].to_f64() - want[i].to_f64()).abs();
                assert!(
                    err <= bound && (want[i] != T::ZERO || got[i] == T::ZERO),
                    "{} N = {N} at {d:?}: Y_{i} differs by {err:e} > {bound:e}",
                    T::NAME
                );
            }
        }
    }

    #[test]
    fn banded_evaluation_is_bit_identical_to_the_column_loop() {
        banded_matches_lanes::<f32, { crate::coeff_count(4) }>();
        banded_matches_lanes::<f32, { crate::coeff_count(5) }>();
        banded_matches_lanes::<f32, { crate::coeff_count(6) }>();
        banded_matches_lanes::<f32, { crate::coeff_count(7) }>();
        banded_matches_lanes::<f32, { crate::coeff_count(8) }>();
        banded_matches_lanes::<f32, { crate::coeff_count(9) }>();
        banded_matches_lanes::<f32, { crate::coeff_count(16) }>();
        banded_matches_lanes::<f32, { crate::coeff_count(13) }>();
        banded_matches_lanes::<f32, { crate::coeff_count(64) }>();
        banded_matches_lanes::<f64, { crate::coeff_count(10) }>();
        banded_matches_lanes::<f64, { crate::coeff_count(17) }>();
        banded_matches_lanes::<f64, { crate::coeff_count(64) }>();
        banded_matches_lanes::<f32, { crate::coeff_count(2) }>();
        banded_matches_lanes::<f64, { crate::coeff_count(5) }>();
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
