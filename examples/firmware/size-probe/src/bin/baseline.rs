//! The runtime and the opaque inputs/outputs alone: subtracted from every other probe.
#![no_std]
#![no_main]

use shkernel_size_probe::{input, output};

#[cortex_m_rt::entry]
fn main() -> ! {
    loop {
        output(input([0.3f32, -0.5, 0.8]));
    }
}
