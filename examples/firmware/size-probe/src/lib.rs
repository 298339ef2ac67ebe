//! Shared pieces of the size probes: the band limit, opaque inputs and outputs, and a panic
//! handler without `core::fmt` (so formatting code never counts as kernel size).
#![no_std]

use core::hint::black_box;

use shkernel::project::CompensatedSum;
use shkernel::{Accumulator, Direction, Rotation, Sh};

/// The band limit under test, from the `PROBE_L` environment variable at build time (default 2).
pub const L: usize = match option_env!("PROBE_L") {
    Some(s) => parse(s),
    None => 2,
};
/// `(L+1)²`.
pub const N: usize = (L + 1) * (L + 1);

const fn parse(s: &str) -> usize {
    let b = s.as_bytes();
    let mut v = 0;
    let mut i = 0;
    while i < b.len() {
        v = v * 10 + (b[i] - b'0') as usize;
        i += 1;
    }
    v
}

/// A value the optimiser cannot see through.
#[inline(always)]
pub fn input<T>(v: T) -> T {
    black_box(v)
}

/// Consume a result so its computation is kept.
#[inline(always)]
pub fn output<T>(v: T) {
    black_box(v);
}

/// The operations the probes combine, each on opaque inputs with its result consumed. Each probe
/// links exactly the ones it calls.
pub mod ops {
    use super::*;

    /// A direction normalised from a raw vector with the backend (`Direction::new`).
    #[inline(always)]
    pub fn direction() -> Option<Direction<f32>> {
        let [x, y, z] = input([0.3f32, -0.5, 0.8]);
        Direction::new(x, y, z).ok()
    }

    /// Evaluate a coefficient vector at `d`.
    #[inline(always)]
    pub fn evaluate(d: Direction<f32>) {
        let sh: Sh<f32, N> = input(Sh::zero());
        output(sh.eval(d));
    }

    /// A compensated accumulator, the mode fixed at compile time ([`CompensatedSum`]): with the
    /// run-time `Summation` both modes' code is linked (+172 B at L = 2, M4F, micromath).
    #[inline(always)]
    pub fn accumulator() -> Accumulator<f32, N, 1, CompensatedSum> {
        Accumulator::new(CompensatedSum)
    }

    /// Add one checked sample at `d`.
    #[inline(always)]
    pub fn project(acc: &mut Accumulator<f32, N, 1, CompensatedSum>, d: Direction<f32>) {
        let [v, w] = input([1.0f32, 0.01]);
        output(acc.add(d, [v], w));
    }

    /// The probe's loop: evaluate at a normalised direction, then (if `PROJECT`) add it as a
    /// sample and finish the projection, then (if `ROTATE`) rotate the result. The flags are
    /// constants, so a probe links only the operations it turns on.
    #[inline(always)]
    pub fn run<const PROJECT: bool, const ROTATE: bool>() -> ! {
        let mut acc = accumulator();
        loop {
            if let Some(d) = direction() {
                evaluate(d);
                if PROJECT {
                    project(&mut acc, d);
                }
            }
            if PROJECT {
                let [f] = acc.finish();
                if ROTATE {
                    rotate(&f);
                } else {
                    output(f);
                }
            }
        }
    }

    /// Rotate `f` by a checked quaternion.
    #[inline(always)]
    pub fn rotate(f: &Sh<f32, N>) {
        let [qw, qx, qy, qz] = input([0.5f32, 0.5, -0.5, 0.5]);
        if let Ok(r) = Rotation::from_quaternion(qw, qx, qy, qz) {
            output(r.rotate(f));
        }
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
