//! Shared by every bench and by `examples/tradeoff.rs` (through `#[path]`): the floor kernel
//! that all timings are divided by, the list of band limits, and a fixed set of directions.
#![allow(dead_code)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion};
use shkernel::{basis_into, Direction, Math, Real, Sh};

/// The floor: one multiply-add, one load and one store per output coefficient, for a
/// const-sized output, never inlined (so it pays the same call overhead as a kernel behind an
/// `#[inline(never)]` wrapper). `out ← x·out + y` converges to `y/(1−x)` for `|x| < 1`, so
/// repeated calls keep the values normal (no denormal slow path, no overflow).
///
/// Dividing a kernel's time by this one's at the same `N` gives a machine-independent "how many
/// store-bound passes over the output does the kernel cost" figure.
#[inline(never)]
pub fn floor<T: Real, const N: usize>(x: T, y: T, out: &mut [T; N]) {
    for o in out.iter_mut() {
        *o = x * *o + y;
    }
}

/// The inputs the floor is timed with (`|x| < 1`, see [`floor`]).
pub fn floor_args<T: Real>() -> (T, T) {
    (T::from_f64(0.5), T::from_f64(0.25))
}

/// Rounds of [`contention_probe`]: each is 4 vector multiplies, 4 vector adds and 8 integer
/// operations in 12 independent chains.
const PROBE_ROUNDS: usize = 1000;

/// The wall time of a fixed amount of register-only work that keeps an idle core's dispatch
/// and vector pipes about as busy as they get (4 `mulps`, 4 `addps` and 4 xor-rotates per
/// round, all independent chains; about 3 cycles per round): a probe for another hardware
/// thread sharing this core.
///
/// Why it is needed: the floor is bound by the latency of reloading its own output (a
/// store-forwarding chain through every call), while the kernels are bound by throughput
/// (instructions dispatched, vector pipes). When a thread on the sibling of this core (on a
/// shared host, another tenant's) competes for those, the kernels slow and the floor hardly
/// does: the `L = 4` evaluation's ratio went from 1.29 to 2.09 here (`benches/contention.rs`),
/// so a ratio to the floor taken then measures the neighbour, not the kernel. This probe is
/// throughput-bound in the same resources, so it slows too; a batch timed between two fast
/// probes most likely had the core to itself (mild contention can slip through). It touches no
/// memory, which the neighbour also shares.
///
/// Returns the faster of two back-to-back runs, so that a timer interrupt landing in one does
/// not make a quiet moment look shared.
pub fn contention_probe() -> f64 {
    probe_once().min(probe_once())
}

/// The reference probe time of a run: the 1st percentile of its probes (not the minimum, which
/// a single outlier would set). A probe is compared with this to judge contention.
pub fn probe_reference(probes: &[f64]) -> f64 {
    let mut p = probes.to_vec();
    p.sort_by(f64::total_cmp);
    p[p.len() / 100]
}

/// The median of `v` (the upper one for an even length).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// One timed run of [`contention_probe`]'s work.
#[inline(never)]
fn probe_once() -> f64 {
    let (mut m, mut a) = (black_box([1.0f32; 16]), black_box([1.0f32; 16]));
    let mut g = black_box([1u64, 2, 3, 4]);
    // `c^1000` and `1000·d` stay far from subnormals and from rounding to a fixed point.
    let (c, d, k) = black_box((0.999_99f32, 1e-3f32, 0x9E37_79B9_7F4A_7C15u64));
    let t0 = Instant::now();
    for _ in 0..PROBE_ROUNDS {
        for (m, a) in m.iter_mut().zip(&mut a) {
            *m *= c;
            *a += d;
        }
        for g in &mut g {
            *g = (*g ^ k).rotate_left(5);
        }
    }
    black_box((m, a, g));
    t0.elapsed().as_secs_f64()
}

/// A benchmark group with the short warm-up and measurement times every bench uses (the
/// kernels take nanoseconds to microseconds; the medians settle well within this).
pub fn group<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut g = c.benchmark_group(name);
    g.warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_millis(500))
        .sample_size(20);
    g
}

/// Time the floor at `N` outputs as `floor/L`, `calls` calls per iteration (to match a kernel
/// that produces `calls·N` outputs per iteration).
pub fn bench_floor<T: Real, const N: usize>(g: &mut BenchmarkGroup<'_, WallTime>, calls: usize) {
    let mut out = [T::ZERO; N];
    let (x, y) = floor_args::<T>();
    g.bench_function(BenchmarkId::new("floor", Sh::<T, N>::L), |b| {
        b.iter(|| {
            for _ in 0..calls {
                floor(black_box(x), black_box(y), black_box(&mut out))
            }
        })
    });
}

/// All `Y_lm` at the unit vector `(x, y, z)` behind a call boundary, like the floor (so both
/// pay one call).
///
/// The components arrive as three scalars, in registers, as the floor's arguments do. Passing
/// the `Direction` itself would pass it through memory (a 12- or 24-byte aggregate goes by
/// pointer in Rust's ABI), and the bench's `black_box` copy is stored in 4-byte pieces that the
/// kernel's vectorised 8- or 16-byte loads cannot take from the store buffer: a
/// store-forwarding stall of ≈ 12 cycles per call that measured 10.8 ns against 3.7 ns at
/// `L = 2` (f32) and is an artefact of the wrapper, not of the kernel (inlined into a caller,
/// as it is in real use, the direction never leaves registers).
#[inline(never)]
pub fn basis_call<T: Real, const N: usize>(x: T, y: T, z: T, out: &mut [T; N]) {
    basis_into(Direction::new_unchecked(x, y, z), out);
}

/// [`basis_call`] for a direction.
#[inline(always)]
pub fn basis_call_dir<T: Real, const N: usize>(d: Direction<T>, out: &mut [T; N]) {
    basis_call(black_box(d.x()), black_box(d.y()), black_box(d.z()), out);
}

/// Evaluate `f` at the unit vector `(x, y, z)` behind a call boundary (the components in
/// registers, see [`basis_call`]).
#[inline(never)]
pub fn eval_call<T: Real, const N: usize>(f: &Sh<T, N>, x: T, y: T, z: T) -> T {
    f.eval(Direction::new_unchecked(x, y, z))
}

/// [`eval_call`] for a direction.
#[inline(always)]
pub fn eval_call_dir<T: Real, const N: usize>(f: &Sh<T, N>, d: Direction<T>) -> T {
    eval_call(
        black_box(f),
        black_box(d.x()),
        black_box(d.y()),
        black_box(d.z()),
    )
}

/// Normalise a raw vector with backend `M`, then all `Y_lm`, behind a call boundary (the
/// components in registers, see [`basis_call`]).
#[inline(never)]
pub fn raw_call<T: Real, M: Math<T>, const N: usize>(x: T, y: T, z: T, out: &mut [T; N]) {
    if let Ok(d) = Direction::new_with::<M>(x, y, z) {
        basis_into(d, out);
    }
}

/// [`raw_call`] for a raw vector.
#[inline(always)]
pub fn raw_call_arr<T: Real, M: Math<T>, const N: usize>(v: [T; 3], out: &mut [T; N]) {
    raw_call::<T, M, N>(black_box(v[0]), black_box(v[1]), black_box(v[2]), out);
}

/// A fixed function with every coefficient non-zero, `a_i = 1/(1+i)`.
pub fn test_function<T: Real, const N: usize>() -> Sh<T, N> {
    Sh::from_array(core::array::from_fn(|i| {
        T::from_f64(1.0 / (1.0 + i as f64))
    }))
}

/// `k` directions spread over the sphere by the golden-angle spiral, shifted half a step off the
/// poles, in `f64` and rounded to `T` then wrapped unchecked: the same points in every precision
/// (up to the rounding of the components), generic ones with no coordinate exactly zero.
pub fn directions<T: Real>(k: usize) -> Vec<Direction<T>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..k)
        .map(|i| {
            let z = 1.0 - (2.0 * i as f64 + 1.0) / k as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * i as f64 + 0.1;
            let (x, y) = (r * phi.cos(), r * phi.sin());
            // Renormalise in f64 after rounding so the T point is as unit as T allows.
            let (xt, yt, zt) = (T::from_f64(x), T::from_f64(y), T::from_f64(z));
            let n = (xt.to_f64().powi(2) + yt.to_f64().powi(2) + zt.to_f64().powi(2)).sqrt();
            Direction::new_unchecked(
                T::from_f64(xt.to_f64() / n),
                T::from_f64(yt.to_f64() / n),
                T::from_f64(zt.to_f64() / n),
            )
        })
        .collect()
}

/// Call `$m!(L, N)` for every benchmarked band limit (`N = (L+1)²`).
macro_rules! for_each_l {
    ($m:ident) => {
        $m!(1, 4);
        $m!(2, 9);
        $m!(3, 16);
        $m!(4, 25);
        $m!(6, 49);
        $m!(8, 81);
        $m!(12, 169);
        $m!(16, 289);
        $m!(24, 625);
        $m!(32, 1089);
    };
}
