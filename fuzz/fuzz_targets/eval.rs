//! Evaluation of arbitrary coefficient vectors at directions from raw floats, every unrolled
//! band limit and the recurrence: finite and within the triangle-inequality bound; and the
//! batches at directions taken from the same floats, against single-direction evaluation.
#![no_main]

use libfuzzer_sys::fuzz_target;
use shkernel::{coeff_count, Direction};
use shkernel_fuzz::{check_basis, check_batch, check_eval};

fuzz_target!(|input: (u8, [f32; 3], [f64; 3], Vec<f32>, Vec<f64>)| {
    let (sel, v, w, a, b) = input;
    // Coefficients up to 2^100 (f32) / 2^900 (f64): Σ|a|·B_l stays far below MAX at L ≤ 64.
    let (max32, max64) = (2f32.powi(100), 2f64.powi(900));
    if let Ok(d) = Direction::new(v[0], v[1], v[2]) {
        match sel % 12 {
            0 => check_eval::<f32, { coeff_count(0) }>(&a, max32, d),
            1 => check_eval::<f32, { coeff_count(1) }>(&a, max32, d),
            2 => check_eval::<f32, { coeff_count(2) }>(&a, max32, d),
            3 => check_eval::<f32, { coeff_count(3) }>(&a, max32, d),
            4 => check_eval::<f32, { coeff_count(4) }>(&a, max32, d),
            5 => check_eval::<f32, { coeff_count(5) }>(&a, max32, d),
            6 => check_eval::<f32, { coeff_count(6) }>(&a, max32, d),
            7 => check_eval::<f32, { coeff_count(7) }>(&a, max32, d),
            8 => check_eval::<f32, { coeff_count(8) }>(&a, max32, d),
            9 => check_eval::<f32, { coeff_count(9) }>(&a, max32, d),
            10 => check_eval::<f32, { coeff_count(20) }>(&a, max32, d),
            _ => {
                check_eval::<f32, { coeff_count(64) }>(&a, max32, d);
                check_basis::<f32, { coeff_count(64) }>(d, 1.0);
            }
        }
    }
    if let Ok(d) = Direction::new(w[0], w[1], w[2]) {
        match sel % 4 {
            0 => check_eval::<f64, { coeff_count(2) }>(&b, max64, d),
            1 => check_eval::<f64, { coeff_count(8) }>(&b, max64, d),
            2 => check_eval::<f64, { coeff_count(16) }>(&b, max64, d),
            _ => {
                check_eval::<f64, { coeff_count(64) }>(&b, max64, d);
                check_basis::<f64, { coeff_count(64) }>(d, 1.0);
            }
        }
    }
    // Up to 19 directions (ragged against the 8- and 4-lane blocks) from the coefficients.
    fn dirs<T: shkernel::Real>(c: &[T]) -> Vec<Direction<T>> {
        c.chunks_exact(3)
            .take(19)
            .filter_map(|c| Direction::new(c[0], c[1], c[2]).ok())
            .collect()
    }
    match sel / 12 % 4 {
        0 => check_batch::<f32, { coeff_count(4) }>(&a, max32, &dirs(&a)),
        1 => check_batch::<f32, { coeff_count(16) }>(&a, max32, &dirs(&a)),
        2 => check_batch::<f64, { coeff_count(4) }>(&b, max64, &dirs(&b)),
        _ => check_batch::<f64, { coeff_count(16) }>(&b, max64, &dirs(&b)),
    }
});
