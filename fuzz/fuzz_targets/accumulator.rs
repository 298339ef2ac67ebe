//! The projection accumulator fed raw samples: typed errors exactly for non-finite values or
//! weights and negative weights; finite samples so large that a sum could overflow are refused
//! with `OutOfDomain`; an error leaves the state untouched (single and slice adds); and the sums
//! of every accepted sequence stay finite in both summation modes, normalised or not.
#![no_main]

use libfuzzer_sys::fuzz_target;
use shkernel::project::{Accumulator, Sample, Summation};
use shkernel::{coeff_count, Direction, Error};

const N: usize = coeff_count(3);

/// The errors the input alone determines; finite non-negative input may still be refused for
/// overflow headroom (`OutOfDomain`), which depends on what was added before.
fn expected(value: &[f32; 2], weight: f32) -> Result<(), Error> {
    if !weight.is_finite() || value.iter().any(|v| !v.is_finite()) {
        Err(Error::NonFinite)
    } else if weight < 0.0 {
        Err(Error::OutOfDomain)
    } else {
        Ok(())
    }
}

fn consistent(got: Result<(), Error>, want: Result<(), Error>) -> bool {
    match want {
        Err(e) => got == Err(e),
        Ok(()) => got.is_ok() || got == Err(Error::OutOfDomain),
    }
}

fn same(a: &Accumulator<f32, N, 2>, b: &Accumulator<f32, N, 2>) -> bool {
    let (fa, fb) = (a.finish(), b.finish());
    a.count() == b.count()
        && a.weight_sum().to_bits() == b.weight_sum().to_bits()
        && (0..2).all(|c| (0..N).all(|i| fa[c][i].to_bits() == fb[c][i].to_bits()))
}

fn all_finite(acc: &Accumulator<f32, N, 2>) -> bool {
    acc.finish().iter().all(|s| s.is_finite()) && acc.weight_sum().is_finite()
}

/// Raw samples: direction components, two channel values, weight.
type Raw = Vec<([f32; 3], [f32; 2], f32)>;

fuzz_target!(|input: (bool, Raw)| {
    let (plain, raw) = input;
    let mode = if plain {
        Summation::Plain
    } else {
        Summation::Compensated
    };
    let mut acc = Accumulator::<f32, N, 2>::new(mode);
    let mut batch = Vec::new();
    for (v, value, weight) in raw.iter().take(4096) {
        let Ok(d) = Direction::new(v[0], v[1], v[2]) else {
            continue;
        };
        let before = acc;
        let r = acc.add(d, *value, *weight);
        assert!(
            consistent(r, expected(value, *weight)),
            "{value:?} {weight}: {r:?}"
        );
        if r.is_err() {
            assert!(
                same(&before, &acc),
                "a rejected sample changed the accumulator"
            );
        }
        assert!(all_finite(&acc), "accepted samples made a sum non-finite");
        batch.push(Sample {
            dir: d,
            value: *value,
            weight: *weight,
        });
    }
    match acc.finish_normalized() {
        Ok(n) => assert!(n.iter().all(|s| s.is_finite()), "{n:?}"),
        Err(e) => assert_eq!(e, Error::OutOfDomain),
    }
    // A slice is all-or-nothing.
    let before = acc;
    let want = batch.iter().try_for_each(|s| expected(&s.value, s.weight));
    let r = acc.add_slice(&batch);
    assert!(consistent(r, want), "{r:?} vs {want:?}");
    if r.is_err() {
        assert!(
            same(&before, &acc),
            "a rejected slice changed the accumulator"
        );
    }
    assert!(all_finite(&acc));
    // Merging: count adds up.
    let mut m = Accumulator::<f32, N, 2>::new(mode);
    m.merge(&acc);
    assert_eq!(m.count(), acc.count());
});
