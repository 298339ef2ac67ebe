//! Projection benches: one sample into a streaming accumulator (plain and compensated, one
//! channel and RGB), and a whole 6×128² RGB cube map per math backend, each next to the floor
//! kernel (see `common::floor`): the floor at `N` for one sample, and `6·128²` floor calls for a
//! cube map, so every row reads as a multiple of the floor at the same work.

#[macro_use]
mod common;

use std::hint::black_box;
use std::time::Duration;

use common::{bench_floor, directions, group};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use shkernel::{Accumulator, CubeLayout, CubeMap, Libm, Math, Micromath, Real, Summation};

const DIRS: usize = 64;
const FACE: usize = 128;

fn sum_name(s: Summation) -> &'static str {
    match s {
        Summation::Plain => "plain",
        Summation::Compensated => "compensated",
    }
}

fn sample_group<T: Real>(c: &mut Criterion) {
    let dirs = directions::<T>(DIRS);
    let w = T::from_f64(4.0 * std::f64::consts::PI / DIRS as f64);
    let mut g = group(c, &format!("project_sample/{}", T::NAME));
    macro_rules! one {
        ($l:literal, $n:literal) => {{
            bench_floor::<T, $n>(&mut g, 1);
            for sum in [Summation::Plain, Summation::Compensated] {
                let mut acc = Accumulator::<T, $n, 1>::new(sum);
                let mut k = 0;
                g.bench_function(
                    BenchmarkId::new(format!("{} 1ch", sum_name(sum)), $l),
                    |b| {
                        b.iter(|| {
                            k = (k + 1) % DIRS;
                            acc.add_unchecked(black_box(dirs[k]), [T::ONE], w)
                        })
                    },
                );
                let mut acc = Accumulator::<T, $n, 3>::new(sum);
                g.bench_function(
                    BenchmarkId::new(format!("{} rgb", sum_name(sum)), $l),
                    |b| {
                        b.iter(|| {
                            k = (k + 1) % DIRS;
                            acc.add_unchecked(black_box(dirs[k]), [T::ONE, T::HALF, T::TWO], w)
                        })
                    },
                );
            }
        }};
    }
    for_each_l!(one);
    g.finish();
}

/// A smooth RGB test map (the bench times the projection, not the content).
fn faces<T: Real>() -> Vec<Vec<[T; 3]>> {
    (0..6)
        .map(|f| {
            (0..FACE * FACE)
                .map(|t| {
                    let v = ((f * FACE * FACE + t) % 97) as f64 / 97.0;
                    [T::from_f64(v), T::from_f64(0.5 * v), T::from_f64(1.0 - v)]
                })
                .collect()
        })
        .collect()
}

fn cube_group<T: Real>(c: &mut Criterion, backends: &[(&'static str, bool)])
where
    Libm: Math<T>,
    Micromath<2>: Math<T>,
{
    let data = faces::<T>();
    let cube = CubeMap::new(core::array::from_fn(|f| &data[f][..]), CubeLayout::OpenGl)
        .expect("six square faces");
    let mut g = c.benchmark_group(format!("project_cube128_rgb/{}", T::NAME));
    g.warm_up_time(Duration::from_millis(100))
        .measurement_time(Duration::from_millis(600))
        .sample_size(10);
    macro_rules! one {
        ($l:literal, $n:literal) => {{
            if $l <= 16 {
                bench_floor::<T, $n>(&mut g, 6 * FACE * FACE);
                for &(name, micromath) in backends {
                    for sum in [Summation::Plain, Summation::Compensated] {
                        let id = BenchmarkId::new(format!("{name} {}", sum_name(sum)), $l);
                        g.bench_function(id, |b| {
                            b.iter(|| {
                                if micromath {
                                    black_box(&cube).project_with_math::<Micromath<2>, $n>(sum)
                                } else {
                                    black_box(&cube).project_with_math::<Libm, $n>(sum)
                                }
                            })
                        });
                    }
                }
            }
        }};
    }
    for_each_l!(one);
    g.finish();
}

fn benches(c: &mut Criterion) {
    sample_group::<f32>(c);
    sample_group::<f64>(c);
    cube_group::<f32>(c, &[("libm", false), ("micromath+2N", true)]);
    cube_group::<f64>(c, &[("libm", false)]);
}

criterion_group!(projection, benches);
criterion_main!(projection);
