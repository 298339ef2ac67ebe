//! Evaluation benches: all `Y_lm` at one direction, a coefficient vector at one direction, and
//! evaluation from an unnormalised vector per math backend, each next to the floor kernel (see
//! `common::floor`) and, where its output is right, the `sphrs` crate.
//!
//! Read a result as `time / floor time` at the same `L` (same group, same run).

#[macro_use]
mod common;

use std::hint::black_box;

use common::{
    basis_call_dir, bench_floor, directions, eval_call_dir, group, raw_call_arr, test_function,
};
use criterion::measurement::WallTime;
use criterion::{
    criterion_group, criterion_main, BenchmarkGroup, BenchmarkId, Criterion, Throughput,
};
use shkernel::{batch, Direction, Libm, Math, Micromath, Real, Sh};
use sphrs::{Coordinates, HarmonicsSet, RealSH, SphrsFloat};

/// Directions cycled through by every timed call, so nothing can be hoisted out of the loop.
const DIRS: usize = 64;

#[inline(never)]
fn sphrs_call<T: SphrsFloat>(set: &HarmonicsSet<T, RealSH>, d: [T; 3]) -> Vec<T> {
    set.eval(&Coordinates::cartesian(d[0], d[1], d[2]))
}

/// Whether `sphrs` computes our basis at band limit `L` up to a fixed sign per coefficient (its
/// hard-coded bands and its recursion use different phase conventions; both are ± ours).
///
/// Tolerance: `100·ε·(L+1)²` absolute, i.e. 100× our documented per-band error bound without the
/// `O(1)` band factor. Correct implementations in the same precision land far inside it; sphrs's
/// factorial overflow from `L = 11` gives errors of order 1 and more.
fn sphrs_agrees<T: Real + SphrsFloat, const N: usize>(dirs: &[Direction<T>]) -> bool {
    let l = Sh::<T, N>::L;
    let set = HarmonicsSet::new(l, RealSH::Spherical);
    let tol = 100.0 * Real::to_f64(<T as Real>::EPSILON) * ((l + 1) * (l + 1)) as f64;
    let wide = |v: &[T]| v.iter().map(|&a| Real::to_f64(a)).collect::<Vec<f64>>();
    let ours: Vec<Vec<f64>> = dirs
        .iter()
        .map(|&d| wide(&Sh::<T, N>::basis(d).coeffs))
        .collect();
    let theirs: Vec<Vec<f64>> = dirs
        .iter()
        .map(|d| wide(&sphrs_call(&set, d.to_array())))
        .collect();
    (0..N).all(|i| {
        // The sign is read off the direction where our value is largest, far from any zero.
        let k = (0..dirs.len())
            .max_by(|&a, &b| ours[a][i].abs().total_cmp(&ours[b][i].abs()))
            .unwrap();
        let s = (theirs[k][i] * ours[k][i]).signum();
        (0..dirs.len()).all(|j| (theirs[j][i] - s * ours[j][i]).abs() <= tol)
    })
}

fn basis_group<T: Real + SphrsFloat>(c: &mut Criterion) {
    let dirs = directions::<T>(DIRS);
    let mut g = group(c, &format!("eval_basis/{}", T::NAME));
    macro_rules! one {
        ($l:literal, $n:literal) => {{
            g.throughput(Throughput::Elements($n));
            bench_floor::<T, $n>(&mut g, 1);
            let mut out = [T::ZERO; $n];
            let mut k = 0;
            g.bench_function(BenchmarkId::new("shkernel", $l), |b| {
                b.iter(|| {
                    k = (k + 1) % DIRS;
                    basis_call_dir(dirs[k], black_box(&mut out))
                })
            });
            if sphrs_agrees::<T, $n>(&dirs) {
                let set = HarmonicsSet::new($l, RealSH::Spherical);
                g.bench_function(BenchmarkId::new("sphrs", $l), |b| {
                    b.iter(|| {
                        k = (k + 1) % DIRS;
                        sphrs_call(&set, black_box(dirs[k].to_array()))
                    })
                });
            } else {
                println!(
                    "sphrs {} L = {}: output disagrees with ours, not timed",
                    T::NAME,
                    $l
                );
            }
        }};
    }
    for_each_l!(one);
    g.finish();
}

fn function_group<T: Real>(c: &mut Criterion) {
    let dirs = directions::<T>(DIRS);
    let mut g = group(c, &format!("eval_function/{}", T::NAME));
    macro_rules! one {
        ($l:literal, $n:literal) => {{
            g.throughput(Throughput::Elements($n));
            bench_floor::<T, $n>(&mut g, 1);
            let f = test_function::<T, $n>();
            let mut k = 0;
            g.bench_function(BenchmarkId::new("shkernel", $l), |b| {
                b.iter(|| {
                    k = (k + 1) % DIRS;
                    eval_call_dir(&f, dirs[k])
                })
            });
        }};
    }
    for_each_l!(one);
    g.finish();
}

/// Directions per batch call; the floor runs `BATCH` times per iteration so both rows time
/// `N·BATCH` outputs and read directly as multiples of each other.
const BATCH: usize = 256;

fn batch_group<T: Real>(c: &mut Criterion) {
    let dirs = directions::<T>(BATCH);
    let (x, y, z): (Vec<T>, Vec<T>, Vec<T>) = (
        dirs.iter().map(|d| d.x()).collect(),
        dirs.iter().map(|d| d.y()).collect(),
        dirs.iter().map(|d| d.z()).collect(),
    );
    let mut g = group(c, &format!("eval_batch{BATCH}/{}", T::NAME));
    macro_rules! one {
        ($l:literal, $n:literal) => {{
            g.throughput(Throughput::Elements($n * BATCH as u64));
            bench_floor::<T, $n>(&mut g, BATCH);
            let mut out = vec![T::ZERO; $n * BATCH];
            g.bench_function(BenchmarkId::new("basis_batch", $l), |b| {
                b.iter(|| batch::basis_batch::<T, $n>(black_box(&x), &y, &z, black_box(&mut out)))
            });
            let mut vals = vec![T::ZERO; BATCH];
            let f = test_function::<T, $n>();
            g.bench_function(BenchmarkId::new("eval_batch", $l), |b| {
                b.iter(|| {
                    batch::eval_batch(black_box(&f), black_box(&x), &y, &z, black_box(&mut vals))
                })
            });
        }};
    }
    for_each_l!(one);
    g.finish();
}

fn raw_bench<T: Real, M: Math<T>, const N: usize>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    raw: &[[T; 3]],
) {
    let mut out = [T::ZERO; N];
    let mut k = 0;
    g.bench_function(BenchmarkId::new(M::NAME, Sh::<T, N>::L), |b| {
        b.iter(|| {
            k = (k + 1) % DIRS;
            raw_call_arr::<T, M, N>(raw[k], black_box(&mut out))
        })
    });
}

/// Normalising a raw vector is the only step of evaluation that needs a math backend
/// (micromath's f64 is libm's, so only f32 compares backends).
fn raw_group<T: Real>(c: &mut Criterion)
where
    Libm: Math<T>,
    Micromath<0>: Math<T>,
    Micromath<1>: Math<T>,
    Micromath<2>: Math<T>,
    Micromath<3>: Math<T>,
{
    let dirs = directions::<T>(DIRS);
    // Scaled by a non-power-of-two so normalisation really rounds.
    let raw: Vec<[T; 3]> = dirs
        .iter()
        .map(|d| d.to_array().map(|v| v * T::from_f64(3.7)))
        .collect();
    let mut g = group(c, &format!("eval_normalise/{}", T::NAME));
    macro_rules! one {
        ($l:literal, $n:literal) => {{
            if matches!($l, 2 | 4 | 8 | 16) {
                g.throughput(Throughput::Elements($n));
                bench_floor::<T, $n>(&mut g, 1);
                raw_bench::<T, Libm, $n>(&mut g, &raw);
                if T::NAME == "f32" {
                    raw_bench::<T, Micromath<0>, $n>(&mut g, &raw);
                    raw_bench::<T, Micromath<1>, $n>(&mut g, &raw);
                    raw_bench::<T, Micromath<2>, $n>(&mut g, &raw);
                    raw_bench::<T, Micromath<3>, $n>(&mut g, &raw);
                }
            }
        }};
    }
    for_each_l!(one);
    g.finish();
}

fn benches(c: &mut Criterion) {
    basis_group::<f32>(c);
    basis_group::<f64>(c);
    function_group::<f32>(c);
    function_group::<f64>(c);
    batch_group::<f32>(c);
    batch_group::<f64>(c);
    raw_group::<f32>(c);
    raw_group::<f64>(c);
}

criterion_group!(eval, benches);
criterion_main!(eval);
