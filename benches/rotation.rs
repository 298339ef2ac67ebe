//! Rotation benches: the sampling (`A⁻¹`) method, the ZXZXZ method and the Ivanic–Ruedenberg
//! recurrence, per
//! band limit and precision, for one vector (rotation built and applied), three channels
//! (RGB), building the explicit block matrix, and applying a built matrix; next to the floor
//! kernel, one multiply-add and store per band-matrix entry (`Σ_{l≤L}(2l+1)²`, see
//! `common::floor`).
//!
//! Read a result as `time / floor time` at the same `L`. The crossover between the methods is
//! what `shkernel::rotation::ZXZXZ_MAX_L`, `SAMPLING_MAX_L_F32` / `_F64` and
//! `MATRIX_SAMPLING_MAX_L` record.

// The shared band-limit macro is not used here.
#[allow(unused_macros)]
mod common;

use std::hint::black_box;
use std::time::Duration;

use common::{floor, floor_args};
use criterion::measurement::WallTime;
use criterion::{criterion_group, criterion_main, BenchmarkGroup, BenchmarkId, Criterion};
use shkernel::rotation::block_len;
use shkernel::{Real, Rotation, Sh, ShRotation};

/// Rotations cycled through by every timed call, so nothing is hoisted out of the loop.
const ROTS: usize = 16;

fn rotations<T: Real>() -> Vec<Rotation<T>> {
    // Unit quaternions from a fixed walk; the matrices are rounded to T.
    (0..ROTS)
        .map(|i| {
            let t = i as f64 * 0.7 + 0.3;
            let q = [t.cos(), 0.6 * t.sin(), 0.48 * t.sin(), 0.64 * t.sin()];
            let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            Rotation::from_quaternion_unchecked(
                T::from_f64(q[0] / n),
                T::from_f64(q[1] / n),
                T::from_f64(q[2] / n),
                T::from_f64(q[3] / n),
            )
        })
        .collect()
}

#[inline(never)]
fn sampling<T: Real, const N: usize, const C: usize>(
    r: &Rotation<T>,
    f: &[Sh<T, N>; C],
) -> [Sh<T, N>; C] {
    r.rotate_sampling(f)
}

#[inline(never)]
fn ivanic<T: Real, const N: usize, const C: usize>(
    r: &Rotation<T>,
    f: &[Sh<T, N>; C],
) -> [Sh<T, N>; C] {
    r.rotate_ivanic(f)
}

#[inline(never)]
fn zxzxz<T: Real, const N: usize, const C: usize>(
    r: &Rotation<T>,
    f: &[Sh<T, N>; C],
) -> [Sh<T, N>; C] {
    r.rotate_zxzxz(f)
}

#[inline(never)]
fn matrix_zxzxz<T: Real, const N: usize, const K: usize>(r: &Rotation<T>) -> ShRotation<T, N, K> {
    r.matrix_zxzxz()
}

#[inline(never)]
fn matrix_sampling<T: Real, const N: usize, const K: usize>(
    r: &Rotation<T>,
) -> ShRotation<T, N, K> {
    r.matrix_sampling()
}

#[inline(never)]
fn matrix_ivanic<T: Real, const N: usize, const K: usize>(r: &Rotation<T>) -> ShRotation<T, N, K> {
    r.matrix_ivanic()
}

#[inline(never)]
fn apply<T: Real, const N: usize, const K: usize>(
    m: &ShRotation<T, N, K>,
    f: &Sh<T, N>,
) -> Sh<T, N> {
    m.apply(f)
}

fn config<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut g = c.benchmark_group(name);
    g.warm_up_time(Duration::from_millis(150))
        .measurement_time(Duration::from_millis(400))
        .sample_size(15);
    g
}

fn group<T: Real>(c: &mut Criterion) {
    let rots = rotations::<T>();
    let mut g = config(c, &format!("rotation/{}", T::NAME));
    macro_rules! one {
        ($l:literal, $sampled:literal) => {{
            const N: usize = ($l + 1) * ($l + 1);
            const K: usize = block_len($l);
            let f = Sh::<T, N>::from_array(core::array::from_fn(|i| {
                T::from_f64(1.0 / (1.0 + i as f64))
            }));
            let rgb = [f, f * T::HALF, f * T::TWO];
            let (x, y) = floor_args::<T>();
            let mut out = [T::ZERO; K];
            g.bench_function(BenchmarkId::new("floor", $l), |b| {
                b.iter(|| floor(black_box(x), black_box(y), black_box(&mut out)))
            });
            let mut k = 0;
            let mut next = || {
                k = (k + 1) % ROTS;
                &rots[k]
            };
            if $sampled {
                g.bench_function(BenchmarkId::new("sampling_one", $l), |b| {
                    b.iter(|| sampling(black_box(next()), black_box(&[f])))
                });
                g.bench_function(BenchmarkId::new("sampling_rgb", $l), |b| {
                    b.iter(|| sampling(black_box(next()), black_box(&rgb)))
                });
                g.bench_function(BenchmarkId::new("sampling_matrix", $l), |b| {
                    b.iter(|| matrix_sampling::<T, N, K>(black_box(next())))
                });
                g.bench_function(BenchmarkId::new("zxzxz_one", $l), |b| {
                    b.iter(|| zxzxz(black_box(next()), black_box(&[f])))
                });
                g.bench_function(BenchmarkId::new("zxzxz_rgb", $l), |b| {
                    b.iter(|| zxzxz(black_box(next()), black_box(&rgb)))
                });
                g.bench_function(BenchmarkId::new("zxzxz_matrix", $l), |b| {
                    b.iter(|| matrix_zxzxz::<T, N, K>(black_box(next())))
                });
            }
            g.bench_function(BenchmarkId::new("ivanic_one", $l), |b| {
                b.iter(|| ivanic(black_box(next()), black_box(&[f])))
            });
            g.bench_function(BenchmarkId::new("ivanic_rgb", $l), |b| {
                b.iter(|| ivanic(black_box(next()), black_box(&rgb)))
            });
            g.bench_function(BenchmarkId::new("ivanic_matrix", $l), |b| {
                b.iter(|| matrix_ivanic::<T, N, K>(black_box(next())))
            });
            let m: ShRotation<T, N, K> = rots[0].matrix();
            g.bench_function(BenchmarkId::new("apply", $l), |b| {
                b.iter(|| apply(black_box(&m), black_box(&f)))
            });
        }};
    }
    one!(1, true);
    one!(2, true);
    one!(3, true);
    one!(4, true);
    one!(5, true);
    one!(6, true);
    one!(8, true);
    one!(10, true);
    one!(12, true);
    one!(16, true);
    one!(24, false);
    one!(32, false);
    g.finish();
}

fn benches(c: &mut Criterion) {
    group::<f32>(c);
    group::<f64>(c);
}

criterion_group!(rotation, benches);
criterion_main!(rotation);
