//! Deterministic cost on the target: instructions per operation (SysTick under `-icount
//! shift=0` on Arm, `minstret` on RISC-V) and the stack high-water mark of each operation.
//! The goals of issue 6 are checked on the Cortex-M4F, the FPU core they are stated for; the
//! other cores print their figures.
#![no_std]
#![no_main]

use core::hint::black_box;

use shkernel::{
    coeff_count, Accumulator, Direction, Libm, Math, Micromath, Rotation, Sh, Summation,
};
use shkernel_firmware::cost::{stack_bytes, Counter};
use shkernel_firmware::println;

const L2: usize = coeff_count(2);
const L4: usize = coeff_count(4);

/// A unit vector (0.48² + 0.6² + 0.64² = 1 in decimal, so unit to rounding in f32), read
/// through `black_box`.
fn unit() -> Direction<f32> {
    let [x, y, z] = black_box([0.48f32, -0.6, 0.64]);
    Direction::new_unchecked(x, y, z)
}
/// The same direction scaled by 3: what a caller with a raw vector has.
fn raw() -> [f32; 3] {
    black_box([1.44f32, -1.8, 1.92])
}
fn coeffs<const N: usize>() -> Sh<f32, N> {
    black_box(Sh::from_array([0.25; N]))
}

fn basis<const N: usize>() {
    black_box(Sh::<f32, N>::basis(unit()));
}
fn eval<const N: usize>() {
    black_box(coeffs::<N>().eval(unit()));
}
fn normalise<M: Math<f32>>() {
    let [x, y, z] = raw();
    let _ = black_box(Direction::new_with::<M>(x, y, z));
}
fn eval_raw<M: Math<f32>, const N: usize>() {
    let [x, y, z] = raw();
    if let Ok(d) = Direction::new_with::<M>(x, y, z) {
        black_box(coeffs::<N>().eval(d));
    }
}
fn rotation() -> Rotation<f32> {
    let [w, x, y, z] = black_box([0.5f32, 0.5, -0.5, 0.5]);
    Rotation::from_quaternion_unchecked(w, x, y, z)
}
fn rotate<const N: usize>() {
    let r = black_box(rotation());
    black_box(r.rotate(&coeffs::<N>()));
}
fn rotation_from_quaternion() {
    black_box(rotation());
}
/// `K` samples into a fresh accumulator (compensated summation if `COMP`); the cost of one
/// sample is `K = 2` minus `K = 1` (the second sample is a steady-state one, and creating the
/// accumulator cancels).
fn project<const N: usize, const K: usize, const COMP: bool>() {
    let summation = if COMP {
        Summation::Compensated
    } else {
        Summation::Plain
    };
    let mut acc = Accumulator::<f32, N, 1>::new(summation);
    for k in 0..K {
        let [v, w] = black_box([1.0f32 + k as f32, 0.01]);
        acc.add_unchecked(unit(), [v], w);
    }
    black_box(&acc);
}
fn eval_l2_f64() {
    let [x, y, z] = black_box([0.48f64, -0.6, 0.64]);
    let sh = black_box(Sh::<f64, L2>::from_array([0.25; L2]));
    black_box(sh.eval(Direction::new_unchecked(x, y, z)));
}

/// `(name, operation, baseline subtracted from it, instruction goal, stack goal)`; goals apply
/// to the Cortex-M4F.
type Op = (&'static str, fn(), Option<fn()>, Option<f64>, Option<usize>);
#[rustfmt::skip]
const OPS: &[Op] = &[
    ("basis L=2 f32, unit direction", basis::<L2>, None, Some(80.0), Some(512)),
    ("eval  L=2 f32, unit direction", eval::<L2>, None, Some(80.0), Some(512)),
    ("basis L=4 f32, unit direction", basis::<L4>, None, None, None),
    ("eval  L=4 f32, unit direction", eval::<L4>, None, None, None),
    ("normalise f32, libm", normalise::<Libm>, None, None, Some(512)),
    ("normalise f32, micromath+2N", normalise::<Micromath>, None, None, Some(512)),
    ("eval  L=2 f32, raw vector, libm", eval_raw::<Libm, L2>, None, None, Some(512)),
    ("eval  L=2 f32, raw vector, micromath", eval_raw::<Micromath, L2>, None, None, Some(512)),
    ("eval  L=4 f32, raw vector, libm", eval_raw::<Libm, L4>, None, None, None),
    ("eval  L=4 f32, raw vector, micromath", eval_raw::<Micromath, L4>, None, None, None),
    // The 120-instruction goal is for the fast path; compensated summation (the default) is
    // reported, at about twice the additions per coefficient.
    ("project L=2 f32, one sample (compensated)", project::<L2, 2, true>, Some(project::<L2, 1, true>), None, None),
    ("project L=2 f32, one sample (plain)", project::<L2, 2, false>, Some(project::<L2, 1, false>), Some(120.0), None),
    ("project L=4 f32, one sample (compensated)", project::<L4, 2, true>, Some(project::<L4, 1, true>), None, None),
    ("project L=4 f32, one sample (plain)", project::<L4, 2, false>, Some(project::<L4, 1, false>), None, None),
    ("project L=2 f32, accumulator + 2 samples", project::<L2, 2, true>, None, None, Some(512)),
    ("rotate L=2 f32, one vector", rotate::<L2>, None, Some(600.0), Some(512)),
    ("rotate L=4 f32, one vector", rotate::<L4>, None, None, None),
    ("rotation from quaternion f32", rotation_from_quaternion, None, None, None),
    ("eval  L=2 f64, unit direction", eval_l2_f64, None, None, None),
];

const M4F: bool = cfg!(all(target_arch = "arm", target_abi = "eabihf"));

fn table() -> bool {
    let Some(c) = Counter::new() else {
        println!("  no instruction counter on this board");
        return false;
    };
    println!("  (1 counter unit = {:.3} instructions)", c.unit());
    let mut ok = true;
    for &(name, op, base, goal_i, goal_s) in OPS {
        let n = c.instructions(op) - base.map_or(0.0, |b| c.instructions(b));
        let s = stack_bytes(op);
        match s.filter(|_| base.is_none()) {
            Some(s) => println!("  cost {name:<44} {n:>8.1} instructions {s:>5} B stack"),
            None => println!("  cost {name:<44} {n:>8.1} instructions"),
        }
        ok &= n.is_finite() && n > 0.0;
        if M4F {
            if let Some(g) = goal_i.filter(|&g| n > g) {
                println!("  over the goal of {g} instructions");
                ok = false;
            }
            if let (Some(s), Some(g)) = (s, goal_s.filter(|&g| s.unwrap_or(0) > g)) {
                println!("  {s} B stack is over the goal of {g} B");
                ok = false;
            }
        }
    }
    ok
}

/// The calibration itself: under `-icount shift=0` (1 ns per instruction) SysTick at QEMU's
/// core clock of the board (25 MHz on mps2-an386, 16 MHz on the micro:bit) must advance once
/// per 40 or 62.5 instructions; on RISC-V `minstret` counts single instructions.
fn calibration() -> bool {
    let Some(c) = Counter::new() else {
        return false;
    };
    let want = if M4F {
        40.0
    } else if cfg!(target_arch = "riscv32") {
        1.0
    } else {
        62.5
    };
    // The calibration loop has 400 002 instructions: a few instructions of call overhead
    // shift the unit by far less than 0.1 %.
    let ok = (c.unit() - want).abs() <= 1e-3 * want;
    if !ok {
        println!("  unit {:.4}, want {want}", c.unit());
    }
    ok
}

shkernel_firmware::main!(
    "cost",
    &[
        ("counter_calibration", calibration),
        ("cost_and_stack_goals", table)
    ]
);
