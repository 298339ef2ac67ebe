//! Evaluate, and project a stream of samples (the checked accumulator, compensated summation).
#![no_std]
#![no_main]

#[cortex_m_rt::entry]
fn main() -> ! {
    shkernel_size_probe::ops::run::<true, false>()
}
