//! WebAssembly exports of shkernel at band limit 2 (`f32`, 9 coefficients per function).
//!
//! All arrays live in one static scratch buffer of [`CAPACITY`] `f32`s in linear memory; the host
//! finds it with [`sh_scratch`] (a byte address), views it as a `Float32Array`, writes inputs at
//! offsets of its choice and passes those offsets (counted in `f32`s) to the functions. Status
//! returns are `0` on success and a negative code on rejected input (see [`code`]).
#![no_std]

use core::sync::atomic::{AtomicU32, Ordering::Relaxed};

use shkernel::project::CompensatedSum;
use shkernel::{coeff_count, Accumulator, Direction, Error, Rotation, Sh};

/// Coefficients per function (band limit 2).
pub const N: usize = coeff_count(2);
/// Size of the scratch buffer in `f32`s.
pub const CAPACITY: usize = 16384;

// Atomics give the buffer interior mutability without `unsafe`; on wasm32 without threads
// their relaxed loads and stores are plain memory accesses, and the host writes the same bytes
// between calls.
#[allow(clippy::declare_interior_mutable_const)]
const ZERO: AtomicU32 = AtomicU32::new(0);
static SCRATCH: [AtomicU32; CAPACITY] = [ZERO; CAPACITY];

fn get(i: usize) -> f32 {
    f32::from_bits(SCRATCH[i].load(Relaxed))
}
fn set(i: usize, v: f32) {
    SCRATCH[i].store(v.to_bits(), Relaxed);
}
fn range(off: u32, len: usize) -> Result<usize, Error> {
    let off = off as usize;
    match off.checked_add(len) {
        Some(end) if end <= CAPACITY => Ok(off),
        _ => Err(Error::SizeMismatch),
    }
}
fn read_sh(off: u32) -> Result<Sh<f32, N>, Error> {
    let o = range(off, N)?;
    Ok(Sh::from_array(core::array::from_fn(|i| get(o + i))))
}
fn write_sh(off: u32, sh: &Sh<f32, N>) -> Result<(), Error> {
    let o = range(off, N)?;
    for (i, &c) in sh.coeffs.iter().enumerate() {
        set(o + i, c);
    }
    Ok(())
}

/// The status code of a result: `0`, or the negated position of the error in this list:
/// 1 zero vector, 2 non-finite input, 3 out of domain, 4 not orthonormal, 5 not a proper
/// rotation, 6 not a unit quaternion, 7 sizes (an array does not fit the scratch buffer),
/// 99 anything else.
pub fn code(r: Result<(), Error>) -> i32 {
    match r {
        Ok(()) => 0,
        Err(Error::ZeroVector) => -1,
        Err(Error::NonFinite) => -2,
        Err(Error::OutOfDomain) => -3,
        Err(Error::NotOrthonormal) => -4,
        Err(Error::NotProperRotation) => -5,
        Err(Error::NotUnitQuaternion) => -6,
        Err(Error::SizeMismatch) => -7,
        Err(_) => -99,
    }
}

/// Byte address of the scratch buffer in linear memory.
#[no_mangle]
pub extern "C" fn sh_scratch() -> usize {
    SCRATCH.as_ptr() as usize
}

/// Capacity of the scratch buffer in `f32`s.
#[no_mangle]
pub extern "C" fn sh_capacity() -> u32 {
    CAPACITY as u32
}

/// Coefficients per function (9).
#[no_mangle]
pub extern "C" fn sh_coeff_count() -> u32 {
    N as u32
}

/// Write `Y_lm(d)`, `d = (x, y, z)/|(x, y, z)|`, to `scratch[out..out+9]`.
#[no_mangle]
pub extern "C" fn sh_basis(x: f32, y: f32, z: f32, out: u32) -> i32 {
    code(Direction::new(x, y, z).and_then(|d| write_sh(out, &Sh::basis(d))))
}

/// `f(d) = Σ a_i Y_i(d)` for the coefficients at `scratch[coeffs..coeffs+9]`; NaN when the
/// direction or the offset is rejected.
#[no_mangle]
pub extern "C" fn sh_evaluate(coeffs: u32, x: f32, y: f32, z: f32) -> f32 {
    match (read_sh(coeffs), Direction::new(x, y, z)) {
        (Ok(f), Ok(d)) => f.eval(d),
        _ => f32::NAN,
    }
}

/// Project `count` samples stored as `(x, y, z, value, weight)` at `scratch[samples..]` onto
/// bands 0–2 (compensated summation): `a_i = Σ_k weight_k · value_k · Y_i(d_k)`, written to
/// `scratch[out..out+9]`. Nothing is written if a sample is rejected.
#[no_mangle]
pub extern "C" fn sh_project(samples: u32, count: u32, out: u32) -> i32 {
    let project = || {
        let s = range(samples, 5 * count as usize)?;
        // The mode as a type: only the compensated path is linked.
        let mut acc = Accumulator::<f32, N, 1, CompensatedSum>::new(CompensatedSum);
        for k in 0..count as usize {
            let v = |j: usize| get(s + 5 * k + j);
            acc.add(Direction::new(v(0), v(1), v(2))?, [v(3)], v(4))?;
        }
        let [a] = acc.finish();
        write_sh(out, &a)
    };
    code(project())
}

/// Rotate the coefficients at `scratch[coeffs..]` by the unit quaternion `w + xi + yj + zk`
/// (a lobe at `d` moves to `q d q*`), writing them to `scratch[out..out+9]` (may equal
/// `coeffs`).
#[no_mangle]
pub extern "C" fn sh_rotate(coeffs: u32, w: f32, x: f32, y: f32, z: f32, out: u32) -> i32 {
    let rotate = || {
        let r = Rotation::from_quaternion(w, x, y, z)?;
        write_sh(out, &r.rotate(&read_sh(coeffs)?))
    };
    code(rotate())
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    core::arch::wasm32::unreachable()
}
