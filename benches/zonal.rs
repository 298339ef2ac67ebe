//! Zonal-harmonic benches: rotating a zonal lobe to a direction (`Zonal::rotate_to`, one basis
//! evaluation and a scale per band) and Funk–Hecke convolution with a zonal kernel
//! (`Sh::convolve`, `Sh::irradiance`), next to the floor kernel at the same `N` (see
//! `common::floor`).

#[macro_use]
mod common;

use std::hint::black_box;

use common::{bench_floor, directions, group, test_function};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use shkernel::{Real, Zonal};

const DIRS: usize = 64;

fn zonal_group<T: Real>(c: &mut Criterion) {
    let dirs = directions::<T>(DIRS);
    let mut g = group(c, &format!("zonal/{}", T::NAME));
    macro_rules! one {
        ($l:literal, $n:literal) => {{
            bench_floor::<T, $n>(&mut g, 1);
            let lobe = Zonal::<T, { $l + 1 }>::clamped_cosine();
            let mut k = 0;
            g.bench_function(BenchmarkId::new("rotate_to", $l), |b| {
                b.iter(|| {
                    k = (k + 1) % DIRS;
                    black_box(&lobe).rotate_to::<$n>(black_box(dirs[k]))
                })
            });
            let f = test_function::<T, $n>();
            g.bench_function(BenchmarkId::new("convolve", $l), |b| {
                b.iter(|| black_box(&f).convolve(black_box(&lobe)))
            });
            g.bench_function(BenchmarkId::new("irradiance", $l), |b| {
                b.iter(|| black_box(&f).irradiance())
            });
        }};
    }
    for_each_l!(one);
    g.finish();
}

fn benches(c: &mut Criterion) {
    zonal_group::<f32>(c);
    zonal_group::<f64>(c);
}

criterion_group!(zonal, benches);
criterion_main!(zonal);
