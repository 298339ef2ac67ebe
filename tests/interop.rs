//! Engine interop behind features: `cargo test --features glam,mint,bytemuck,serde --test interop`.
//! Each conversion is checked against the other crate's own arithmetic or against exact values.
// The checks use f64 alongside f32, and f64 needs the `libm` backend.
#![cfg(feature = "libm")]

#[cfg(feature = "glam")]
mod glam_interop {
    use glam::{DQuat, DVec3, Mat3, Quat, Vec3};
    use shkernel::{coeff_count, Direction, Error, Rotation, Sh};

    // glam and the crate each round a rotated vector a few times (≈ 3 products and 2 sums per
    // component, |v| = 1): agreement to 8ε is a factor ≥ 1.5 above that.
    const TOL32: f32 = 8.0 * f32::EPSILON;
    const TOL64: f64 = 8.0 * f64::EPSILON;

    fn quats() -> [Quat; 3] {
        [
            Quat::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 0.7),
            Quat::from_axis_angle(Vec3::Y, 2.5),
            Quat::from_euler(glam::EulerRot::ZYX, 0.3, -1.1, 2.0),
        ]
    }
    fn dirs() -> [Vec3; 3] {
        [
            Vec3::new(0.48, -0.6, 0.64),
            Vec3::Z,
            Vec3::new(-0.36, 0.48, -0.8).normalize(),
        ]
    }
    fn near(a: Vec3, b: Vec3, tol: f32) -> bool {
        (a - b).abs().max_element() <= tol
    }

    #[test]
    fn vec3_to_direction_normalises_and_rejects() {
        let d = Direction::try_from(Vec3::new(0.0, 3.0, 4.0)).unwrap();
        assert!(near(
            Vec3::from(d),
            Vec3::new(0.0, 0.6, 0.8),
            2.0 * f32::EPSILON
        ));
        assert_eq!(
            Direction::<f32>::try_from(Vec3::ZERO),
            Err(Error::ZeroVector)
        );
        assert_eq!(
            Direction::<f32>::try_from(Vec3::new(f32::NAN, 0.0, 1.0)),
            Err(Error::NonFinite)
        );
        let d64 = Direction::try_from(DVec3::new(0.0, 3.0, 4.0)).unwrap();
        assert!(
            (DVec3::from(d64) - DVec3::new(0.0, 0.6, 0.8))
                .abs()
                .max_element()
                <= 2.0 * f64::EPSILON
        );
    }

    #[test]
    fn quat_and_mat3_in_rotate_like_glam() {
        for q in quats() {
            let from_q = Rotation::try_from(q).unwrap();
            let from_m = Rotation::try_from(Mat3::from_quat(q)).unwrap();
            for v in dirs() {
                let d = Direction::new_unchecked(v.x, v.y, v.z);
                assert!(
                    near(Vec3::from(from_q.apply(d)), q * v, TOL32),
                    "{q:?} {v:?}"
                );
                assert!(
                    near(Vec3::from(from_m.apply(d)), q * v, TOL32),
                    "{q:?} {v:?}"
                );
            }
        }
    }

    #[test]
    fn rotation_out_as_mat3_and_quat_rotates_like_the_crate() {
        for q in quats() {
            let r = Rotation::try_from(q).unwrap();
            let (m, q2) = (Mat3::from(r), Quat::from(r));
            for v in dirs() {
                let want = Vec3::from(r.apply(Direction::new_unchecked(v.x, v.y, v.z)));
                assert!(near(m * v, want, TOL32));
                assert!(near(q2 * v, want, TOL32));
            }
        }
    }

    #[test]
    fn f64_quat_in_rotates_like_glam() {
        let q = DQuat::from_axis_angle(DVec3::new(1.0, -2.0, 0.5).normalize(), 1.3);
        let r = Rotation::try_from(q).unwrap();
        let v = DVec3::new(0.48, -0.6, 0.64);
        let got = DVec3::from(r.apply(Direction::new_unchecked(v.x, v.y, v.z)));
        assert!((got - q * v).abs().max_element() <= TOL64);
        assert!((DQuat::from(r) * v - q * v).abs().max_element() <= TOL64);
    }

    #[test]
    fn invalid_rotations_are_rejected() {
        assert_eq!(
            Rotation::try_from(Quat::from_xyzw(0.0, 0.0, 0.0, 1.1)),
            Err(Error::NotUnitQuaternion)
        );
        let mirror = Mat3::from_diagonal(Vec3::new(-1.0, 1.0, 1.0));
        assert_eq!(Rotation::try_from(mirror), Err(Error::NotProperRotation));
        assert_eq!(
            Rotation::try_from(Mat3::from_diagonal(Vec3::splat(2.0))),
            Err(Error::NotOrthonormal)
        );
    }

    /// The engine-level convention: SH rotated by a glam quaternion move a lobe at `d` to
    /// glam's `q * d`. The rotated delta `rotate(basis(d))` must equal `basis(q * d)`; both are
    /// f32 to a few ulp per band (the rotation's documented error ≈ κ·ε with κ ≤ 4 times the
    /// band size), so 64ε·(l+1)² is a comfortable stated margin that still catches any sign or
    /// transpose mistake (those are O(1) errors).
    #[test]
    fn sh_rotated_by_glam_quat_follow_glam_vectors() {
        const N: usize = coeff_count(4);
        for q in quats() {
            let r = Rotation::try_from(q).unwrap();
            for v in dirs() {
                let got = r.rotate(&Sh::<f32, N>::basis(Direction::new_unchecked(
                    v.x, v.y, v.z,
                )));
                let w = q * v;
                let want = Sh::<f32, N>::basis(Direction::new_unchecked(w.x, w.y, w.z));
                for i in 0..N {
                    let l = (i as f32).sqrt().floor();
                    let tol = 64.0 * f32::EPSILON * (l + 1.0) * (l + 1.0);
                    assert!(
                        (got[i] - want[i]).abs() <= tol,
                        "{i}: {} vs {}",
                        got[i],
                        want[i]
                    );
                }
            }
        }
    }
}

#[cfg(feature = "mint")]
mod mint_interop {
    use mint::{ColumnMatrix3, Quaternion, RowMatrix3, Vector3};
    use shkernel::{Direction, Error, Rotation};

    #[test]
    fn vector3_in_and_out() {
        let d = Direction::try_from(Vector3 {
            x: 3.0f64,
            y: 0.0,
            z: -4.0,
        })
        .unwrap();
        let v: Vector3<f64> = d.into();
        assert!(
            (v.x - 0.6).abs() <= 2.0 * f64::EPSILON
                && v.y == 0.0
                && (v.z + 0.8).abs() <= 2.0 * f64::EPSILON
        );
        assert_eq!(
            Direction::<f32>::try_from(Vector3 {
                x: 0.0,
                y: 0.0,
                z: 0.0
            }),
            Err(Error::ZeroVector)
        );
    }

    /// A quarter turn about +z, `q = cos 45° + k sin 45°`, maps +x to +y and +y to −x; its
    /// matrix is `[[0, −1, 0], [1, 0, 0], [0, 0, 1]]` (to rounding of cos 45°).
    #[test]
    fn quaternion_in_and_matrices_out() {
        let h = core::f64::consts::FRAC_1_SQRT_2;
        let q = Quaternion {
            s: h,
            v: Vector3 {
                x: 0.0,
                y: 0.0,
                z: h,
            },
        };
        let r = Rotation::try_from(q).unwrap();
        let rows: RowMatrix3<f64> = r.into();
        let cols: ColumnMatrix3<f64> = r.into();
        let want = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
        let got: [[f64; 3]; 3] = rows.into();
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (got[i][j] - want[i][j]).abs() <= 4.0 * f64::EPSILON,
                    "{i}{j}"
                );
            }
        }
        // Column j of the column-major form is column j of R: cols.x = (R_00, R_10, R_20).
        assert_eq!(
            [cols.x.x, cols.x.y, cols.x.z],
            [got[0][0], got[1][0], got[2][0]]
        );
        assert_eq!(Rotation::try_from(cols).unwrap(), r);
        assert_eq!(Rotation::try_from(rows).unwrap(), r);
        let mirror = RowMatrix3::from([[1.0f32, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]);
        assert_eq!(Rotation::try_from(mirror), Err(Error::NotProperRotation));
    }
}

#[cfg(feature = "bytemuck")]
mod bytemuck_interop {
    use bytemuck::Zeroable;
    use shkernel::{coeff_count, GpuShRgb, Sh};

    const N: usize = coeff_count(2);

    fn rgb() -> [Sh<f32, N>; 3] {
        core::array::from_fn(|c| {
            Sh::from_array(core::array::from_fn(|i| (10 * c + i) as f32 + 0.5))
        })
    }

    #[test]
    fn sh_is_pod_with_coefficients_in_index_order() {
        let [r, g, b] = rgb();
        let bytes = bytemuck::bytes_of(&r);
        assert_eq!(bytes.len(), 4 * N);
        for i in 0..N {
            assert_eq!(bytes[4 * i..4 * i + 4], r[i].to_ne_bytes());
        }
        // Three channels cast to the std430 `float sh[27]` layout, channel-major.
        let set = [r, g, b];
        let flat: &[f32] = bytemuck::cast_slice(&set);
        assert_eq!(flat.len(), 3 * N);
        assert_eq!((flat[0], flat[N], flat[2 * N + 8]), (r[0], g[0], b[8]));
        assert_eq!(Sh::<f32, N>::zeroed(), Sh::zero());
        let raw = [1.0f64, 2.0, 3.0, 4.0];
        let back: &Sh<f64, 4> = bytemuck::from_bytes(bytemuck::bytes_of(&raw));
        assert_eq!(back.coeffs, [1.0, 2.0, 3.0, 4.0]);
    }

    /// std140 and std430 `vec4 sh[9]`: element i at byte 16·i, 144 bytes in all.
    #[test]
    fn gpu_rgb_set_has_the_std140_vec4_layout() {
        assert_eq!(core::mem::size_of::<GpuShRgb<N>>(), 144);
        assert_eq!(core::mem::align_of::<GpuShRgb<N>>(), 4);
        let set = rgb();
        let gpu = GpuShRgb::from_channels(&set);
        let floats: &[f32] = bytemuck::cast_slice(bytemuck::bytes_of(&gpu));
        for i in 0..N {
            assert_eq!(
                floats[4 * i..4 * i + 4],
                [set[0][i], set[1][i], set[2][i], 0.0]
            );
        }
        assert_eq!(gpu.to_channels(), set);
        assert_eq!(GpuShRgb::<N>::zeroed().texels, [[0.0; 4]; N]);
    }
}

#[cfg(feature = "serde")]
mod serde_interop {
    use shkernel::{coeff_count, Complex, ComplexSh, Direction, Rotation, Sh};

    #[test]
    fn sh_is_a_fixed_length_sequence() {
        let f = Sh::<f32, 4>::from_array([1.0, -2.0, 0.5, 4.0]);
        assert_eq!(serde_json::to_string(&f).unwrap(), "[1.0,-2.0,0.5,4.0]");
        assert_eq!(
            serde_json::from_str::<Sh<f32, 4>>("[1.0,-2.0,0.5,4.0]").unwrap(),
            f
        );
        assert!(serde_json::from_str::<Sh<f32, 4>>("[1.0,2.0,3.0]").is_err());
        assert!(serde_json::from_str::<Sh<f32, 4>>("[1.0,2.0,3.0,4.0,5.0]").is_err());
        // Beyond serde's built-in 32-element arrays: L = 8, 81 coefficients, exact round trip.
        let big = Sh::<f64, { coeff_count(8) }>::from_array(core::array::from_fn(|i| {
            1.0 / (i as f64 + 3.0)
        }));
        let s = serde_json::to_string(&big).unwrap();
        assert_eq!(
            serde_json::from_str::<Sh<f64, { coeff_count(8) }>>(&s).unwrap(),
            big
        );
    }

    #[test]
    fn direction_is_validated_on_the_way_in() {
        let d: Direction<f64> = serde_json::from_str("[0.0, 3.0, 4.0]").unwrap();
        assert!(
            (d.y() - 0.6).abs() <= 2.0 * f64::EPSILON && (d.z() - 0.8).abs() <= 2.0 * f64::EPSILON
        );
        assert!(serde_json::from_str::<Direction<f32>>("[0.0, 0.0, 0.0]").is_err());
        let s = serde_json::to_string(&d).unwrap();
        assert_eq!(serde_json::from_str::<Direction<f64>>(&s).unwrap(), d);
    }

    #[test]
    fn rotation_is_a_checked_row_major_matrix() {
        let r: Rotation<f64> = serde_json::from_str("[[0,-1,0],[1,0,0],[0,0,1]]").unwrap();
        let x = r.apply(Direction::X);
        assert_eq!((x.x(), x.y(), x.z()), (0.0, 1.0, 0.0));
        assert_eq!(
            serde_json::to_string(&r).unwrap(),
            "[[0.0,-1.0,0.0],[1.0,0.0,0.0],[0.0,0.0,1.0]]"
        );
        assert!(serde_json::from_str::<Rotation<f64>>("[[-1,0,0],[0,1,0],[0,0,1]]").is_err());
        assert!(serde_json::from_str::<Rotation<f64>>("[[1,0,0],[0,1,0]]").is_err());
    }

    #[test]
    fn complex_coefficients_round_trip() {
        let c = Complex::new(1.5f32, -0.25);
        assert_eq!(serde_json::to_string(&c).unwrap(), "[1.5,-0.25]");
        let f = Sh::<f64, { coeff_count(3) }>::from_array(core::array::from_fn(|i| i as f64 - 7.5));
        let z = f.to_complex();
        let s = serde_json::to_string(&z).unwrap();
        assert_eq!(
            serde_json::from_str::<ComplexSh<f64, { coeff_count(3) }>>(&s).unwrap(),
            z
        );
    }
}
