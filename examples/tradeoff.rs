//! The speed/accuracy trade-off report: `cargo run --release --example tradeoff` (about a
//! minute; `-- --quick` for CI, a few seconds).
//!
//! One row per configuration (operation × L × precision × backend × method × summation): the
//! median time per operation in ns and as a multiple of the floor kernel (one multiply-add and
//! store per coefficient, `benches/common`; for rotations one per band-matrix entry,
//! `Σ(2l+1)²`) timed in the same run, from the faster of two passes over the table and over the
//! pairs of batches that ran with no other thread on the core (see `common::contention_probe`;
//! the column "quiet pairs" says how many), and the error against an independent reference:
//! * evaluation: max abs error against the mpmath reference values in `tests/data` (60+ digits,
//!   a different algorithm), over its raw input triples normalised by the row's backend;
//! * projection: relative coefficient error `‖a − a_exact‖/‖a_exact‖` of a cube map (6×128²) of
//!   a test scene (a small sun plus a sky) against the scene's closed-form projection, and the
//!   scene's relative L2 truncation error at this L;
//! * rotation: `‖R·a − reference‖/‖a‖`, the reference being `f ∘ Rᵀ` projected exactly by
//!   Gauss–Legendre quadrature in f64 (independent of the three rotation methods).
//!
//! Prints a markdown table and writes `tradeoff.csv` and `pareto.svg` (error vs time, the
//! Pareto front per operation) into `target/tradeoff/` (under `CARGO_TARGET_DIR` when set).

#[path = "../benches/common/mod.rs"]
#[macro_use]
mod common;
#[path = "../tests/common/mod.rs"]
mod reference;

use std::fmt::Write as _;
use std::hint::black_box;
use std::time::{Duration, Instant};

use common::{
    basis_call_dir, contention_probe, directions, eval_call_dir, floor, floor_args, median,
    probe_reference, raw_call_arr,
};
use reference::{read_reference, Record};
use shkernel::project::{texel_direction, Face};
use shkernel::rotation::block_len;
use shkernel::{
    batch, CubeLayout, CubeMap, Direction, Libm, Light, Math, Micromath, Real, Rotation, Sh,
    Summation,
};

/// One configuration's result.
struct Row {
    op: &'static str,
    l: usize,
    prec: &'static str,
    backend: &'static str,
    method: &'static str,
    sum: &'static str,
    /// The timed pairs of batches of each pass (see [`Ctx::time`]), summarised by
    /// [`Row::summary`].
    passes: Vec<Timing>,
    error: f64,
    truncation: Option<f64>,
}

/// One row's timing as reported: its fastest pass, summarised over the pairs that ran on a core
/// of their own.
struct Summary {
    /// Median time of one operation.
    ns: f64,
    /// The floor's time for the same number of outputs in the same pairs.
    floor_ns: f64,
    /// Median of the per-pair ratios to the floor.
    ratio: f64,
    /// Quiet pairs, of all pairs timed, over every pass.
    quiet: usize,
    pairs: usize,
    /// Whether the reported pass had too few quiet pairs and used all of them.
    fallback: bool,
}

/// A pair counts as quiet when both of its probes took at most this multiple of the run's
/// reference probe time ([`probe_reference`] of all its probes). Measured here (Zen 5, a shared host; see the README): the probe's times
/// fall into a quiet cluster within about 1.2× of the reference and contended ones at
/// 1.4–1.8×, so the threshold sits between them.
const QUIET: f64 = 1.3;

/// A pass falls back to all its pairs when fewer than this many are quiet.
const MIN_QUIET: usize = 3;

impl Row {
    /// The pass with the lowest time (a neighbour on the core only ever adds time, so the
    /// fastest pass is the one least disturbed; chosen by the operation's time, not the ratio,
    /// which a slow floor would lower), with the quiet-pair counts of all passes.
    fn summary(&self, reference: f64) -> Summary {
        let each: Vec<Summary> = self.passes.iter().map(|t| t.summary(reference)).collect();
        let (quiet, pairs) = each
            .iter()
            .fold((0, 0), |(q, n), s| (q + s.quiet, n + s.pairs));
        let best = each
            .into_iter()
            .min_by(|a, b| a.ns.total_cmp(&b.ns))
            .expect("at least one pass");
        Summary {
            quiet,
            pairs,
            ..best
        }
    }
}

/// One pair of batches timed by [`Ctx::time`]: the operation's and the floor's time per call,
/// and the slower of the [`contention_probe`]s taken just before and just after the pair.
#[derive(Clone, Copy)]
struct Pair {
    ns: f64,
    floor_ns: f64,
    probe: f64,
}

/// What [`Ctx::time`] measures: every pair, kept until the run's reference probe time is known.
struct Timing(Vec<Pair>);

impl Timing {
    /// Per item, for a call that processes `k` items (a batch, a cube map's texels).
    fn per(mut self, k: f64) -> Self {
        for p in &mut self.0 {
            p.ns /= k;
        }
        self
    }

    /// Medians over the quiet pairs (see [`QUIET`]), or over all pairs if too few are quiet;
    /// `reference` is the run's reference probe time.
    fn summary(&self, reference: f64) -> Summary {
        let all = &self.0;
        let quiet: Vec<Pair> = all
            .iter()
            .copied()
            .filter(|p| p.probe <= QUIET * reference)
            .collect();
        let n = quiet.len();
        let fallback = n < MIN_QUIET;
        let used = if fallback { all.clone() } else { quiet };
        let of = |f: &dyn Fn(&Pair) -> f64| median(used.iter().map(f).collect());
        Summary {
            ns: of(&|p| p.ns),
            floor_ns: of(&|p| p.floor_ns),
            ratio: of(&|p| p.ns / p.floor_ns),
            quiet: n,
            pairs: all.len(),
            fallback,
        }
    }
}

struct Ctx {
    quick: bool,
    budget: Duration,
    rows: Vec<Row>,
}

/// Passes over every configuration (1 in quick mode): each row reports its fastest pass, so a
/// neighbour that shares the core for a stretch of one pass does not set it.
const PASSES: usize = 2;

impl Ctx {
    fn wants(&self, l: usize) -> bool {
        !self.quick || matches!(l, 1 | 2 | 4 | 8 | 16)
    }

    /// Time `f` against the floor at `N` outputs in precision `T`, batches of the two
    /// alternating so that both see the same machine load: batches of calls sized to about 1/15
    /// of the budget each (at least one call), 15 pairs (5 in quick mode), each pair between two
    /// [`contention_probe`]s. [`Row::summary`] reports the medians over the pairs during which
    /// no other thread shared the core, of the row's fastest pass.
    fn time<T: Real, const N: usize>(&self, mut f: impl FnMut()) -> Timing {
        let (x, y) = floor_args::<T>();
        let mut out = [T::ZERO; N];
        let mut fl = || floor(black_box(x), black_box(y), black_box(&mut out));
        let pairs = if self.quick { 5 } else { 15 };
        let per = self.budget.as_secs_f64() / pairs as f64;
        let calls = |g: &mut dyn FnMut()| {
            let t0 = Instant::now();
            g();
            ((per / t0.elapsed().as_secs_f64().max(1e-9)) as usize).clamp(1, 1 << 24)
        };
        let (nf, nl) = (calls(&mut f), calls(&mut fl));
        // Generic, not `dyn`, so that `g` is inlined into the loop as criterion's `iter` inlines
        // it: an indirect call per iteration would add its instructions to a throughput-bound
        // kernel's time but hide under the latency-bound floor's.
        fn run(g: &mut impl FnMut(), n: usize) -> f64 {
            let s = Instant::now();
            for _ in 0..n {
                g();
            }
            s.elapsed().as_secs_f64() * 1e9 / n as f64
        }
        let mut timing = Timing(Vec::with_capacity(pairs));
        let mut before = contention_probe();
        for _ in 0..pairs {
            let (ns, floor_ns) = (run(&mut f, nf), run(&mut fl, nl));
            let after = contention_probe();
            timing.0.push(Pair {
                ns,
                floor_ns,
                probe: before.max(after),
            });
            before = after;
        }
        timing
    }

    #[allow(clippy::too_many_arguments)]
    fn push<T: Real, const N: usize>(
        &mut self,
        op: &'static str,
        backend: &'static str,
        method: &'static str,
        sum: &'static str,
        t: Timing,
        error: f64,
        truncation: Option<f64>,
    ) {
        let (l, prec) = (Sh::<T, N>::L, T::NAME);
        let key = (op, l, prec, backend, method, sum);
        if let Some(r) = self
            .rows
            .iter_mut()
            .find(|r| (r.op, r.l, r.prec, r.backend, r.method, r.sum) == key)
        {
            // A later pass: the error is the same computation again.
            r.passes.push(t);
            return;
        }
        self.rows.push(Row {
            op,
            l,
            prec,
            backend,
            method,
            sum,
            passes: vec![t],
            error,
            truncation,
        });
    }
}

// ---------------------------------------------------------------- evaluation

/// Directions cycled through by the timed single-direction calls, and the size of a timed batch.
const TIMED: usize = 64;

/// The reference inputs in `T` (exactly representable: the f32 data holds f32 inputs).
fn raw_inputs<T: Real>(recs: &[Record]) -> Vec<[T; 3]> {
    recs.iter().map(|r| r.input.map(T::from_f64)).collect()
}

fn max_err<T: Real>(got: &[T], want: &[f64]) -> f64 {
    got.iter()
        .zip(want)
        .map(|(&g, &w)| (g.to_f64() - w).abs())
        .fold(0.0, f64::max)
}

/// Fixed coefficients in `[−1, 1]` for the function-valued rows.
fn test_coeffs<T: Real, const N: usize>() -> Sh<T, N> {
    let mut rng = reference::Rng(0x5EED);
    Sh::from_array(core::array::from_fn(|_| {
        T::from_f64(2.0 * rng.uniform() - 1.0)
    }))
}

fn eval_rows<T: Real, const N: usize>(ctx: &mut Ctx, recs: &[Record])
where
    Libm: Math<T>,
{
    let raw = raw_inputs::<T>(recs);
    let dirs: Vec<Direction<T>> = raw
        .iter()
        .map(|v| Direction::new_with::<Libm>(v[0], v[1], v[2]).expect("finite, non-zero"))
        .collect();
    let refs: Vec<&[f64]> = recs.iter().map(|r| &r.values[..N]).collect();
    // Errors are measured on the reference set, which includes points a hair from the poles
    // and subnormal components; timing uses generic directions, so that subnormal arithmetic
    // (100+ cycles per operation on x86) does not dominate it.
    let timed = directions::<T>(TIMED);
    let mut out = [T::ZERO; N];

    // All coefficients at one direction.
    let mut err = 0.0f64;
    for (d, r) in dirs.iter().zip(&refs) {
        basis_call_dir(*d, &mut out);
        err = err.max(max_err(&out, r));
    }
    let mut k = 0;
    let t = ctx.time::<T, N>(|| {
        k = (k + 1) % TIMED;
        basis_call_dir(timed[k], black_box(&mut out));
    });
    ctx.push::<T, N>("eval basis", "-", "-", "-", t, err, None);

    raw_rows::<T, Libm, N>(ctx, recs);

    // A function at one direction; reference Σ a_i Y_i from the reference Y_i, summed in f64.
    let f = test_coeffs::<T, N>();
    let want: Vec<f64> = refs
        .iter()
        .map(|r| r.iter().zip(&f.coeffs).map(|(y, a)| y * a.to_f64()).sum())
        .collect();
    let err = dirs
        .iter()
        .zip(&want)
        .map(|(d, w)| (f.eval(*d).to_f64() - w).abs())
        .fold(0.0, f64::max);
    let t = ctx.time::<T, N>(|| {
        k = (k + 1) % TIMED;
        black_box(eval_call_dir(&f, timed[k]));
    });
    ctx.push::<T, N>("eval function", "-", "-", "-", t, err, None);

    // Batches (structure of arrays): time per direction.
    let split = |d: &[Direction<T>]| -> [Vec<T>; 3] {
        [
            d.iter().map(|d| d.x()).collect(),
            d.iter().map(|d| d.y()).collect(),
            d.iter().map(|d| d.z()).collect(),
        ]
    };
    let ([x, y, z], [tx, ty, tz]) = (split(&dirs), split(&timed));
    let kk = dirs.len();
    let mut outb = vec![T::ZERO; N * kk];
    batch::basis_batch::<T, N>(&x, &y, &z, &mut outb).expect("sizes match");
    let err = (0..kk)
        .map(|j| {
            (0..N)
                .map(|i| (outb[i * kk + j].to_f64() - refs[j][i]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    let mut outt = vec![T::ZERO; N * TIMED];
    let t = ctx
        .time::<T, N>(|| {
            let _ = batch::basis_batch::<T, N>(black_box(&tx), &ty, &tz, black_box(&mut outt));
        })
        .per(TIMED as f64);
    ctx.push::<T, N>("eval basis_batch", "-", "-", "-", t, err, None);

    let mut vals = vec![T::ZERO; kk];
    batch::eval_batch(&f, &x, &y, &z, &mut vals).expect("sizes match");
    let err = vals
        .iter()
        .zip(&want)
        .map(|(v, w)| (v.to_f64() - w).abs())
        .fold(0.0, f64::max);
    let mut valt = vec![T::ZERO; TIMED];
    let t = ctx
        .time::<T, N>(|| {
            let _ = batch::eval_batch(
                black_box(&f),
                black_box(&tx),
                &ty,
                &tz,
                black_box(&mut valt),
            );
        })
        .per(TIMED as f64);
    ctx.push::<T, N>("eval function_batch", "-", "-", "-", t, err, None);
}

/// From an unnormalised vector with backend `M`: the only evaluation step that needs a math
/// backend (error on the reference's raw triples, timing on generic ones scaled by 3.7).
fn raw_rows<T: Real, M: Math<T>, const N: usize>(ctx: &mut Ctx, recs: &[Record]) {
    let mut out = [T::ZERO; N];
    let err = raw_inputs::<T>(recs)
        .iter()
        .zip(recs)
        .map(|(v, r)| {
            raw_call_arr::<T, M, N>(*v, &mut out);
            max_err(&out, &r.values[..N])
        })
        .fold(0.0, f64::max);
    let timed: Vec<[T; 3]> = directions::<T>(TIMED)
        .iter()
        .map(|d| d.to_array().map(|v| v * T::from_f64(3.7)))
        .collect();
    let mut k = 0;
    let t = ctx.time::<T, N>(|| {
        k = (k + 1) % TIMED;
        raw_call_arr::<T, M, N>(timed[k], black_box(&mut out));
    });
    ctx.push::<T, N>("eval normalise+basis", M::NAME, "-", "-", t, err, None);
}

// ---------------------------------------------------------------- projection

/// The test scene: a sky (radiance `SKY` above the horizon, `GROUND` below) and a sun (a
/// disk of half-angle `SUN_ALPHA` and radiance `SUN` about `sun_dir`, fully above the
/// horizon).
const SKY: f64 = 1.0;
const GROUND: f64 = 0.25;
const SUN: f64 = 20.0;
const SUN_ALPHA: f64 = 0.15;
const FACE: usize = 128;

fn sun_dir<T: Real>() -> Direction<T>
where
    Libm: Math<T>,
{
    Direction::new_with::<Libm>(T::from_f64(0.3), T::from_f64(-0.5), T::from_f64(0.8)).unwrap()
}

/// The scene's radiance at `d` (the disk edge decided in f64 so every precision renders the
/// same texels).
fn scene(d: [f64; 3]) -> f64 {
    let s = sun_dir::<f64>();
    let sky = if d[2] > 0.0 { SKY } else { GROUND };
    let cos = d[0] * s.x() + d[1] * s.y() + d[2] * s.z();
    sky + if cos >= SUN_ALPHA.cos() { SUN } else { 0.0 }
}

/// `‖f‖² = ∫ f²`: the two hemispheres, plus the sun disk (solid angle `Ω = 4π sin²(α/2)`)
/// over the sky: `∫ (SKY + SUN)² − SKY²` on the disk.
fn scene_norm_sq() -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let omega = 2.0 * two_pi * (SUN_ALPHA / 2.0).sin().powi(2);
    two_pi * (SKY * SKY + GROUND * GROUND) + omega * ((SKY + SUN).powi(2) - SKY * SKY)
}

/// The scene's exact coefficients (closed forms of the hemisphere and cone lights, in f64).
fn scene_exact<const N: usize>() -> Sh<f64, N> {
    let sky = Light::hemisphere(Direction::Z, [SKY], [GROUND]).unwrap();
    let sun = Light::cone_radiance_with::<Libm>(sun_dir(), SUN_ALPHA, [SUN]).unwrap();
    let mut a = [Sh::<f64, N>::zero()];
    sky.add_to(&mut a);
    sun.add_to(&mut a);
    a[0]
}

/// The scene rendered into a cube map (texel centres, libm directions).
fn scene_faces<T: Real>() -> Vec<Vec<[T; 1]>> {
    Face::ALL
        .iter()
        .map(|&face| {
            let mut v = Vec::with_capacity(FACE * FACE);
            for j in 0..FACE {
                for i in 0..FACE {
                    let d = texel_direction::<f64, Libm>(CubeLayout::OpenGl, face, i, j, FACE);
                    v.push([T::from_f64(scene(d.to_array()))]);
                }
            }
            v
        })
        .collect()
}

/// The cube-map rows with backend `M` for the texel directions and solid angles.
fn project_rows<T: Real, M: Math<T>, const N: usize>(ctx: &mut Ctx, faces: &[Vec<[T; 1]>]) {
    let exact = scene_exact::<N>();
    let norm = exact.norm_squared().sqrt();
    let trunc = ((scene_norm_sq() - exact.norm_squared()).max(0.0)).sqrt() / scene_norm_sq().sqrt();
    let cube = CubeMap::new(core::array::from_fn(|f| &faces[f][..]), CubeLayout::OpenGl)
        .expect("six square faces");
    for (sum, name) in [
        (Summation::Plain, "plain"),
        (Summation::Compensated, "compensated"),
    ] {
        let [a] = cube.project_with_math::<M, N>(sum).expect("finite texels");
        let err = (a.cast::<f64>() - exact).norm_squared().sqrt() / norm;
        let t = ctx
            .time::<T, N>(|| {
                black_box(black_box(&cube).project_with_math::<M, N>(sum).ok());
            })
            .per((6 * FACE * FACE) as f64);
        let op = "project cube 6x128²";
        ctx.push::<T, N>(op, M::NAME, "-", name, t, err, Some(trunc));
    }
}

// ---------------------------------------------------------------- rotation

/// The test rotation: 0.7 rad about (1, 2, 3)/√14, as a unit quaternion computed in f64.
fn test_rotation<T: Real>() -> Rotation<T>
where
    Libm: Math<T>,
{
    let (s, c) = (0.35f64.sin(), 0.35f64.cos());
    let n = 14f64.sqrt();
    let q = [c, s / n, 2.0 * s / n, 3.0 * s / n].map(T::from_f64);
    Rotation::from_quaternion(q[0], q[1], q[2], q[3]).expect("unit quaternion")
}

/// Rotation rows are timed against the floor at `K = Σ_{l≤L}(2l+1)²` outputs, one per
/// band-matrix entry (as `benches/rotation.rs` does): a rotation's natural unit of work.
fn rotation_rows<T: Real, const N: usize, const K: usize>(ctx: &mut Ctx)
where
    Libm: Math<T>,
{
    let f = test_coeffs::<T, N>();
    let f64s = f.cast::<f64>();
    let r64 = test_rotation::<f64>().inverse();
    // g(ω) = f(Rᵀω), projected exactly (band-limited, so Gauss–Legendre of degree L is exact).
    let [want] = shkernel::project::project_exact::<f64, N, 1>(|d| [f64s.eval(r64.apply(d))])
        .expect("finite");
    let norm = f64s.norm_squared().sqrt();
    let err_of = |g: &Sh<T, N>| (g.cast::<f64>() - want).norm_squared().sqrt() / norm;
    let r = test_rotation::<T>();
    let rgb = [f, f * T::from_f64(0.5), f * T::from_f64(-0.25)];
    #[derive(Clone, Copy, PartialEq)]
    enum M {
        Sampling,
        Zxzxz,
        Ivanic,
    }
    for (method, which) in [
        ("sampling", M::Sampling),
        ("zxzxz", M::Zxzxz),
        ("ivanic", M::Ivanic),
    ] {
        let rot = |x: &[Sh<T, N>; 1]| match which {
            M::Sampling => r.rotate_sampling(x),
            M::Zxzxz => r.rotate_zxzxz(x),
            M::Ivanic => r.rotate_ivanic(x),
        };
        let [g] = rot(&[f]);
        let err = err_of(&g);
        let t = ctx.time::<T, K>(|| {
            black_box(rot(black_box(&[f])));
        });
        ctx.push::<T, N>("rotate 1 vector", "-", method, "-", t, err, None);
        let rgb_rot = |x: &[Sh<T, N>; 3]| match which {
            M::Sampling => r.rotate_sampling(x),
            M::Zxzxz => r.rotate_zxzxz(x),
            M::Ivanic => r.rotate_ivanic(x),
        };
        // Channel c is s_c·f, so its reference is s_c·want and its error relative to ‖s_c·f‖.
        let err = rgb_rot(&rgb)
            .iter()
            .zip([1.0, 0.5, -0.25])
            .map(|(g, sc)| (g.cast::<f64>() - want * sc).norm_squared().sqrt() / (norm * sc.abs()))
            .fold(0.0, f64::max);
        let t = ctx.time::<T, K>(|| {
            black_box(rgb_rot(black_box(&rgb)));
        });
        ctx.push::<T, N>("rotate RGB", "-", method, "-", t, err, None);
        let build = || -> shkernel::ShRotation<T, N, K> {
            match which {
                M::Sampling => black_box(&r).matrix_sampling(),
                M::Zxzxz => black_box(&r).matrix_zxzxz(),
                M::Ivanic => black_box(&r).matrix_ivanic(),
            }
        };
        let m = build();
        let err = err_of(&m.apply(&f));
        let t = ctx.time::<T, K>(|| {
            black_box(build());
        });
        ctx.push::<T, N>("rotation matrix build", "-", method, "-", t, err, None);
        let t = ctx.time::<T, K>(|| {
            black_box(black_box(&m).apply(black_box(&f)));
        });
        ctx.push::<T, N>("rotation matrix apply", "-", method, "-", t, err, None);
    }
}

// ---------------------------------------------------------------- output

fn fmt_e(e: f64) -> String {
    if e == 0.0 {
        "0".into()
    } else {
        format!("{e:.1e}")
    }
}

/// A row with its timing summarised.
struct Report<'a> {
    row: &'a Row,
    t: Summary,
}

const COLUMNS: [&str; 12] = [
    "operation",
    "L",
    "prec",
    "backend",
    "method",
    "summation",
    "ns/op",
    "× floor",
    "error",
    "truncation",
    "floor ns",
    "quiet pairs",
];

/// One row's cells, in [`COLUMNS`] order, shared by the table and the CSV.
fn cells(r: &Report) -> [String; 12] {
    [
        r.row.op.to_string(),
        r.row.l.to_string(),
        r.row.prec.to_string(),
        r.row.backend.to_string(),
        r.row.method.to_string(),
        r.row.sum.to_string(),
        format!("{:.1}", r.t.ns),
        format!("{:.2}", r.t.ratio),
        fmt_e(r.row.error),
        r.row.truncation.map_or("-".into(), fmt_e),
        format!("{:.1}", r.t.floor_ns),
        format!(
            "{}/{}{}",
            r.t.quiet,
            r.t.pairs,
            if r.t.fallback { " (all used)" } else { "" }
        ),
    ]
}

fn table(rows: &[Report]) -> String {
    let mut s = format!(
        "| {} |\n|---|---:|---|---|---|---|---:|---:|---:|---:|---:|---:|\n",
        COLUMNS.join(" | ")
    );
    for r in rows {
        let _ = writeln!(s, "| {} |", cells(r).join(" | "));
    }
    s
}

fn csv(rows: &[Report]) -> String {
    let mut s = COLUMNS.join(",") + "\n";
    for r in rows {
        let _ = writeln!(s, "{}", cells(r).join(","));
    }
    s
}

/// Error vs time on log–log axes, one colour per operation, the Pareto front of each
/// operation (no other configuration of it both faster and more accurate) joined by a line.
fn svg(rows: &[Report]) -> String {
    const W: f64 = 960.0;
    const H: f64 = 640.0;
    const PAD: f64 = 70.0;
    const COLOURS: [&str; 10] = [
        "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
        "#bcbd22", "#17becf",
    ];
    let floor_err = 1e-17;
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for r in rows {
        let (x, y) = (r.t.ns.log10(), r.row.error.max(floor_err).log10());
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let (x0, x1, y0, y1) = (x0.floor(), x1.ceil(), y0.floor(), y1.ceil());
    let px = |x: f64| PAD + (x - x0) / (x1 - x0) * (W - 2.0 * PAD);
    let py = |y: f64| H - PAD - (y - y0) / (y1 - y0) * (H - 2.0 * PAD);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{W}\" height=\"{H}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    for e in x0 as i32..=x1 as i32 {
        let x = px(e as f64);
        let _ = writeln!(
            s,
            "<line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" stroke=\"#ddd\"/><text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">1e{e} ns</text>",
            PAD,
            H - PAD,
            H - PAD + 18.0
        );
    }
    for e in y0 as i32..=y1 as i32 {
        let y = py(e as f64);
        let _ = writeln!(
            s,
            "<line x1=\"{PAD}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{e}</text>",
            W - PAD,
            PAD - 6.0,
            y + 4.0
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">time per operation (log)</text><text x=\"16\" y=\"{}\" transform=\"rotate(-90 16 {})\" text-anchor=\"middle\">error vs reference (log)</text>",
        W / 2.0,
        H - 20.0,
        H / 2.0,
        H / 2.0
    );
    let mut ops: Vec<&str> = rows.iter().map(|r| r.row.op).collect();
    ops.dedup();
    ops.sort();
    ops.dedup();
    for (k, op) in ops.iter().enumerate() {
        let c = COLOURS[k % COLOURS.len()];
        let mut pts: Vec<(f64, f64, String)> = rows
            .iter()
            .filter(|r| r.row.op == *op)
            .map(|r| {
                (
                    r.t.ns.log10(),
                    r.row.error.max(floor_err).log10(),
                    format!(
                        "{} L={} {} {} {} {}",
                        r.row.op, r.row.l, r.row.prec, r.row.backend, r.row.method, r.row.sum
                    ),
                )
            })
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (x, y, label) in &pts {
            let _ = writeln!(
                s,
                "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{c}\" fill-opacity=\"0.6\"><title>{label}</title></circle>",
                px(*x),
                py(*y)
            );
        }
        let mut best = f64::MAX;
        let front: Vec<String> = pts
            .iter()
            .filter(|p| {
                let keep = p.1 < best;
                best = best.min(p.1);
                keep
            })
            .map(|p| format!("{:.1},{:.1}", px(p.0), py(p.1)))
            .collect();
        let _ = writeln!(
            s,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{c}\" stroke-width=\"1.5\"/>",
            front.join(" ")
        );
        let _ = writeln!(
            s,
            "<rect x=\"{}\" y=\"{}\" width=\"10\" height=\"10\" fill=\"{c}\"/><text x=\"{}\" y=\"{}\">{op}</text>",
            W - PAD - 190.0,
            PAD + 16.0 * k as f64,
            W - PAD - 175.0,
            PAD + 16.0 * k as f64 + 9.0
        );
    }
    s.push_str("</svg>\n");
    s
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let mut ctx = Ctx {
        quick,
        budget: Duration::from_millis(if quick { 15 } else { 80 }),
        rows: Vec::new(),
    };
    let start = Instant::now();
    let (_, ref64) = read_reference("eval_f64_l32.bin");
    let (_, ref32) = read_reference("eval_f32_l64.bin");
    macro_rules! eval_l {
        ($l:literal, $n:literal) => {
            if ctx.wants($l) {
                eval_rows::<f32, $n>(&mut ctx, &ref32);
                // micromath's f64 is libm's: only f32 compares the backends.
                raw_rows::<f32, Micromath<0>, $n>(&mut ctx, &ref32);
                raw_rows::<f32, Micromath<1>, $n>(&mut ctx, &ref32);
                raw_rows::<f32, Micromath<2>, $n>(&mut ctx, &ref32);
                raw_rows::<f32, Micromath<3>, $n>(&mut ctx, &ref32);
                eval_rows::<f64, $n>(&mut ctx, &ref64);
            }
        };
    }
    let (f32s, f64s) = (scene_faces::<f32>(), scene_faces::<f64>());
    macro_rules! project_l {
        ($l:literal, $n:literal) => {
            if ctx.wants($l) && $l <= 16 {
                project_rows::<f32, Libm, $n>(&mut ctx, &f32s);
                project_rows::<f32, Micromath<2>, $n>(&mut ctx, &f32s);
                project_rows::<f64, Libm, $n>(&mut ctx, &f64s);
            }
        };
    }
    macro_rules! rotation_l {
        ($l:literal, $n:literal) => {
            if ctx.wants($l) && $l <= 16 {
                rotation_rows::<f32, $n, { block_len($l) }>(&mut ctx);
                rotation_rows::<f64, $n, { block_len($l) }>(&mut ctx);
            }
        };
    }
    let passes = if quick { 1 } else { PASSES };
    for _ in 0..passes {
        for_each_l!(eval_l);
        for_each_l!(project_l);
        for_each_l!(rotation_l);
    }

    let probes: Vec<f64> = ctx
        .rows
        .iter()
        .flat_map(|r| &r.passes)
        .flat_map(|t| &t.0)
        .map(|p| p.probe)
        .collect();
    let reference = probe_reference(&probes);
    let report: Vec<Report> = ctx
        .rows
        .iter()
        .map(|row| Report {
            row,
            t: row.summary(reference),
        })
        .collect();
    let (quiet, pairs) = report
        .iter()
        .fold((0, 0), |(q, n), r| (q + r.t.quiet, n + r.t.pairs));
    let mut md = table(&report);
    let _ = writeln!(
        md,
        "\nTimes are medians over the pairs of batches that ran with no other thread on the core \
         (both contention probes within {QUIET}× of the run's 1st percentile): {quiet} of {pairs} pairs. \
         Each row reports its fastest pass (of {passes}); a pass with fewer than \
         {MIN_QUIET} quiet pairs uses all of its pairs (marked \"all used\")."
    );
    println!("{md}");
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target"))
        .join("tradeoff");
    std::fs::create_dir_all(&dir).expect("create the output folder");
    for (name, text) in [
        ("tradeoff.md", md),
        ("tradeoff.csv", csv(&report)),
        ("pareto.svg", svg(&report)),
    ] {
        std::fs::write(dir.join(name), text).expect("write the report");
    }
    println!(
        "{} configurations in {:.0} s; wrote tradeoff.md, tradeoff.csv and pareto.svg to {}",
        ctx.rows.len(),
        start.elapsed().as_secs_f64(),
        dir.display()
    );
}
