//! Evaluate, project, and rotate by a checked quaternion.
#![no_std]
#![no_main]

#[cortex_m_rt::entry]
fn main() -> ! {
    shkernel_size_probe::ops::run::<true, true>()
}
