//! The kernel's `defmt` feature: every public type implements `defmt::Format` (checked at
//! compile time below), and values are logged through `defmt-semihosting` on the Arm boards
//! (decode with `defmt-print -e ELF`; the verdict is the exit status). On RISC-V, where
//! defmt-semihosting has no transport, only the compile-time check runs.
#![no_std]
#![no_main]

#[cfg(target_arch = "arm")]
use defmt_semihosting as _;
use shkernel::{
    coeff_count, Complex, ComplexSh, Direction, Error, Libm, Micromath, Rotation, Sh, ShRotation,
};
use shkernel_firmware::check::basis_matches;
use shkernel_firmware::reference::F32_L4;

const L2: usize = coeff_count(2);

/// Fails to compile unless every public type of the crate implements `defmt::Format`.
#[allow(dead_code)]
fn public_types_are_format() {
    fn format<T: defmt::Format>() {}
    const K2: usize = shkernel::rotation::block_len(2);
    format::<Direction<f32>>();
    format::<Error>();
    format::<Sh<f32, L2>>();
    format::<shkernel::Bands<'static, f32>>();
    format::<shkernel::BandsMut<'static, f32>>();
    format::<Complex<f32>>();
    format::<ComplexSh<f32, L2>>();
    format::<Libm>();
    format::<Micromath<2>>();
    format::<Rotation<f32>>();
    format::<ShRotation<f32, L2, K2>>();
    format::<shkernel::Light<f32, 3>>();
    format::<shkernel::LightSet<f32, 3, 4>>();
    format::<shkernel::Zonal<f32, 3>>();
    format::<shkernel::window::Window<f32>>();
    format::<shkernel::window::WindowKind>();
    format::<shkernel::Accumulator<f32, L2, 3>>();
    format::<shkernel::Summation>();
    format::<shkernel::project::Sample<f32, 3>>();
    format::<shkernel::project::Face>();
    format::<shkernel::CubeLayout>();
    format::<shkernel::CubeMap<'static, f32, 3>>();
    format::<shkernel::project::EquirectMap<'static, f32, 3>>();
    format::<shkernel::project::SplitMix64>();
    format::<shkernel::project::UniformSphere<f32>>();
    format::<shkernel::project::Fibonacci<f32>>();
    format::<shkernel::project::GaussLegendre<f32>>();
    format::<shkernel::project::GaussPoints<f32>>();
    format::<shkernel::project::LeastSquares<f32, L2, 3, 16>>();
}

fn log_basis() -> bool {
    let v = F32_L4[0].v;
    let d = Direction::new(v[0], v[1], v[2]);
    #[cfg(target_arch = "arm")]
    if let Ok(d) = d {
        defmt::println!("direction {}, basis {}", d, Sh::<f32, L2>::basis(d));
    }
    #[cfg(target_arch = "arm")]
    defmt::println!("rejected: {}", Direction::new(0.0f32, 0.0, 0.0).err());
    shkernel_firmware::println!();
    // What was logged is what the reference says.
    d.is_ok() && basis_matches::<f32, Libm, L2, 25>(&F32_L4[..1], 0.0)
}

shkernel_firmware::main!("defmt", &[("basis_logged_through_defmt", log_basis)]);
