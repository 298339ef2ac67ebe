//! Evaluate a coefficient vector at a direction normalised from a raw vector.
#![no_std]
#![no_main]

#[cortex_m_rt::entry]
fn main() -> ! {
    shkernel_size_probe::ops::run::<false, false>()
}
