//! The sampling (precomputed-`A⁻¹`) method: for band `l`, fixed directions `p_i`
//! (`i < 2l+1`) and `A_in = Y_ln(p_i)`. The rotated function `g(ω) = f(Rᵀω)` has, at `p_i`,
//! the band-`l` value `c_i = Σ_m f_lm Y_lm(Rᵀp_i)`, so `g_l = A⁻¹ c`; the explicit band matrix is
//! `D_l = A⁻¹ C` with `C_im = Y_lm(Rᵀp_i)`.
//!
//! Only band `l` is evaluated at band `l`'s directions: by straight-line generated code
//! ([`Poly`], `BandL` in `src/generated/rotation.rs`, the homogeneous form of
//! `codegen/src/eval.rs`) up to `MAX_POLY_L`, by the recurrence ([`Recur`]) above. One
//! coefficient vector is folded into the evaluation (`c_i` directly, no values). On targets
//! with SIMD floats the directions are evaluated four at a time, one lane each ([`V`], [`G`]);
//! elsewhere (Cortex-M) one at a time, so the band's code appears once and stays small.

use core::ops::{Add, Mul, Sub};

use super::{Direct, Matrix};
use crate::generated::rotation as tables;
use crate::recurrence::bands_from_lanes;
use crate::Real;

/// A band's directions are evaluated in groups of `G`: 4 (one SIMD register of `f32`, two of
/// `f64`) where the target has SIMD floats, which the lane arithmetic of [`V`] compiles to;
/// else 1, one direction at a time, so the band's code appears once and stays small.
const G: usize = if crate::real::SIMD_FLOATS { 4 } else { 1 };

/// The lanes `P` a band's `W` directions occupy: `W` rounded up to whole groups of 4 (the last
/// group padded with zero directions) where [`G`] is 4, else `W`.
pub(crate) const fn lanes(w: usize) -> usize {
    w.div_ceil(G) * G
}

/// `P` values operated on lane by lane: lane `j` is direction `j`. Every operation is a loop
/// over exact-size arrays, which the compiler maps to SIMD registers.
#[derive(Clone, Copy)]
pub(crate) struct V<T, const P: usize>(pub [T; P]);

impl<T: Real, const P: usize> V<T, P> {
    #[inline(always)]
    pub(crate) fn splat(v: T) -> Self {
        Self([v; P])
    }

    #[inline(always)]
    fn zip(mut self, o: Self, f: impl Fn(T, T) -> T) -> Self {
        for (a, &b) in self.0.iter_mut().zip(&o.0) {
            *a = f(*a, b);
        }
        self
    }
}

impl<T: Real, const P: usize> Add for V<T, P> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self.zip(o, |a, b| a + b)
    }
}

impl<T: Real, const P: usize> Sub for V<T, P> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self.zip(o, |a, b| a - b)
    }
}

impl<T: Real, const P: usize> Mul for V<T, P> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self.zip(o, |a, b| a * b)
    }
}

/// Band `l` (`W = 2l+1` functions) of the basis at `P` unit vectors, lane by lane.
pub(crate) trait Poly<const W: usize> {
    /// `Σ_n f_n Y_{l, n−l}` at each lane's direction. Generated with `f` folded into the
    /// evaluation for the bands `≤ tables::FOLD_MAX_L`, where that beats [`Poly::values`] and
    /// a dot product (see [`Direct`], the only caller); by default that dot product.
    #[inline(always)]
    fn dot<T: Real, const P: usize>(x: V<T, P>, y: V<T, P>, z: V<T, P>, f: &[T; W]) -> V<T, P> {
        let mut acc = V::splat(T::ZERO);
        for (&a, v) in f.iter().zip(Self::values(x, y, z)) {
            acc = acc + V::splat(a) * v;
        }
        acc
    }
    /// `Y_{l, n−l}` at each lane's direction, `n < W`.
    fn values<T: Real, const P: usize>(x: V<T, P>, y: V<T, P>, z: V<T, P>) -> [V<T, P>; W];
}

/// Band `L` by the recurrence (`NL = (L+1)²`, its table), for the stored bands without
/// generated code: `bands_from_lanes` forms band `L` only, not every band `≤ L`.
pub(crate) struct Recur<const L: usize, const NL: usize>;

impl<const L: usize, const NL: usize, const W: usize> Poly<W> for Recur<L, NL> {
    #[inline(always)]
    fn values<T: Real, const P: usize>(x: V<T, P>, y: V<T, P>, z: V<T, P>) -> [V<T, P>; W] {
        let mut out = [V::splat(T::ZERO); W];
        bands_from_lanes::<T, NL, P>(L, x.0, y.0, z.0, |i, v| {
            if let Some(o) = i.checked_sub(L * L).and_then(|n| out.get_mut(n)) {
                *o = V(v);
            }
        });
        out
    }
}

/// A visitor over the stored bands, called once per band `L` with the rotation matrix `r`,
/// `W = 2L+1` directions by component (`W3 = 3W`: all `x`, all `y`, all `z`), `A⁻¹` transposed
/// (`WW = W²`, row `i` is column `i`), the band's evaluation `E`, and `P =` [`lanes`]`(W)`,
/// the lanes of the direction groups.
pub(crate) trait Band<T: Real> {
    fn band<
        const L: usize,
        const W: usize,
        const P: usize,
        const W3: usize,
        const WW: usize,
        E: Poly<W>,
    >(
        &mut self,
        r: &[[T; 3]; 3],
        dirs: &[T; W3],
        ainvt: &[T; WW],
    );
}

/// The direction table's three components (`3W` entries: `W` each; exact chunks of a
/// constant-length array, so this folds away).
#[inline(always)]
fn components<T: Real, const W: usize>(dirs: &[T]) -> Option<[&[T]; 3]> {
    let mut c = dirs.chunks_exact(W);
    Some([c.next()?, c.next()?, c.next()?])
}

/// `q = Rᵀ p` for the directions of lanes `p = (px, py, pz)`.
#[inline(always)]
fn inverse_rotated<T: Real, const P: usize>(
    r: &[[T; 3]; 3],
    [px, py, pz]: [V<T, P>; 3],
) -> [V<T, P>; 3] {
    let s = V::<T, P>::splat;
    let q = |a: T, b: T, c: T| px * s(a) + py * s(b) + pz * s(c);
    [
        q(r[0][0], r[1][0], r[2][0]),
        q(r[0][1], r[1][1], r[2][1]),
        q(r[0][2], r[1][2], r[2][2]),
    ]
}

/// `a` in the first lanes of `P ≥ a.len()`, zeros in the rest.
#[inline(always)]
fn pad<T: Real, const P: usize>(a: &[T]) -> [T; P] {
    let mut o = [T::ZERO; P];
    for (o, &a) in o.iter_mut().zip(a) {
        *o = a;
    }
    o
}

/// `k` at the inverse-rotated directions `q_i = Rᵀ p_i`, in groups of [`G`] directions
/// (the last group padded with zero vectors): `out[j][i] = k(q)[j]_i` for `i < W`, zero in the
/// padding lanes `W ≤ i < P`.
#[inline(always)]
fn at_points<T: Real, const W: usize, const P: usize, const K: usize>(
    r: &[[T; 3]; 3],
    dirs: [&[T]; 3],
    k: impl Fn(V<T, G>, V<T, G>, V<T, G>) -> [V<T, G>; K],
) -> [[T; P]; K] {
    let mut out = [[T::ZERO; P]; K];
    let mut run = |i: usize, x: [T; G], y: [T; G], z: [T; G]| {
        let [x, y, z] = inverse_rotated(r, [V(x), V(y), V(z)]);
        for (o, v) in out.iter_mut().zip(k(x, y, z)) {
            // `P = lanes(W)`: every group is in range.
            if let Some(o) = o.get_mut(i..i + G) {
                o.copy_from_slice(&v.0);
            }
        }
    };
    if G == 1 {
        let points = dirs[0].iter().zip(dirs[1]).zip(dirs[2]);
        for (i, ((&x, &y), &z)) in points.enumerate() {
            run(i, [x; G], [y; G], [z; G]);
        }
    } else {
        // Padded to whole groups once, so that every group is a fixed-size load (a group
        // read from a shorter tail would be a variable-length copy).
        let dirs = dirs.map(pad::<T, P>);
        for i in (0..W).step_by(G) {
            let group = |a: &[T; P]| a.get(i..i + G).and_then(|g| <[T; G]>::try_from(g).ok());
            if let (Some(x), Some(y), Some(z)) = (group(&dirs[0]), group(&dirs[1]), group(&dirs[2]))
            {
                run(i, x, y, z);
            }
        }
    }
    out
}

/// `A⁻¹ c = Σ_i c_i · (column i of A⁻¹)`, lane `n` the output `n < W` (`P ≥ W` lanes: whole
/// SIMD registers).
#[inline(always)]
fn solve<T: Real, const W: usize, const P: usize>(ainvt: &[T], c: &[T; P]) -> [T; P] {
    let mut g = [T::ZERO; P];
    for (col, &ci) in ainvt.chunks_exact(W).zip(c) {
        for (g, &a) in g.iter_mut().zip(col) {
            *g += a * ci;
        }
    }
    g
}

/// Band 2 of `g(ω) = f(Rᵀω)` from band 2 of `f` (`F`, ascending `m`) at the stored axis set
/// (`codegen/src/rotation.rs`, `axis_set`), where `A⁻¹ c` needs no general solve.
///
/// Band 2 is the quadratic form `f₂(ω) = s·ωᵀPω`, `s = ¼√(15/π)`, with `P` symmetric and
/// traceless: `P_xy = F₀`, `P_yz = F₁`, `P_xz = F₃`, `P_xx, P_yy = ±F₄ − F₂/√3`,
/// `P_zz = 2F₂/√3`. At the rotated points `Rᵀp_i` (rows `r_j` of `R` and `(r_j + r_k)/√2`) its
/// values are `s·p_iᵀP'p_i` with `P' = R P Rᵀ`, `P'_jk = r_jᵀ P r_k`, and the sparse `A⁻¹` turns
/// them into `G = (P'_xy, P'_yz, (√3/2)·P'_zz, P'_xz, P'_xx + P'_zz/2)` (using `tr P' = 0`). The
/// five entries are the columns 0 and 2 of `R·(P r₀, P r₂)` (`P r_k = P'`s column `k` before the
/// left factor), two 3×3 products instead of five evaluations and a 5×5 solve. Exact in exact
/// arithmetic; in floating point a sum of 9 products per entry. Used where the target has SIMD
/// floats ([`G`]` > 1`; see [`Direct`] for the others).
#[inline(always)]
fn band2<T: Real>(r: &[[T; 3]; 3], f: &[T; 5]) -> [T; 5] {
    let [[a, b, c], [d, e, ff], [g, h, i]] = *r;
    let t = f[2] * T::from_f64(0.577_350_269_189_625_8); // F₂/√3
    let (p0, p1, p2) = (
        V([f[4] - t, f[0], f[3], T::ZERO]),
        V([f[0], -f[4] - t, f[1], T::ZERO]),
        V([f[3], f[1], t + t, T::ZERO]),
    );
    let s = V::<T, 4>::splat;
    // P r₀ and P r₂ (P symmetric: its columns are its rows).
    let v0 = p0 * s(a) + p1 * s(b) + p2 * s(c);
    let v2 = p0 * s(g) + p1 * s(h) + p2 * s(i);
    // R·v = Σ_j (column j of R)·v_j.
    let (c0, c1, c2) = (
        V([a, d, g, T::ZERO]),
        V([b, e, h, T::ZERO]),
        V([c, ff, i, T::ZERO]),
    );
    let [w00, w10, w20, _] = (c0 * s(v0.0[0]) + c1 * s(v0.0[1]) + c2 * s(v0.0[2])).0;
    let [_, w12, w22, _] = (c0 * s(v2.0[0]) + c1 * s(v2.0[1]) + c2 * s(v2.0[2])).0;
    [
        w10,
        w12,
        T::from_f64(0.866_025_403_784_438_6) * w22,
        w20,
        w00 + T::HALF * w22,
    ]
}

/// Rotate `C` coefficient vectors: `g_l = A⁻¹ c`.
impl<T: Real, const N: usize, const C: usize> Band<T> for Direct<'_, T, N, C> {
    #[inline(always)]
    fn band<
        const L: usize,
        const W: usize,
        const P: usize,
        const W3: usize,
        const WW: usize,
        E: Poly<W>,
    >(
        &mut self,
        r: &[[T; 3]; 3],
        dirs: &[T; W3],
        ainvt: &[T; WW],
    ) {
        let Some(dirs) = components::<T, W>(dirs) else {
            return;
        };
        // Bands 2 and 3 fold each channel's coefficients into the evaluation
        // (`Q̄·(f₊C + f₋S)`, with `Q̄`'s constants folded into `f`), fewer operations than the
        // band's values and a dot product. From band 4 on, the channels share one evaluation of
        // the values, `cols[n][i] = Y_{L,n−L}(Rᵀp_i)`. Measured in instructions per rotation
        // (f32, x86-64): for RGB folding is 30 % cheaper in bands 2 and 3, the shared values
        // 40 % cheaper in band 4 and 50 % in band 5; for one vector folding saves only 1–7 %
        // from band 4 on. The choice depends on the band alone, so every channel of
        // `rotate_channels` is bit-identical to `rotate` of that channel.
        let cols = (L > tables::FOLD_MAX_L).then(|| {
            at_points::<T, W, P, W>(
                r,
                dirs,
                // One call per group of directions: inlined, the groups' `2L+1` values each
                // are interleaved and spill (measured 8 % more instructions and 20–30 % more
                // time in bands 4 and 5).
                #[inline(never)]
                |x, y, z| E::values(x, y, z),
            )
        });
        for (f, g) in super::band_pairs::<T, N, C, W>(L, self.src, self.dst) {
            // Straight-line, `band2` is ~900 bytes more Cortex-M4F code than the loop over the
            // five directions below (2968 against 2032 B for the size probe's evaluate +
            // project + rotate at `L = 2`, over its 2 KiB budget), so targets without SIMD
            // floats keep the loop, which is exact for any stored set.
            if L == 2 && G > 1 {
                if let (Ok(f), Ok(g)) = (
                    <&[T; 5]>::try_from(&f[..]),
                    <&mut [T; 5]>::try_from(&mut g[..]),
                ) {
                    *g = band2(r, f);
                }
                continue;
            }
            // c_i = Σ_n f_n Y_{L,n−L}(Rᵀp_i).
            let c = match &cols {
                Some(cols) => {
                    let mut c = [T::ZERO; P];
                    for (&a, col) in f.iter().zip(cols) {
                        for (c, &y) in c.iter_mut().zip(col) {
                            *c += a * y;
                        }
                    }
                    c
                }
                None => {
                    let [c] = at_points::<T, W, P, 1>(
                        r,
                        dirs,
                        #[inline(always)]
                        |x, y, z| [E::dot(x, y, z, f)],
                    );
                    c
                }
            };
            for (gn, &v) in g.iter_mut().zip(&solve::<T, W, P>(ainvt, &c)) {
                *gn = v;
            }
        }
    }
}

/// The explicit band matrices, `D_l = A⁻¹ C`.
impl<T: Real> Band<T> for Matrix<'_, T> {
    #[inline(always)]
    fn band<
        const L: usize,
        const W: usize,
        const P: usize,
        const W3: usize,
        const WW: usize,
        E: Poly<W>,
    >(
        &mut self,
        r: &[[T; 3]; 3],
        dirs: &[T; W3],
        ainvt: &[T; WW],
    ) {
        let Some(dirs) = components::<T, W>(dirs) else {
            return;
        };
        let Some(d) = super::block_mut::<T, W>(self.blocks, L) else {
            return;
        };
        // cols[m][i] = C_im = Y_{L,m−L}(q_i).
        // Not inlined, for the reason given in `Direct`.
        let cols = at_points::<T, W, P, W>(
            r,
            dirs,
            #[inline(never)]
            |x, y, z| E::values(x, y, z),
        );
        // Column m of D is A⁻¹ (column m of C), one lane per row.
        for (m, col) in cols.iter().enumerate() {
            super::set_column::<T, W>(d, m, &solve::<T, W, P>(ainvt, col));
        }
    }
}
