//! Whether another thread shared the core while a benchmark ran: `cargo bench --bench
//! contention` (about 20 s).
//!
//! Times, in rotation, a [`contention_probe`], then one-direction
//! evaluation in `f32` at `L = 2, 4, 8, 16` (the band limits of the evaluation goals), each next
//! to the floor at the same `N`, in windows of 5 000 calls, for 20 s. It then groups the windows
//! by how slow their probe was against the run's 1st-percentile probe and prints, per group, the
//! share of windows and the median × floor of each kernel (ratios within one window).
//!
//! On an idle core every window lands in the first groups. On a host whose cores are shared
//! with other tenants the table splits into two regimes: a quiet one, where the ratios are the
//! kernels' own, and a contended one (probe 1.4× slower or more), where the throughput-bound
//! kernels (`L = 2, 4`) slow while the latency-bound floor does not, and their ratios nearly
//! double (see [`contention_probe`]); the `L = 8` kernel's hardly moves. The regimes
//! last seconds to minutes, so a criterion run of a few seconds usually falls wholly into one of
//! them: that is why the README quotes the fastest of several runs next to their median.
//!
//! Under `cargo test --benches` it runs for 0.2 s and checks only that every window was grouped.

// The band-limit list (`for_each_l!`) is for the other benches.
#[allow(unused_macros)]
mod common;

use std::hint::black_box;
use std::time::Instant;

use common::{
    basis_call_dir, contention_probe, directions, floor, floor_args, median, probe_reference,
};
use shkernel::Direction;

/// Calls per timed window.
const CALLS: usize = 5_000;

/// Directions cycled through, as in `benches/eval.rs`.
const DIRS: usize = 64;

/// The band limits timed, and so the table's columns (in step with the `ratio` calls in `main`).
const LS: [usize; 4] = [2, 4, 8, 16];

/// One window: the probe, then each band limit's kernel time over its floor time.
struct Window {
    probe: f64,
    ratio: [f64; LS.len()],
}

/// Time per call of `CALLS` one-direction evaluations at `N = (L+1)²`, cycling through `dirs`.
fn kernel<const N: usize>(dirs: &[Direction<f32>], out: &mut [f32; N]) -> f64 {
    let t0 = Instant::now();
    for i in 0..CALLS {
        basis_call_dir(dirs[i % DIRS], black_box(&mut *out));
    }
    t0.elapsed().as_secs_f64() / CALLS as f64
}

/// Time per call of `CALLS` floor calls at `N`.
fn floor_time<const N: usize>(out: &mut [f32; N]) -> f64 {
    let (x, y) = floor_args::<f32>();
    let t0 = Instant::now();
    for _ in 0..CALLS {
        floor(black_box(x), black_box(y), black_box(&mut *out));
    }
    t0.elapsed().as_secs_f64() / CALLS as f64
}

/// The kernel's time over the floor's at `N`, timed back to back.
fn ratio<const N: usize>(dirs: &[Direction<f32>]) -> f64 {
    let mut out = [0f32; N];
    let k = kernel(dirs, &mut out);
    k / floor_time(&mut out)
}

fn main() {
    let bench = std::env::args().any(|a| a == "--bench");
    let seconds = if bench { 20.0 } else { 0.2 };
    let dirs = directions::<f32>(DIRS);
    let mut windows = Vec::new();
    let start = Instant::now();
    while start.elapsed().as_secs_f64() < seconds {
        windows.push(Window {
            probe: contention_probe(),
            ratio: [
                ratio::<9>(&dirs),
                ratio::<25>(&dirs),
                ratio::<81>(&dirs),
                ratio::<289>(&dirs),
            ],
        });
    }
    let probes: Vec<f64> = windows.iter().map(|w| w.probe).collect();
    let reference = probe_reference(&probes);

    println!(
        "{} windows in {seconds:.0} s (f32, one direction, × floor within each window)\n",
        windows.len()
    );
    let cols: Vec<String> = LS.iter().map(|l| format!("L = {l}")).collect();
    println!(
        "| probe / 1st percentile | windows | share | {} |",
        cols.join(" | ")
    );
    println!("|---|---:|---:|{}", "---:|".repeat(LS.len()));
    let edges = [0.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, f64::INFINITY];
    let mut timed = 0;
    for e in edges.windows(2) {
        let group: Vec<&Window> = windows
            .iter()
            .filter(|w| (e[0]..e[1]).contains(&(w.probe / reference)))
            .collect();
        if group.is_empty() {
            continue;
        }
        timed += group.len();
        let label = if e[0] == 0.0 {
            format!("< {:.1}", e[1])
        } else if e[1].is_infinite() {
            format!("≥ {:.1}", e[0])
        } else {
            format!("{:.1}–{:.1}", e[0], e[1])
        };
        let medians: Vec<String> = (0..LS.len())
            .map(|j| format!("{:.2}", median(group.iter().map(|w| w.ratio[j]).collect())))
            .collect();
        println!(
            "| {label} | {} | {:.0} % | {} |",
            group.len(),
            100.0 * group.len() as f64 / windows.len() as f64,
            medians.join(" | ")
        );
    }
    assert_eq!(timed, windows.len(), "every window falls in one group");
}
