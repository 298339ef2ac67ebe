//! Batch evaluation: many directions per call, given as structure-of-arrays (`x`, `y`, `z`
//! slices), several directions per step so the compiler vectorises across directions.
//!
//! A single-direction evaluation is a chain of dependent multiplies on a handful of values; it
//! cannot fill a SIMD unit. Here every step of the recurrence (see [`basis_into`]) runs on a
//! block of directions at once — 8 for `f32`, 4 for `f64`, one or two SSE/NEON registers or one
//! AVX register — and each table factor is loaded once per block ([`eval_batch`]).
//! [`basis_batch`] instead runs each step on all `K` directions at once, coefficient by
//! coefficient (`out` is coefficient-major, so every step reads and writes whole contiguous
//! rows of `K`, the floor's access pattern; blocks of 8 directions, which write `N` rows `K`
//! values apart, measured 1.5–4× slower at `K = 256`; chunks of 16–128 directions, each run
//! over all `N` rows, measured 1.2–3× slower at `L = 12, 16`): the recurrence on `Y_lm` itself
//! at every `L` (`recurrence::basis_rows_all`), within the same per-band bound as
//! [`Sh::basis`] but not bit-identical to it (the single-direction code runs generated
//! polynomials for `L ≤ 8` and the recurrence on `Q̄_l^m` above; the column-by-column
//! recurrence on `Q̄_l^m`, bit-identical to it, measured 1.6–1.8× slower here at `L = 12, 16`,
//! which is why the batch does not use it).
//!
//! On x86-64 both functions run a copy of their loops compiled for AVX where the processor and
//! the operating system support it (checked once at run time, `cpu.rs`): 256-bit registers hold
//! twice the directions of the baseline target's SSE2, and the batches take 0.5–0.7× the time of
//! the SSE2 copy (`L = 4`–`32`, f32 and f64; README), with bit-identical results (no operation is
//! fused or reordered; tested). Other targets, and x86-64 processors without AVX, run the plain
//! copy.
//!
//! Within a subnormal distance of a pole (`x`, `y` subnormal) the `m ≠ 0` values are
//! themselves subnormal, and [`basis_batch`] forms them from subnormal values, each step
//! rounding to the subnormal grid: their absolute error can reach a few hundred smallest
//! subnormals (tested ≤ 1000; `Sh::basis` keeps half of one there).
//!
//! Like [`Direction::new_unchecked`](crate::Direction::new_unchecked), the inputs are taken as
//! the components of unit vectors without a check; a non-unit `v` gives the polynomials'
//! values at `v` (`Y_lm` scales as `|v|^l`), and NaN propagates to that direction's outputs only.
//!
//! [`basis_into`]: crate::basis_into

use crate::cpu::{dispatch, Kernel};
use crate::recurrence::{basis_lanes, basis_rows_all};
use crate::{Error, Real, Sh};

/// Directions per step: a 32-byte block (8 `f32` or 4 `f64`).
const BLOCK_BYTES: usize = 32;

/// Check that `x`, `y`, `z` have one common length and return it.
fn common_len<T>(x: &[T], y: &[T], z: &[T]) -> Result<usize, Error> {
    if x.len() == y.len() && y.len() == z.len() {
        Ok(x.len())
    } else {
        Err(Error::SizeMismatch)
    }
}

/// Run `block(j0, w, bx, by, bz)` for consecutive blocks of `W` directions starting at `j0`,
/// `w ≤ W` of them real (only the last block can be short; it is padded with `+z`, whose
/// outputs `block` discards, so every block runs the same full-width code).
#[inline(always)]
fn for_blocks<T: Real, const W: usize>(
    x: &[T],
    y: &[T],
    z: &[T],
    mut block: impl FnMut(usize, usize, [T; W], [T; W], [T; W]),
) {
    let pad = |s: &[T], fill: T| -> [T; W] {
        match s.first_chunk::<W>() {
            Some(full) => *full,
            None => core::array::from_fn(|j| s.get(j).copied().unwrap_or(fill)),
        }
    };
    let mut j0 = 0;
    while let (Some(bx), Some(by), Some(bz)) = (x.get(j0..), y.get(j0..), z.get(j0..)) {
        if bx.is_empty() {
            break;
        }
        let w = bx.len().min(W);
        block(j0, w, pad(bx, T::ZERO), pad(by, T::ZERO), pad(bz, T::ONE));
        j0 += W;
    }
}

/// Write the first `w` lanes of `v` to `dst` (whole-array store for a full block).
#[inline(always)]
fn store<T: Copy, const W: usize>(dst: &mut [T], w: usize, v: &[T; W]) {
    if w == W {
        if let Some(d) = dst.first_chunk_mut::<W>() {
            *d = *v;
        }
    } else {
        for (d, v) in dst.iter_mut().zip(v).take(w) {
            *d = *v;
        }
    }
}

/// Dispatch to the block width of `T` (8 lanes for `f32`, 4 for `f64`).
macro_rules! with_block_width {
    ($T:ty, $f:ident ( $($arg:expr),* )) => {
        if core::mem::size_of::<$T>() == 4 {
            $f::<_, N, { BLOCK_BYTES / 4 }>($($arg),*)
        } else {
            $f::<_, N, { BLOCK_BYTES / 8 }>($($arg),*)
        }
    };
}

/// All `Y_lm(d_j)`, `l ≤ L`, for `K` directions `d_j = (x[j], y[j], z[j])`, coefficient-major:
/// `out[i·K + j] = Y_i(d_j)` with `i = l(l+1) + m` (row `i` holds coefficient `i` at every
/// direction, the layout a projection or a least-squares fit reads).
///
/// # Errors
/// [`Error::SizeMismatch`] unless `x`, `y`, `z` have one length `K` and `out.len() = N·K`;
/// `out` is then untouched.
///
/// ```
/// use shkernel::{batch, Direction, Sh};
/// let (x, y, z) = ([0.0f32, 0.6], [0.0, 0.0], [1.0, 0.8]);
/// let mut out = [0.0f32; 9 * 2];
/// batch::basis_batch::<f32, 9>(&x, &y, &z, &mut out)?;
/// let at_1 = Sh::<f32, 9>::basis(Direction::new(0.6, 0.0, 0.8)?);
/// for i in 0..9 {
///     assert!((out[i * 2 + 1] - at_1[i]).abs() < 1e-6);
/// }
/// # Ok::<(), shkernel::Error>(())
/// ```
pub fn basis_batch<T: Real, const N: usize>(
    x: &[T],
    y: &[T],
    z: &[T],
    out: &mut [T],
) -> Result<(), Error> {
    let _ = Sh::<T, N>::L;
    let k = common_len(x, y, z)?;
    if Some(out.len()) != N.checked_mul(k) {
        return Err(Error::SizeMismatch);
    }
    dispatch(Batch::<T, N> {
        f: None,
        x,
        y,
        z,
        out,
    });
    Ok(())
}

/// The function `f = Σ_i a_i Y_i` at `K` directions: `out[j] = f(d_j)`,
/// `d_j = (x[j], y[j], z[j])`, without storing the basis (each `Y_i` is multiplied into the
/// running sums as it is computed).
///
/// The terms are summed column by column (`m = 0, ±1, …`) rather than in index order, so a
/// result can differ from [`Sh::eval`] by the rounding of the sum, at most about
/// `N·ε·Σ_i |a_i Y_i(d_j)|`.
///
/// # Errors
/// [`Error::SizeMismatch`] unless `x`, `y`, `z` and `out` have one length; `out` is then
/// untouched.
pub fn eval_batch<T: Real, const N: usize>(
    f: &Sh<T, N>,
    x: &[T],
    y: &[T],
    z: &[T],
    out: &mut [T],
) -> Result<(), Error> {
    let k = common_len(x, y, z)?;
    if out.len() != k {
        return Err(Error::SizeMismatch);
    }
    dispatch(Batch {
        f: Some(f),
        x,
        y,
        z,
        out,
    });
    Ok(())
}

/// A checked batch call, for [`dispatch`]: the basis rows of [`basis_batch`] (`f = None`) or
/// the values of `f` ([`eval_batch`]).
struct Batch<'a, T, const N: usize> {
    f: Option<&'a Sh<T, N>>,
    x: &'a [T],
    y: &'a [T],
    z: &'a [T],
    out: &'a mut [T],
}

impl<T: Real, const N: usize> Kernel for Batch<'_, T, N> {
    #[inline(always)]
    fn run(self) {
        let Self { f, x, y, z, out } = self;
        match f {
            None => basis_rows_all::<T, N>(x, y, z, out),
            Some(f) => with_block_width!(T, eval_blocks(f, x, y, z, out)),
        }
    }
}

#[inline(always)]
fn eval_blocks<T: Real, const N: usize, const W: usize>(
    f: &Sh<T, N>,
    x: &[T],
    y: &[T],
    z: &[T],
    out: &mut [T],
) {
    for_blocks::<T, W>(x, y, z, |j0, w, bx, by, bz| {
        let mut acc = [T::ZERO; W];
        basis_lanes::<T, N, W>(bx, by, bz, |i, v| {
            let a = f.coeffs.get(i).copied().unwrap_or(T::ZERO);
            for (s, v) in acc.iter_mut().zip(v) {
                *s += a * v;
            }
        });
        if let Some(o) = out.get_mut(j0..) {
            store(o, w, &acc);
        }
    });
}

#[cfg(all(test, target_arch = "x86_64", not(target_env = "sgx")))]
mod tests {
    extern crate std;
    use super::{dispatch, Batch, Kernel};
    use crate::{Real, Sh};
    use std::vec::Vec;

    /// Directions that reach every branch of the arithmetic: generic points on and off the
    /// sphere, the poles, subnormal distances from them, huge and tiny vectors, NaN and a
    /// ragged tail (the length is not a multiple of 8).
    fn inputs<T: Real>() -> [Vec<T>; 3] {
        let mut d: Vec<[f64; 3]> = (0..211)
            .map(|j| {
                let t = 0.37 * j as f64;
                let z = (0.71 * t).cos();
                let s = (1.0 - z * z).sqrt() * (1.0 + 0.002 * (j % 7) as f64);
                [s * t.cos(), s * t.sin(), z]
            })
            .collect();
        d.extend([
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [1e-310, -3e-310, 1.0],
            [1e15, -2e15, 3e15],
            [1e-20, 2e-20, -1e-20],
            [f64::NAN, 0.5, 0.5],
        ]);
        let col = |c: usize| d.iter().map(|v| T::from_f64(v[c])).collect();
        [col(0), col(1), col(2)]
    }

    fn same_bits<T: Real>(a: &[T], b: &[T]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(a, b)| a.to_f64().to_bits() == b.to_f64().to_bits())
    }

    /// The AVX copy and the plain (SSE2) copy of each batch kernel return the same bits: the
    /// compiler may only widen the registers, never reorder or fuse the operations.
    fn check<T: Real, const N: usize>() {
        assert_eq!(crate::cpu::x86::avx(), std::is_x86_feature_detected!("avx"));
        assert!(
            crate::cpu::x86::avx(),
            "this test compares the AVX copy with the plain one; run it on an AVX machine"
        );
        let [x, y, z] = inputs::<T>();
        let f = Sh::<T, N>::from_array(core::array::from_fn(|i| {
            T::from_f64(1.0 / (1.0 + i as f64))
        }));
        // The basis rows (`N` per direction), then `f`'s values (one per direction).
        for (f, rows) in [(None, N), (Some(&f), 1)] {
            let k = x.len();
            let mut plain = std::vec![T::ZERO; rows * k];
            let mut wide = std::vec![T::ONE; rows * k];
            let job = |out| Batch {
                f,
                x: &x,
                y: &y,
                z: &z,
                out,
            };
            job(&mut plain).run();
            dispatch(job(&mut wide));
            assert!(same_bits(&plain, &wide), "N = {N}, f: {}", f.is_some());
        }
    }

    #[test]
    fn the_avx_copies_match_the_plain_ones_bit_for_bit() {
        check::<f32, 4>();
        check::<f32, 25>();
        check::<f32, 289>();
        check::<f64, 25>();
        check::<f64, 289>();
    }
}
