//! Deterministic cost of one operation on the target: instructions executed and stack used.
//!
//! Instructions: QEMU runs with `-icount shift=0`, so virtual time advances exactly 1 ns per
//! guest instruction. On Arm, SysTick (clocked from the core clock) then counts instructions in
//! fixed units; the unit is calibrated at start-up against `cortex_m::asm::delay(n)`, a loop of
//! exactly `2(n+1)` instructions. On RISC-V, `minstret` counts retired instructions directly.
//! An operation runs [`REPS`] times through a function pointer; the same loop around an empty
//! function is subtracted, so a figure is the operation itself including its call, the loads
//! of its inputs and the stores of its result.
//!
//! Stack (Arm): the words below the current stack pointer are painted with a pattern, the
//! operation runs once, and the lowest overwritten word gives its high-water mark.

use core::hint::black_box;

/// Repetitions per measurement: enough that SysTick's unit (≈ 40 instructions on mps2-an386)
/// resolves a fraction of an instruction per call.
pub const REPS: u32 = 1000;

#[cfg(target_arch = "arm")]
mod counter {
    use cortex_m::peripheral::{syst::SystClkSource, SYST};

    const WRAP: u32 = 1 << 24;

    /// Start SysTick free-running from the core clock (no interrupt). The peripherals can be
    /// taken once: later calls find SysTick already running.
    pub fn init() -> bool {
        if let Some(mut p) = cortex_m::Peripherals::take() {
            p.SYST.set_clock_source(SystClkSource::Core);
            p.SYST.set_reload(WRAP - 1);
            p.SYST.clear_current();
            p.SYST.enable_counter();
        }
        true
    }

    /// A monotonic reading in SysTick units (the counter counts down; one wrap at most between
    /// two readings, which bounds a measurement to about 670 M instructions).
    pub fn now() -> u32 {
        WRAP - 1 - SYST::get_current()
    }

    /// Elapsed units between two readings.
    pub fn elapsed(t0: u32, t1: u32) -> u32 {
        t1.wrapping_sub(t0) & (WRAP - 1)
    }

    /// Instructions per SysTick unit, measured on a loop of known length.
    pub fn unit() -> f64 {
        const N: u32 = 200_000;
        let t0 = now();
        cortex_m::asm::delay(N);
        let t1 = now();
        2.0 * (N as f64 + 1.0) / elapsed(t0, t1) as f64
    }
}

#[cfg(target_arch = "riscv32")]
mod counter {
    pub fn init() -> bool {
        true
    }
    pub fn now() -> u32 {
        riscv::register::minstret::read() as u32
    }
    pub fn elapsed(t0: u32, t1: u32) -> u32 {
        t1.wrapping_sub(t0)
    }
    pub fn unit() -> f64 {
        1.0
    }
}

/// A calibrated instruction counter.
pub struct Counter {
    unit: f64,
    empty: f64,
}

fn empty() {}

fn units(op: fn()) -> f64 {
    let op = black_box(op);
    let t0 = counter::now();
    for _ in 0..REPS {
        op();
    }
    counter::elapsed(t0, counter::now()) as f64
}

impl Counter {
    /// Start the hardware counter and calibrate it; `None` where the board has no usable
    /// counter (it then does not advance).
    pub fn new() -> Option<Self> {
        if !counter::init() {
            return None;
        }
        let unit = counter::unit();
        if !unit.is_finite() {
            return None;
        }
        Some(Self {
            unit,
            empty: units(empty),
        })
    }

    /// Instructions per SysTick unit (1 on RISC-V).
    pub fn unit(&self) -> f64 {
        self.unit
    }

    /// Instructions of one call of `op`.
    pub fn instructions(&self, op: fn()) -> f64 {
        (units(op) - self.empty) * self.unit / REPS as f64
    }
}

/// Bytes of stack `op` uses below its caller's frame; `None` where not measured (RISC-V).
#[cfg(target_arch = "arm")]
pub fn stack_bytes(op: fn()) -> Option<usize> {
    const PATTERN: u32 = 0x5A5A_A5A5;
    // Well below the free RAM on every board's map (16 KiB on the micro:bit) and above any
    // operation measured here.
    const WINDOW: usize = 4096;
    let sp = cortex_m::register::msp::read() as usize;
    let bottom = sp - WINDOW;
    let op = black_box(op);
    for a in (bottom..sp).step_by(4) {
        // SAFETY: [sp − WINDOW, sp) is free stack: below the live stack pointer, inside RAM
        // (the maps leave far more than WINDOW for the stack), with no interrupts enabled and a
        // single thread, so nothing else reads or writes it.
        #[allow(unsafe_code)]
        unsafe {
            core::ptr::write_volatile(a as *mut u32, PATTERN)
        };
    }
    op();
    let first_used = (bottom..sp).step_by(4).find(|&a| {
        // SAFETY: as above; reading back words this function painted.
        #[allow(unsafe_code)]
        let w = unsafe { core::ptr::read_volatile(a as *const u32) };
        w != PATTERN
    });
    Some(first_used.map_or(0, |a| sp - a))
}

/// Bytes of stack `op` uses below its caller's frame; `None` where not measured (RISC-V).
#[cfg(target_arch = "riscv32")]
pub fn stack_bytes(_op: fn()) -> Option<usize> {
    None
}
