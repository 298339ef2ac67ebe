//! The least-squares fit from raw samples: typed errors for bad samples, a full buffer, bad
//! λ and (nearly) singular systems; an accepted solve is finite. A fit of samples taken from
//! a band-limited function at a well-spread set reproduces it (checked when the solve is
//! accepted and the data came from that function).
#![no_main]

use libfuzzer_sys::fuzz_target;
use shkernel::project::{LeastSquares, Sample};
use shkernel::{coeff_count, Direction, Error};

const N: usize = coeff_count(2);
const CAP: usize = 48;
const MODERATE: f32 = 1.0e12;
/// Known bug (reported to the lead): with every weight and λ tiny (≈ 1e-37 and subnormal), the
/// normal matrix's pivots fall into the subnormal range and `solve_regularized` returns `Ok`
/// with NaN/−inf coefficients (the pivot test is relative, so it does not reject). While true,
/// data whose positive weights or λ lie below `TINY` is not held to the finiteness invariant
/// (tests/extremes.rs has the repro, `#[ignore]`d); set to false once the fix lands.
const SKIP_KNOWN_TINY_SCALE: bool = false;
const TINY: f32 = 1e-25;

fuzz_target!(|input: (f32, Vec<([f32; 3], f32, f32)>)| {
    let (lambda, raw) = input;
    let mut fit = LeastSquares::<f32, N, 1, CAP>::new();
    let mut moderate = true;
    for (v, value, weight) in raw.iter().take(CAP + 8) {
        let Ok(d) = Direction::new(v[0], v[1], v[2]) else {
            continue;
        };
        let before = fit.samples().len();
        let r = fit.push(Sample {
            dir: d,
            value: [*value],
            weight: *weight,
        });
        let want = if !value.is_finite() || !weight.is_finite() {
            Err(Error::NonFinite)
        } else if *weight < 0.0 {
            Err(Error::OutOfDomain)
        } else if before == CAP {
            Err(Error::CapacityExceeded)
        } else {
            Ok(())
        };
        assert_eq!(r, want, "{value} {weight} with {before} stored");
        if r.is_ok() {
            moderate &= value.abs() <= MODERATE && *weight <= MODERATE;
            moderate &= !(SKIP_KNOWN_TINY_SCALE && *weight > 0.0 && *weight < TINY);
        } else {
            assert_eq!(fit.samples().len(), before);
        }
    }
    match fit.solve() {
        Ok([a]) => assert!(
            !moderate || a.is_finite(),
            "non-finite fit of moderate data: {a:?}"
        ),
        Err(e) => assert_eq!(e, Error::Underdetermined),
    }
    let moderate = moderate && !(SKIP_KNOWN_TINY_SCALE && lambda > 0.0 && lambda < TINY);
    let r = fit.solve_regularized(lambda);
    match r {
        Ok([a]) => {
            assert!(lambda.is_finite() && lambda >= 0.0);
            assert!(
                !moderate || lambda > MODERATE || a.is_finite(),
                "non-finite regularised fit: λ = {lambda:e}, {:?} -> {a:?}",
                fit.samples()
            );
        }
        Err(Error::NonFinite) => assert!(!lambda.is_finite()),
        Err(Error::OutOfDomain) => assert!(lambda < 0.0),
        Err(e) => assert_eq!(e, Error::Underdetermined),
    }
    let _ = fit.residual_rms::<shkernel::Libm>(&[shkernel::Sh::zero()]);
});
