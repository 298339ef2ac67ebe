//! Cube-map and equirectangular projection from arbitrary sizes and texel data: typed errors
//! for empty, non-square, mismatched or non-finite input; finite coefficients otherwise.
#![no_main]

use libfuzzer_sys::fuzz_target;
use shkernel::project::{EquirectMap, Face};
use shkernel::{coeff_count, CubeLayout, CubeMap, Error, Libm, Summation};

const N: usize = coeff_count(2);
/// Texels up to 2^100 cannot overflow a projection (weights ≤ 4π, |Y| ≤ 0.7, ≤ 10^5 texels).
const MODERATE: f32 = 1.27e30;

fn texels(data: &[f32], len: usize) -> Vec<[f32; 1]> {
    (0..len)
        .map(|k| {
            [if data.is_empty() {
                1.0
            } else {
                data[k % data.len()]
            }]
        })
        .collect()
}

fn finite_and_moderate(t: &[[f32; 1]]) -> (bool, bool) {
    (
        t.iter().all(|v| v[0].is_finite()),
        t.iter().all(|v| v[0].abs() <= MODERATE),
    )
}

fuzz_target!(|input: (u8, u8, u8, u8, bool, Vec<f32>)| {
    let (a, b, c, sel, d3d, data) = input;
    let layout = if d3d {
        CubeLayout::Direct3D
    } else {
        CubeLayout::OpenGl
    };

    // Cube map: face size n = a % 12 (0 included), optionally one face of another length.
    let n = (a % 12) as usize;
    let faces: Vec<Vec<[f32; 1]>> = (0..6)
        .map(|f| {
            let len = if sel % 7 == f as u8 + 1 {
                (b % 40) as usize
            } else {
                n * n
            };
            texels(&data[(f * 3).min(data.len())..], len)
        })
        .collect();
    let lens: Vec<usize> = faces.iter().map(|f| f.len()).collect();
    let refs: [&[[f32; 1]]; 6] = core::array::from_fn(|f| faces[f].as_slice());
    match CubeMap::new(refs, layout) {
        Err(e) => {
            let len = lens[0];
            let want = if len == 0 {
                Error::OutOfDomain
            } else {
                Error::SizeMismatch
            };
            assert_eq!(e, want, "{lens:?}");
            let square = len.isqrt() * len.isqrt() == len;
            assert!(
                len == 0 || !square || lens.iter().any(|&l| l != len),
                "{lens:?}: {e:?}"
            );
        }
        Ok(map) => {
            assert!(lens.iter().all(|&l| l == lens[0]) && map.size() * map.size() == lens[0]);
            let all: Vec<[f32; 1]> = faces.concat();
            let (finite, moderate) = finite_and_moderate(&all);
            match map.project::<N>() {
                // Texels too large to sum without overflow are refused (whichever bad texel
                // comes first decides the error).
                Err(e) => assert!(
                    (e == Error::NonFinite && !finite) || (e == Error::OutOfDomain && !moderate),
                    "{e:?}"
                ),
                Ok([sh]) => {
                    assert!(finite, "accepted a non-finite texel");
                    assert!(
                        sh.is_finite(),
                        "accepted texels gave a non-finite projection"
                    );
                }
            }
            // The same through the closure form, reading arbitrary data.
            let r = CubeMap::<f32, 1>::project_with::<Libm, N>(
                map.size(),
                layout,
                Summation::Plain,
                |f, i, j| *map.texel(f, i, j).unwrap_or(&[0.0]),
            );
            match r {
                Ok([sh]) => assert!(finite && sh.is_finite()),
                Err(e) => assert!(
                    (e == Error::NonFinite && !finite) || (e == Error::OutOfDomain && !moderate),
                    "{e:?}"
                ),
            }
            let _ = Face::ALL;
        }
    }

    // Equirect: width b % 24, height c % 24 (0 included), texel count sometimes off by one.
    let (w, h) = ((b % 24) as usize, (c % 24) as usize);
    let len = match sel % 5 {
        0 => (w * h).saturating_sub(1),
        1 => w * h + 1,
        _ => w * h,
    };
    let t = texels(&data, len);
    match EquirectMap::new(&t, w, h) {
        Err(e) => {
            let want = if w == 0 || h == 0 {
                Error::OutOfDomain
            } else {
                Error::SizeMismatch
            };
            assert_eq!(e, want, "{w}x{h}, {len} texels");
        }
        Ok(map) => {
            assert!(w > 0 && h > 0 && len == w * h);
            let (finite, moderate) = finite_and_moderate(&t);
            match map.project::<N>() {
                // Texels too large to sum without overflow are refused (whichever bad texel
                // comes first decides the error).
                Err(e) => assert!(
                    (e == Error::NonFinite && !finite) || (e == Error::OutOfDomain && !moderate),
                    "{e:?}"
                ),
                Ok([sh]) => {
                    assert!(finite);
                    assert!(
                        sh.is_finite(),
                        "accepted texels gave a non-finite projection"
                    );
                }
            }
        }
    }
});
