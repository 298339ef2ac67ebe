//! Panic-freedom of shkernel's hot paths, proven at link time.
//!
//! This `no_std`, `no_main` binary for `thumbv7em-none-eabihf` (Cortex-M4F) calls every hot path
//! from its entry point `_start` with inputs the optimiser cannot see (`core::hint::black_box`)
//! and keeps every result alive the same way. Its `#[panic_handler]` refers to a symbol that is
//! defined nowhere, so:
//!
//! * if any call reachable from `_start` can still panic after optimisation (a bounds check,
//!   an `unwrap`, an overflow check, a `panic!`), the panic handler is reachable, its reference
//!   to the undefined symbol survives and **the link fails**;
//! * if the binary links, no panic path survived: the panic handler was removed as dead code.
//!
//! Built with fat LTO, one codegen unit and `panic = "abort"` at `opt-level = 3` and `"s"`
//! (`check.sh`). The `deliberate-panic` feature adds one call that can panic, and `check.sh`
//! asserts that that build fails to link, naming the symbol — so the check is not vacuous.
//!
//! Groups: evaluation and the checked direction constructors are always probed; the features
//! `accumulate` (the projection accumulator), `rotation-sampling` (`rotate` at `L ≤ 8`, the
//! sampling method) and `rotation` (rotate, both methods, the
//! explicit matrix and its `apply`) add the other hot paths, so `check.sh` can prove each
//! group on its own.
//!
//! The binary is never run (there is no vector table); only whether it links matters.
#![no_std]
#![no_main]

use core::hint::black_box;
use core::panic::PanicInfo;

#[cfg(any(feature = "rotation", feature = "rotation-sampling"))]
use shkernel::Rotation;
use shkernel::{basis_into, coeff_count, Direction, Libm, Micromath, Real, Sh};

#[cfg_attr(feature = "diagnose", allow(dead_code))]
extern "C" {
    // Deliberately defined nowhere: any surviving reference to it fails the link.
    fn shkernel_nopanic_violation_a_panic_path_survived() -> !;
}

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    #[cfg(not(feature = "diagnose"))]
    {
        // Taking the function's address is safe and is enough to need the symbol at link time.
        let f: unsafe extern "C" fn() -> ! = shkernel_nopanic_violation_a_panic_path_survived;
        black_box(f);
    }
    loop {
        core::hint::spin_loop();
    }
}

/// A value the optimiser cannot know.
#[inline(always)]
fn opaque<T: Copy>(v: T) -> T {
    black_box(v)
}

/// A direction from opaque components, unchecked (the evaluation fast path).
#[inline(always)]
fn unchecked_dir<T: Real>() -> Direction<T> {
    Direction::new_unchecked(opaque(T::ZERO), opaque(T::ZERO), opaque(T::ONE))
}

/// Evaluation: `Sh::basis`, `basis_into`, `Sh::eval` at one band limit.
#[inline(never)]
fn probe_eval<T: Real, const N: usize>() {
    let d = unchecked_dir::<T>();
    black_box(Sh::<T, N>::basis(d));
    let mut out = [T::ZERO; N];
    basis_into(d, &mut out);
    black_box(&mut out);
    let mut f = Sh::<T, N>::zero();
    black_box(&mut f);
    black_box(f.eval(d));
}

/// The checked direction constructors (every backend) followed by evaluation.
#[inline(never)]
fn probe_direction() {
    let (x, y, z) = (opaque(1.0f32), opaque(2.0f32), opaque(-3.0f32));
    if let Ok(d) = Direction::new(x, y, z) {
        black_box(Sh::<f32, { coeff_count(4) }>::basis(d));
    }
    let _ = black_box(Direction::new_with::<Micromath<0>>(x, y, z));
    let _ = black_box(Direction::new_with::<Micromath<2>>(x, y, z));
    let _ = black_box(Direction::<f32>::new_with::<Libm>(x, y, z));
    let _ = black_box(Direction::<f64>::new(
        opaque(1.0f64),
        opaque(0.0f64),
        opaque(0.0f64),
    ));
}

/// An identity-valued rotation the optimiser cannot see through.
#[cfg(any(feature = "rotation", feature = "rotation-sampling"))]
#[inline(always)]
fn opaque_rotation<T: Real>() -> Rotation<T> {
    let (o, i) = (T::ZERO, T::ONE);
    Rotation::from_matrix_unchecked([
        [opaque(i), opaque(o), opaque(o)],
        [opaque(o), opaque(i), opaque(o)],
        [opaque(o), opaque(o), opaque(i)],
    ])
}

/// Rotation by the default method (`rotate`: sampling up to L = 12 in f32, recurrence above)
/// and by the sampling method explicitly.
#[cfg(any(feature = "rotation", feature = "rotation-sampling"))]
#[inline(never)]
fn probe_rotate_sampling<T: Real, const N: usize>() {
    let r = opaque_rotation::<T>();
    let mut f = Sh::<T, N>::zero();
    black_box(&mut f);
    black_box(r.rotate(&f));
    black_box(r.rotate_sampling(core::array::from_ref(&f)));
}

/// Rotation by the Ivanic–Ruedenberg recurrence.
#[cfg(feature = "rotation")]
#[inline(never)]
fn probe_rotate_ivanic<T: Real, const N: usize>() {
    let r = opaque_rotation::<T>();
    let mut f = Sh::<T, N>::zero();
    black_box(&mut f);
    black_box(r.rotate_ivanic(core::array::from_ref(&f)));
}

/// Building the explicit block matrix, and applying it (the "apply" hot path).
#[cfg(feature = "rotation")]
#[inline(never)]
fn probe_rotation_matrix<T: Real, const N: usize, const K: usize>() {
    let m = opaque_rotation::<T>().matrix::<N, K>();
    black_box(&m);
    let mut f = Sh::<T, N>::zero();
    black_box(&mut f);
    black_box(m.apply(&f));
}

#[cfg(feature = "rotation")]
#[inline(never)]
fn probe_rotation_apply<T: Real, const N: usize, const K: usize>() {
    let mut m = shkernel::ShRotation::<T, N, K>::identity();
    black_box(&mut m);
    let mut f = Sh::<T, N>::zero();
    black_box(&mut f);
    black_box(m.apply(&f));
}

/// Accumulation: the checked `add`, the unchecked fast paths, and `finish`, in both summation
/// modes (the compensated mode folds a block every `BLOCK` samples: that path too).
#[cfg(feature = "accumulate")]
#[inline(never)]
fn probe_accumulate<T: Real, const N: usize, const C: usize>() {
    use shkernel::project::{Accumulator, Summation};
    for mode in [Summation::Plain, Summation::Compensated] {
        let mut acc = Accumulator::<T, N, C>::new(opaque(mode));
        let d = unchecked_dir::<T>();
        let mut v = [T::ONE; C];
        black_box(&mut v);
        for _ in 0..opaque(5000usize) {
            let _ = black_box(acc.add(d, v, opaque(T::ONE)));
            acc.add_unchecked(d, v, opaque(T::HALF));
        }
        let mut y = Sh::<T, N>::zero();
        black_box(&mut y);
        acc.add_basis_unchecked(&y, v, opaque(T::ONE));
        black_box(acc.finish());
        let other = acc;
        acc.merge(black_box(&other));
        black_box(acc.finish());
    }
}

#[no_mangle]
pub extern "C" fn _start() -> ! {
    // Unrolled band limits (0..=8) and the recurrence loop (9, 16, 32, 64), both precisions.
    probe_eval::<f32, { coeff_count(0) }>();
    probe_eval::<f32, { coeff_count(1) }>();
    probe_eval::<f32, { coeff_count(2) }>();
    probe_eval::<f32, { coeff_count(3) }>();
    probe_eval::<f32, { coeff_count(4) }>();
    probe_eval::<f32, { coeff_count(5) }>();
    probe_eval::<f32, { coeff_count(6) }>();
    probe_eval::<f32, { coeff_count(7) }>();
    probe_eval::<f32, { coeff_count(8) }>();
    probe_eval::<f32, { coeff_count(9) }>();
    probe_eval::<f32, { coeff_count(16) }>();
    probe_eval::<f32, { coeff_count(32) }>();
    probe_eval::<f32, { coeff_count(64) }>();
    probe_eval::<f64, { coeff_count(2) }>();
    probe_eval::<f64, { coeff_count(8) }>();
    probe_eval::<f64, { coeff_count(9) }>();
    probe_eval::<f64, { coeff_count(32) }>();
    probe_direction();
    #[cfg(feature = "accumulate")]
    {
        probe_accumulate::<f32, { coeff_count(2) }, 1>();
        probe_accumulate::<f32, { coeff_count(2) }, 3>();
        probe_accumulate::<f32, { coeff_count(8) }, 3>();
        probe_accumulate::<f32, { coeff_count(12) }, 1>();
        probe_accumulate::<f64, { coeff_count(4) }, 3>();
    }
    #[cfg(feature = "rotation-sampling")]
    {
        // `rotate` at L ≤ 8 is the sampling method; no recurrence, no explicit matrix.
        probe_rotate_sampling::<f32, { coeff_count(2) }>();
        probe_rotate_sampling::<f32, { coeff_count(4) }>();
        probe_rotate_sampling::<f32, { coeff_count(8) }>();
        probe_rotate_sampling::<f64, { coeff_count(3) }>();
    }
    #[cfg(feature = "rotation")]
    {
        use shkernel::rotation::block_len;
        macro_rules! rot {
            ($t:ty, $($l:literal),*) => {$(
                probe_rotate_sampling::<$t, { coeff_count($l) }>();
                probe_rotate_ivanic::<$t, { coeff_count($l) }>();
                probe_rotation_matrix::<$t, { coeff_count($l) }, { block_len($l) }>();
                probe_rotation_apply::<$t, { coeff_count($l) }, { block_len($l) }>();
            )*};
        }
        rot!(f32, 2, 4, 8, 9, 16);
        rot!(f64, 3);
    }

    #[cfg(feature = "deliberate-panic")]
    {
        // An index the optimiser cannot prove in range: `Sh`'s `Index` panics when it is not.
        let s = Sh::<f32, { coeff_count(2) }>::zero();
        black_box(s[opaque(9usize)]);
    }

    loop {
        core::hint::spin_loop();
    }
}
