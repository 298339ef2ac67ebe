//! The ZXZXZ method: `R = R_z(α) R_y(β) R_z(γ)` and `R_y(β) = R_x(−90°) R_z(β) R_x(90°)`, so
//! every band is `D_l(R) = Z_l(α) · X_lᵀ · Z_l(β) · X_l · Z_l(γ)` with the fixed
//! `X_l = D_l(R_x(90°))` (orthogonal, so `D_l(R_x(−90°)) = X_lᵀ`) and the `O(l)` z-rotations
//! `Z_l` of `zaxis.rs`.
//!
//! ## Angles without trigonometry
//!
//! With the quaternion `q = w + xi + yj + zk = q_z(α) q_y(β) q_z(γ)` one has
//! `u₀ = w + iz = cos(β/2)·e^{i(α+γ)/2}` and `v₀ = y − ix = sin(β/2)·e^{i(α−γ)/2}`, so
//! `e^{iα} = u v`, `e^{iγ} = u v̄` for `u = u₀/|u₀|`, `v = v₀/|v₀|`, `cos β = |u₀|² − |v₀|²`,
//! `sin β = 2|u₀||v₀|`. `q` is not formed: as in Shepperd's method the largest of
//! `4w², 4x², 4y², 4z²` (`1 + tr R`, `1 + 2R_ii − tr R`) is picked, and `u₀, v₀` are taken
//! scaled by `4q_k` (real, of either sign), which makes every component a sum of entries of
//! `R`, no square root; the common factor cancels in `u v` and `u v̄` and in
//! `cos β = (a − b)/(a + b)`, `sin β = 2√(ab)/(a + b)` (`a = |u₀'|², b = |v₀'|²`,
//! `a + b ∈ [4, 16]`). One inverse square root, `1/√(ab(a+b)²)`, gives all of them.
//!
//! Conditioning: `u₀'` and `v₀'` have absolute errors of a few `ε` (`|4q_k| ≥ 1`), so `arg u`
//! is accurate unless `β ≈ π` and `arg v` unless `β ≈ 0`; but `D` depends on `α + γ = 2 arg u`
//! only through terms that vanish like `cos(β/2) = |u₀|` and on `α − γ = 2 arg v` only through
//! terms that vanish like `sin(β/2)`, so the product of error and sensitivity stays `O(ε)`:
//! 180° turns and turns within `ε` of the identity are as accurate as any other. When `a` or `b`
//! is below `T::MIN_POSITIVE` (`β` within `1e-19` of 0 or π in `f32`) its factor is replaced by
//! 1 and `sin β` by 0.
//!
//! ## Tables
//!
//! `X_l` has a parity pattern (see `codegen/src/zxzxz.rs`): with the class
//! `c(n) = 2·[m < 0] + [l+|m| odd]` (`m = n − l`) of each index, `X[n][m] ≠ 0` only if
//! `c(n) = swap(c(m))`, `swap(2a + b) = 2b + a` — four dense blocks, about a quarter of the
//! `(2l+1)²` entries. The products with `X_l` and `X_lᵀ` are generated straight-line code over
//! the blocks with the entries as literal constants (`XL` in `src/generated/zxzxz.rs`), about
//! `(2l+1)²/4` multiply-adds each (±1 entries are copies or negations): loops over a stored
//! pattern did not unroll and cost 2× at `L = 2`. The blocks are also stored per band and
//! precision (output class by class, row-major), for [`super::zxzxz_table`] and the tests.

use super::{Direct, Matrix};
use crate::generated::zxzxz as tables;
use crate::{Math, Real};

/// The largest band with a stored `X_l`; above it the ZXZXZ entry points use the recurrence.
pub(crate) const MAX_ZX_L: usize = tables::MAX_ZX_L;

/// The class of index `n` of band `l` (module docs).
const fn class(l: usize, n: usize) -> usize {
    let m = n.abs_diff(l);
    2 * (n < l) as usize + ((l + m) & 1)
}

/// `2a + b → 2b + a`: the input class of the block for output class `c`.
pub(super) const fn swap(c: usize) -> usize {
    ((c & 1) << 1) | (c >> 1)
}

/// The indices of band `l` grouped by class (ascending within each), and where each class
/// starts (`off[c]..off[c + 1]`): the order of the stored blocks.
struct Layout {
    ord: [usize; 2 * MAX_ZX_L + 1],
    off: [usize; 5],
}

const fn layout(l: usize) -> Layout {
    let mut ord = [0; 2 * MAX_ZX_L + 1];
    let mut off = [0; 5];
    let mut k = 0;
    let mut c = 0;
    while c < 4 {
        off[c] = k;
        let mut n = 0;
        while n < 2 * l + 1 {
            if class(l, n) == c {
                ord[k] = n;
                k += 1;
            }
            n += 1;
        }
        c += 1;
    }
    off[4] = k;
    Layout { ord, off }
}

/// A band vector in the layout of the z-rotations: `z = v_{l,0}`, `p[m−1] = v_{l,m}`,
/// `q[m−1] = v_{l,−m}` for `m = 1..=L`, so that `Z_L` is a lane-by-lane operation on `p` and
/// `q` (SIMD for the longer bands).
#[derive(Clone, Copy)]
pub(crate) struct Split<T, const L: usize> {
    pub z: T,
    pub p: [T; L],
    pub q: [T; L],
}

impl<T: Real, const L: usize> Split<T, L> {
    /// From the band's `W = 2L+1` coefficients (ascending `m`).
    #[inline(always)]
    fn from_band<const W: usize>(f: &[T; W]) -> Self {
        let mut v = Self {
            z: f.get(L).copied().unwrap_or(T::ZERO),
            p: [T::ZERO; L],
            q: [T::ZERO; L],
        };
        if let (Some(lo), Some(hi)) = (f.get(..L), f.get(L + 1..)) {
            for (q, &x) in v.q.iter_mut().zip(lo.iter().rev()) {
                *q = x;
            }
            for (p, &x) in v.p.iter_mut().zip(hi) {
                *p = x;
            }
        }
        v
    }

    /// Back to ascending `m` in `out` (`2L+1` entries).
    #[inline(always)]
    fn write_band(&self, out: &mut [T]) {
        let (lo, hi) = out.split_at_mut(L.min(out.len()));
        for (o, &x) in lo.iter_mut().rev().zip(&self.q) {
            *o = x;
        }
        if let Some((z, hi)) = hi.split_first_mut() {
            *z = self.z;
            for (o, &x) in hi.iter_mut().zip(&self.p) {
                *o = x;
            }
        }
    }
}

/// `e^{imθ} = e^{iaθ}·e^{ibθ}` with `a = ⌊m/2⌋, b = m − a` (`m ≥ 2`): the highest power is
/// `⌈log₂ m⌉` complex products deep instead of `m − 1`, and these powers start every band's
/// chain of z-rotations and block products. Each product adds one rounding, as in the serial
/// form, so the error still grows like `m·ε`. The one plan for [`Powers`] and the SSE kernel's
/// powers of all three angles at once.
#[inline(always)]
pub(super) const fn factors(m: usize) -> (usize, usize) {
    (m / 2, m - m / 2)
}

/// `(cos mθ, sin mθ)` at index `m − 1` for `m = 1..=min(L, MAX_ZX_L)` (the rest zero), by
/// complex powers of `e^{iθ}` ([`factors`]): rounding grows like `m·ε`, as in
/// [`Rotation::rotate_z_cos_sin`](crate::Rotation::rotate_z_cos_sin).
#[derive(Clone, Copy)]
pub(super) struct Powers<T> {
    pub(super) c: [T; MAX_ZX_L],
    pub(super) s: [T; MAX_ZX_L],
}

impl<T: Real> Powers<T> {
    #[inline(always)]
    pub(super) fn new(c1: T, s1: T, lmax: usize) -> Self {
        let mut p = Self {
            c: [T::ZERO; MAX_ZX_L],
            s: [T::ZERO; MAX_ZX_L],
        };
        // A counted loop with a constant bound, so that it unrolls and the indices fold.
        if let (Some(c), Some(s)) = (p.c.first_mut(), p.s.first_mut()) {
            (*c, *s) = (c1, s1);
        }
        let mut i = 1;
        while i < lmax && i < MAX_ZX_L {
            // Power `i + 1` at index `i`.
            let (a, b) = factors(i + 1);
            let (ca, sa) = (p.c[a - 1], p.s[a - 1]);
            let (cb, sb) = (p.c[b - 1], p.s[b - 1]);
            p.c[i] = ca * cb - sa * sb;
            p.s[i] = ca * sb + sa * cb;
            i += 1;
        }
        p
    }

    /// `v ← Z_L(θ) v`: for `m > 0`, `(a, b) = (v_{L,m}, v_{L,−m})` becomes
    /// `(a cos mθ − b sin mθ, a sin mθ + b cos mθ)`.
    #[inline(always)]
    fn apply<const L: usize>(&self, v: &mut Split<T, L>) {
        let (Some(c), Some(s)) = (self.c.first_chunk::<L>(), self.s.first_chunk::<L>()) else {
            return;
        };
        let (a, b) = (v.p, v.q);
        for i in 0..L {
            v.p[i] = a[i] * c[i] - b[i] * s[i];
            v.q[i] = a[i] * s[i] + b[i] * c[i];
        }
    }
}

/// The three z-rotations of one rotation.
pub(crate) struct Euler<T> {
    alpha: Powers<T>,
    beta: Powers<T>,
    gamma: Powers<T>,
}

/// `1/√x` to the last bit or two: the default backend's, plus a Newton step where that is
/// micromath's (about 2e-5 with its default steps; one more step brings it to `f32` rounding).
/// (`√x · (1/x)` would overlap the two latencies, 4 ns less at `L = 2`, but its third rounding
/// enters every `e^{imθ}` `m` times: 1.0e-6 instead of 7.5e-7 at `L = 8` in `f32`.)
#[inline(always)]
fn inv_sqrt<T: Real>(x: T) -> T {
    let y = <T::DefaultMath as Math<T>>::inv_sqrt(x);
    if cfg!(feature = "libm") {
        y
    } else {
        y * (T::from_f64(1.5) - T::HALF * x * y * y)
    }
}

/// `u₀' = 4q_k·(w + iz)` and `v₀' = 4q_k·(y − ix)` for the largest `|q_k|` (module docs): sums
/// of entries of `r`, no square root.
#[inline(always)]
pub(super) fn half_angles<T: Real>(r: &[[T; 3]; 3]) -> ((T, T), (T, T)) {
    let [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]] = *r;
    let one = T::ONE;
    let tr = r00 + r11 + r22;
    // The diagonal sums as two levels of additions, not three: they start the chain every band
    // of the rotation waits for.
    if tr >= r00 && tr >= r11 && tr >= r22 {
        (
            ((one + r00) + (r11 + r22), r10 - r01),
            (r02 - r20, r12 - r21),
        )
    } else if r00 >= r11 && r00 >= r22 {
        (
            (r21 - r12, r02 + r20),
            (r01 + r10, -((one + r00) - (r11 + r22))),
        )
    } else if r11 >= r22 {
        (
            (r02 - r20, r12 + r21),
            ((one + r11) - (r00 + r22), -(r01 + r10)),
        )
    } else {
        (
            (r10 - r01, (one + r22) - (r00 + r11)),
            (r12 + r21, -(r02 + r20)),
        )
    }
}

/// The ZYZ angles `α, β, γ` of `r` as `(cos, sin)` pairs (module docs).
#[inline(always)]
pub(super) fn angles<T: Real>(r: &[[T; 3]; 3]) -> [(T, T); 3] {
    let ((u0, u1), (v0, v1)) = half_angles(r);
    let one = T::ONE;
    let (a, b) = (u0 * u0 + u1 * u1, v0 * v0 + v1 * v1);
    let tiny = T::MIN_POSITIVE;
    let (ut, vt) = (a < tiny, b < tiny);
    let ((u0, u1), a1) = if ut {
        ((one, T::ZERO), one)
    } else {
        ((u0, u1), a)
    };
    let ((v0, v1), b1) = if vt {
        ((one, T::ZERO), one)
    } else {
        ((v0, v1), b)
    };
    let (p, h) = (a1 * b1, a + b);
    // t = 1/(√(a₁b₁)·(a+b)): then 1/√(a₁b₁) = t·(a+b), sin β = 2√(ab)/(a+b) = 2ab·t and
    // cos β = (a−b)/(a+b) = (a−b)(a+b)·a₁b₁·t² (exact in the replaced cases too).
    let t = inv_sqrt(p * h * h);
    let rs = t * h;
    let cb = (a - b) * h * p * t * t;
    let sb = if ut || vt { T::ZERO } else { T::TWO * p * t };
    let (ca, sa) = ((u0 * v0 - u1 * v1) * rs, (u0 * v1 + u1 * v0) * rs);
    let (cg, sg) = ((u0 * v0 + u1 * v1) * rs, (u1 * v0 - u0 * v1) * rs);
    [(ca, sa), (cb, sb), (cg, sg)]
}

impl<T: Real> Euler<T> {
    /// The ZYZ angles of `r` and their powers up to band `lmax`.
    #[inline(always)]
    pub(crate) fn new(r: &[[T; 3]; 3], lmax: usize) -> Self {
        let [(ca, sa), (cb, sb), (cg, sg)] = angles(r);
        let lmax = if lmax < MAX_ZX_L { lmax } else { MAX_ZX_L };
        Self {
            alpha: Powers::new(ca, sa, lmax),
            beta: Powers::new(cb, sb, lmax),
            gamma: Powers::new(cg, sg, lmax),
        }
    }

    /// `D_L f = Z(α) Xᵀ Z(β) X Z(γ) f` for band `L`, in the split layout.
    #[inline(always)]
    fn band<const L: usize, X: XMat<L>>(&self, mut f: Split<T, L>) -> Split<T, L> {
        self.gamma.apply(&mut f);
        let mut s = X::x(&f);
        self.beta.apply(&mut s);
        let mut o = X::xt(&s);
        self.alpha.apply(&mut o);
        o
    }
}

/// Band `L`'s products with `X_L` and `X_Lᵀ` in the split layout, generated straight-line from
/// the block pattern (`XL` in `src/generated/zxzxz.rs`).
pub(crate) trait XMat<const L: usize> {
    /// `X_L v`.
    fn x<T: Real>(v: &Split<T, L>) -> Split<T, L>;
    /// `X_Lᵀ v`.
    fn xt<T: Real>(v: &Split<T, L>) -> Split<T, L>;
}

/// A visitor over the stored bands, called once per band `L` with the rotation's angles `e`,
/// `W = 2L+1` and the band's products `X`.
pub(crate) trait XBand<T: Real> {
    fn band<const L: usize, const W: usize, X: XMat<L>>(&mut self, e: &Euler<T>);
}

/// Rotate `C` coefficient vectors: `g_l = D_l f_l`.
impl<T: Real, const N: usize, const C: usize> XBand<T> for Direct<'_, T, N, C> {
    #[inline(always)]
    fn band<const L: usize, const W: usize, X: XMat<L>>(&mut self, e: &Euler<T>) {
        for (f, g) in super::band_pairs::<T, N, C, W>(L, self.src, self.dst) {
            e.band::<L, X>(Split::from_band::<W>(f)).write_band(g);
        }
    }
}

/// The explicit band matrices: column `m` of `D_l` is `D_l e_m`.
impl<T: Real> XBand<T> for Matrix<'_, T> {
    #[inline(always)]
    fn band<const L: usize, const W: usize, X: XMat<L>>(&mut self, e: &Euler<T>) {
        let Some(d) = super::block_mut::<T, W>(self.blocks, L) else {
            return;
        };
        for m in 0..W {
            let mut unit = [T::ZERO; W];
            if let Some(v) = unit.get_mut(m) {
                *v = T::ONE;
            }
            let mut col = [T::ZERO; W];
            e.band::<L, X>(Split::from_band::<W>(&unit))
                .write_band(&mut col);
            super::set_column::<T, W>(d, m, &col);
        }
    }
}

/// The stored block entries of `X_l` (module docs), `None` outside `2..=MAX_ZX_L`.
pub(crate) fn table<T: Real>(l: usize) -> Option<&'static [T]> {
    tables::table::<T>(l)
}

/// The most block entries of a stored band, `⌈(2·16+1)²/4⌉`.
const MAX_BLOCK: usize = (2 * MAX_ZX_L + 1) * (2 * MAX_ZX_L + 1) / 4 + 1;

/// Where band `l`'s stored block entries sit in `X_l`: `(row, column)` of entry `k` in the
/// stored order (output class by class, rows then columns ascending within a class), and
/// how many there are. A `const fn`, so the SSE kernel builds its lane tables from it at
/// compile time; the one walk of the block pattern.
pub(super) const fn positions(l: usize) -> ([(u8, u8); MAX_BLOCK], usize) {
    let mut rc = [(0u8, 0u8); MAX_BLOCK];
    let lay = layout(l);
    let mut k = 0;
    let mut co = 0;
    while co < 4 {
        let ci = swap(co);
        let mut r = lay.off[co];
        while r < lay.off[co + 1] {
            let mut c = lay.off[ci];
            while c < lay.off[ci + 1] && k < MAX_BLOCK {
                rc[k] = (lay.ord[r] as u8, lay.ord[c] as u8);
                k += 1;
                c += 1;
            }
            r += 1;
        }
        co += 1;
    }
    (rc, k)
}

/// Expand band `l`'s stored blocks into the dense row-major `X_l` (`out` of `(2l+1)²`
/// entries); `false` if `l` is not stored or `out` has the wrong length.
pub(crate) fn dense<T: Real>(l: usize, out: &mut [T]) -> bool {
    let w = 2 * l + 1;
    let Some(x) = table::<T>(l) else {
        return false;
    };
    if out.len() != w * w {
        return false;
    }
    out.fill(T::ZERO);
    let (rc, n) = positions(l);
    for (&(r, c), &v) in rc.iter().take(n).zip(x) {
        if let Some(o) = out.get_mut(r as usize * w + c as usize) {
            *o = v;
        }
    }
    n == x.len()
}
