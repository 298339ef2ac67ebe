//! The ZXZXZ rotation in SSE registers and without a square root: x86-64, `f32`, band
//! limits `2 ≤ L ≤` [`MAX_L`]; the default [`Rotation::rotate`](crate::Rotation::rotate) for
//! `3 ≤ L ≤ 7` there (and [`Rotation::rotate_zxzxz`](crate::Rotation::rotate_zxzxz) from
//! `L = 2`).
//!
//! ## Layout
//!
//! The product of `zxzxz.rs`, `D_l = Z(α) X_lᵀ Z(β) X_l Z(γ)`, in a layout where every step is
//! lane-by-lane. Band `l` is four registers, one per parity class of `zxzxz.rs`
//! (`c = 2·[m < 0] + [l+|m| odd]`); lane `j` of class `c` holds `m` with `|m| = p_c + 2j`,
//! `p_c = (l + c) mod 2`. Bands up to 7 fit: a class has at most 4 members.
//!
//! * **z-rotations**: `m` and `−m` sit in the same lane of classes `c` and `c + 2`, so
//!   `(v_m, v_−m) ↦ (v_m cos mθ − v_−m sin mθ, v_m sin mθ + v_−m cos mθ)` is four multiplies
//!   and two adds per pair of registers, with `cos mθ, sin mθ` for even `m` (`0, 2, 4, 6`) and
//!   odd `m` (`1, 3, 5, 7`) in lanes.
//! * **`X_l` and `X_lᵀ`**: both map class `swap(c)` to class `c` (the block pattern), so each
//!   output register is `Σ_k d_k ⊙ x[j ⊕ k]`, the input register with its lanes permuted by
//!   `j ↦ j xor k` (one shuffle) times a constant "xor-diagonal" `d_k[i] = X[n(i)][n(i ⊕ k)]`;
//!   all-zero diagonals are skipped at compile time. The diagonals are built at compile time
//!   from the stored `f32` blocks (`table_f32` in `src/generated/zxzxz.rs`): one source for
//!   `X_l`.
//! * **Bands 2 and 3 share registers**: their classes have at most two members and use only
//!   the diagonals `k = 0, 1`, which keep lane pairs apart, so band 2 sits in lanes 0–1 and
//!   band 3 in lanes 2–3 (asserted at compile time): one pass for both.
//!
//! ## No square root
//!
//! With `u, v` the half angles of `zxzxz.rs` (`a = |u|²`, `b = |v|²`, `a + b ∈ [4, 16]`),
//! `w_γ = u v̄ = ρ e^{iγ}` and `w_α = u v = ρ e^{iα}`, `ρ² = p = ab`, `cos β = (a − b)/(a + b)`,
//! `sin β = 2ρ/(a + b)`. Only `ρ` itself needs a root, and it can be carried instead of
//! divided out: the γ step multiplies lane `m` by `w_γ^m · p^{−⌊m/2⌋}`, which is `e^{imγ}` for
//! even `m` and `ρ·e^{imγ}` for odd `m`. `X_l` maps each class onto one class, so after it a
//! whole register carries `ρ` or not, and in every pair `(v_m, v_−m)` of the β step exactly
//! one member does (the second for even `l`, the first for odd `l`). There β enters as the
//! powers of `z = (a − b) + i·2ρ = (a + b)e^{iβ}`, held as `z^m = c_m + i·s_m·2ρ` (where two
//! sines meet, `(2ρ)² = 4ab`: no root), so `cos mβ = c_m (a+b)^{−m}` and
//! `sin mβ = s_m·2ρ·(a+b)^{−m}` becomes `s_m·2(a+b)^{−m}` (over `ρ`) or `s_m·2ab(a+b)^{−m}`
//! (times `ρ`) as the pair needs. After `X_lᵀ` the registers of odd `m` carry `ρ`, and the α
//! step's `w_α^m·p^{−⌈m/2⌉}` (`ρ^{−1}e^{imα}` for odd `m`) cancels it. So the angles cost two
//! divisions (`1/p`, `1/(a+b)`), which overlap each other and the powers, instead of a square
//! root and a division in series.
//!
//! The powers of all three angles are computed side by side, one register per power `m`
//! with lanes γ, α, β (`w_γ`, `w_α`, `z`: none of them waits for a division), then
//! transposed into each angle's even and odd `m` and scaled there by `p^{−⌊m/2⌋}`,
//! `p^{−⌈m/2⌉}` or `(a+b)^{−m}`. For `L = 3` the transposes produce the layout of the shared
//! band-2/3 pass directly (`Turn::three_paired`). Against three scalar power chains put
//! into lanes one by one, measured in alternating runs of one binary on 2026-12-20, together
//! with the inlined range branch below and the compare-based `Rotation::is_identity`:
//! 0.84–0.93 / 0.93–0.99 / 0.92–0.97× the time at `L = 3 / 4 / 5` (sampling at `L = 2`,
//! through the identity test alone: 0.88–0.92×).
//!
//! Range: the band carries `ρ` on half its registers, so `ρ` must not be small, or tiny
//! and subnormal coefficients lose bits (fuzzing found 2^9 lost at `ρ ≈ 2^-9`), nor large,
//! or huge ones overflow. `a + b ∈ [4, 16]`; a half with squared norm below 1 (`β` below
//! about 30–60°, or near π) is scaled by a power of two to `[1, 4)` (exactly, the sine factors
//! compensated), so `ρ ∈ [√3, 8]` always; below `2^-60` its phase is rounding noise (it
//! enters through terms of size `√a < 2^-30`) and it is replaced by `1`, its sine factors by
//! 0. That case analysis is one branch (`Halves::rescaled`, inlined), which no value waits for
//! when it is not taken; selects in the common path instead cost 15 % at `L = 3`. It is not
//! rare (a quarter of the benchmark's rotations and 18 % of uniformly random ones take it):
//! as an out-of-line `#[cold]` call it made the benchmark's rotations 8 % slower at `L = 3`
//! than a set that never takes it, inlined 4.6 %. The γ powers are normalised before they
//! meet the coefficients (`|w^m|` itself spans `2^±21`).
//!
//! Accuracy: fewer roundings than the scalar path (no root, no `1/√x`): the f32 coefficient
//! error relative to `‖a‖` over 2 000 random rotations is 7.2e-7 / 1.1e-6 / 1.6e-6 at
//! `L = 3 / 5 / 7`, against 1.0e-6 / 1.5e-6 / 2.2e-6 by the scalar ZXZXZ
//! (`tests/rotation.rs`, `f32_zxzxz_at_every_band_limit_and_near_the_poles`, bounds it by
//! `4(L+1)ε` including the poles and both branches).
//!
//! ## Why intrinsics
//!
//! The scalar code of `zxzxz.rs` leaves LLVM's SLP vectoriser to pack the blocks into
//! registers, which it does with many shuffles (1 426 instructions per `L = 5` rotation);
//! portable lane arrays are re-packed the same way. `core::arch` vectors are not re-packed.
//! The intrinsics are safe functions with `#[target_feature(enable = "sse2")]` (Rust 1.87);
//! the one `unsafe` is the call into them from code without that attribute, sound because
//! the module is compiled only where SSE2 is enabled (`cfg(target_feature = "sse2")`, every
//! x86-64 target). The kernel's band functions carry a const parameter `N = (L+1)²` so
//! that each band limit has its own copy, inlined into its one caller: shared copies took
//! the angles through memory and were 25 % slower. Other targets (AArch64 NEON, WebAssembly
//! SIMD, Cortex-M, RISC-V) run the scalar ZXZXZ of `zxzxz.rs`.

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod kernel {
    use core::arch::x86_64::{
        __m128, _mm_add_ps, _mm_movehl_ps, _mm_movelh_ps, _mm_mul_ps, _mm_set1_ps, _mm_setr_ps,
        _mm_shuffle_ps, _mm_sub_ps, _mm_unpackhi_ps, _mm_unpacklo_ps,
    };

    use super::MAX_L;
    use crate::generated::zxzxz::table_f32;
    use crate::rotation::zxzxz::{factors, half_angles, positions, swap};
    use crate::sse::{lanes, vector};
    use crate::{Real, Sh};

    type V = __m128;
    /// Per output class `c`, per xor-shift `k`, the 4 lanes of the diagonal.
    type Diagonals = [[[f32; 4]; 4]; 4];

    /// Band `l`'s index `n = l + m` held in lane `j` of class `c`, or `None` for a zero lane.
    const fn index(l: usize, c: usize, j: usize) -> Option<usize> {
        let am = (l + c) % 2 + 2 * j;
        if am > l || (c >= 2 && am == 0) {
            None
        } else if c < 2 {
            Some(l + am)
        } else {
            Some(l - am)
        }
    }

    /// `X_l` dense (`(2l+1)²` of the 15×15 entries used), from the stored blocks.
    const fn dense(l: usize) -> [[f32; 2 * MAX_L + 1]; 2 * MAX_L + 1] {
        let mut x = [[0.0; 2 * MAX_L + 1]; 2 * MAX_L + 1];
        let t = table_f32(l);
        let (rc, n) = positions(l);
        let mut k = 0;
        while k < n && k < t.len() {
            x[rc[k].0 as usize][rc[k].1 as usize] = t[k];
            k += 1;
        }
        x
    }

    /// The xor-diagonals of `X_l` (`transpose`: of `X_lᵀ`), module docs.
    const fn diagonals(l: usize, transpose: bool) -> Diagonals {
        let x = dense(l);
        let mut d = [[[0.0; 4]; 4]; 4];
        let mut co = 0;
        while co < 4 {
            let mut k = 0;
            while k < 4 {
                let mut i = 0;
                while i < 4 {
                    if let (Some(no), Some(ni)) = (index(l, co, i), index(l, swap(co), i ^ k)) {
                        d[co][k][i] = if transpose { x[ni][no] } else { x[no][ni] };
                    }
                    i += 1;
                }
                k += 1;
            }
            co += 1;
        }
        d
    }

    /// Which diagonals have a non-zero entry.
    const fn used(d: &Diagonals) -> [[bool; 4]; 4] {
        let mut u = [[false; 4]; 4];
        let mut co = 0;
        while co < 4 {
            let mut k = 0;
            while k < 4 {
                let mut i = 0;
                while i < 4 {
                    u[co][k] |= d[co][k][i] != 0.0;
                    i += 1;
                }
                k += 1;
            }
            co += 1;
        }
        u
    }

    /// Band `L`'s constant tables.
    struct Band<const L: usize>;

    /// A band's (or the band pair's) block diagonals and which of them are used.
    struct Tables {
        x: Diagonals,
        xt: Diagonals,
        x_used: [[bool; 4]; 4],
        xt_used: [[bool; 4]; 4],
    }

    const fn tables(x: Diagonals, xt: Diagonals) -> Tables {
        Tables {
            x,
            xt,
            x_used: used(&x),
            xt_used: used(&xt),
        }
    }

    /// Lanes 0–1 of `a` then lanes 0–1 of `b`, per class and diagonal: bands 2 and 3 in one
    /// register set. Their classes have at most two members, and only the diagonals 0 and 1,
    /// which keep lane pairs apart, are used; anything else fails to compile.
    const fn pair(a: Diagonals, b: Diagonals) -> Diagonals {
        let mut d = [[[0.0; 4]; 4]; 4];
        let mut c = 0;
        while c < 4 {
            let mut k = 0;
            while k < 4 {
                let (x, y) = (a[c][k], b[c][k]);
                assert!(x[2] == 0.0 && x[3] == 0.0 && y[2] == 0.0 && y[3] == 0.0);
                assert!(k < 2 || (x[0] == 0.0 && x[1] == 0.0 && y[0] == 0.0 && y[1] == 0.0));
                d[c][k] = [x[0], x[1], y[0], y[1]];
                k += 1;
            }
            c += 1;
        }
        d
    }

    impl<const L: usize> Band<L> {
        const T: Tables = tables(diagonals(L, false), diagonals(L, true));
    }

    /// Bands 2 and 3 side by side.
    const PAIR: Tables = tables(
        pair(diagonals(2, false), diagonals(3, false)),
        pair(diagonals(2, true), diagonals(3, true)),
    );

    /// `Σ_k d_k ⊙ x[j ⊕ k]` over the used diagonals; the sum starts at `−0`, which the
    /// compiler folds away (`−0 + t = t` exactly).
    #[inline]
    #[target_feature(enable = "sse2")]
    fn block(d: &[[f32; 4]; 4], u: &[bool; 4], x: V) -> V {
        let mut acc = _mm_set1_ps(-0.0);
        if u[0] {
            acc = _mm_add_ps(acc, _mm_mul_ps(vector(d[0]), x));
        }
        if u[1] {
            let s = _mm_shuffle_ps::<0b10_11_00_01>(x, x);
            acc = _mm_add_ps(acc, _mm_mul_ps(vector(d[1]), s));
        }
        if u[2] {
            let s = _mm_shuffle_ps::<0b01_00_11_10>(x, x);
            acc = _mm_add_ps(acc, _mm_mul_ps(vector(d[2]), s));
        }
        if u[3] {
            let s = _mm_shuffle_ps::<0b00_01_10_11>(x, x);
            acc = _mm_add_ps(acc, _mm_mul_ps(vector(d[3]), s));
        }
        acc
    }

    /// `X v` (or `Xᵀ v`) in the class layout: class `c` from class `swap(c)`.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn product(d: &Diagonals, u: &[[bool; 4]; 4], v: &[V; 4]) -> [V; 4] {
        [
            block(&d[0], &u[0], v[0]),
            block(&d[1], &u[1], v[2]),
            block(&d[2], &u[2], v[1]),
            block(&d[3], &u[3], v[3]),
        ]
    }

    /// One z-rotation in lanes, per parity of `m` (`m = 2j`, `m = 2j + 1`): `cos mθ` and the
    /// sine as it multiplies the first (`sp`) and the second (`sq`) member of each pair
    /// `(v_m, v_−m)`. They differ only for β, where one member carries `ρ` (module docs):
    /// `sin mβ/ρ` and `sin mβ·ρ`, the first for the member without `ρ`.
    #[derive(Clone, Copy)]
    struct Turn {
        even: (V, V, V),
        odd: (V, V, V),
    }

    /// The three angles' powers side by side, lane 0 γ, lane 1 α, lane 2 β: from
    /// `z = c₁ + i·s₁·√k` per lane, `z^m = c_m + i·s_m·√k` for `m ≤ L` (zero above; a
    /// product's real part is `c_a c_b − k·s_a s_b`, so `√k` is never formed), by the
    /// products of `zxzxz::factors`, one vector operation for all three angles.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn powers<const N: usize>(c1: V, s1: V, k: V) -> ([V; MAX_L + 1], [V; MAX_L + 1]) {
        let lmax = Sh::<f32, N>::L;
        let zero = _mm_set1_ps(0.0);
        let (mut c, mut s) = ([zero; MAX_L + 1], [zero; MAX_L + 1]);
        c[0] = _mm_set1_ps(1.0);
        c[1] = c1;
        s[1] = s1;
        let mut m = 2;
        while m <= lmax && m <= MAX_L {
            let (a, b) = factors(m);
            let ss = _mm_mul_ps(s[a], s[b]);
            c[m] = _mm_sub_ps(_mm_mul_ps(c[a], c[b]), _mm_mul_ps(k, ss));
            s[m] = _mm_add_ps(_mm_mul_ps(c[a], s[b]), _mm_mul_ps(s[a], c[b]));
            m += 1;
        }
        (c, s)
    }

    /// Rows `r[0..4]` (lanes γ, α, β) to the columns γ, α, β: each angle's four rows in lanes.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn columns(r0: V, r1: V, r2: V, r3: V) -> [V; 3] {
        let (lo01, lo23) = (_mm_unpacklo_ps(r0, r1), _mm_unpacklo_ps(r2, r3));
        let (hi01, hi23) = (_mm_unpackhi_ps(r0, r1), _mm_unpackhi_ps(r2, r3));
        [
            _mm_movelh_ps(lo01, lo23),
            _mm_movehl_ps(lo23, lo01),
            _mm_movelh_ps(hi01, hi23),
        ]
    }

    impl Turn {
        /// The three z-rotations from the side-by-side powers ([`powers`]): `cos mθ` and
        /// `sin mθ` in lanes `m = 0, 2, 4, 6` and `m = 1, 3, 5, 7`, each scaled per parity
        /// (`scale[angle] = (even, odd)`, lane by lane), and β's sines once more by `lo` and
        /// `hi` (the member without and with `ρ`, module docs).
        #[inline]
        #[target_feature(enable = "sse2")]
        fn three(a: &Angles) -> [Self; 3] {
            let (c, s) = (&a.c, &a.s);
            let ce = columns(c[0], c[2], c[4], c[6]);
            let co = columns(c[1], c[3], c[5], c[7]);
            let se = columns(s[0], s[2], s[4], s[6]);
            let so = columns(s[1], s[3], s[5], s[7]);
            let turn = |i: usize, lo: V, hi: V| {
                let (e, o) = a.scale[i];
                let (se, so) = (_mm_mul_ps(se[i], e), _mm_mul_ps(so[i], o));
                Self {
                    even: (_mm_mul_ps(ce[i], e), _mm_mul_ps(se, lo), _mm_mul_ps(se, hi)),
                    odd: (_mm_mul_ps(co[i], o), _mm_mul_ps(so, lo), _mm_mul_ps(so, hi)),
                }
            };
            let one = _mm_set1_ps(1.0);
            [turn(0, one, one), turn(1, one, one), turn(2, a.lo, a.hi)]
        }

        /// What [`Turn::paired`] makes of [`Turn::three`], from the rows `m = 0, 2, 1, 3`
        /// directly (for `L = 3`, where nothing needs the plain turns): lanes 0–1 even `m` (band 2), lanes 2–3 odd `m` (band 3), and the `odd`
        /// half the same with its halves swapped.
        #[inline]
        #[target_feature(enable = "sse2")]
        fn three_paired(a: &Angles) -> [Self; 3] {
            let (c, s) = (&a.c, &a.s);
            let cp = columns(c[0], c[2], c[1], c[3]);
            let sp = columns(s[0], s[2], s[1], s[3]);
            let swap = |v: V| _mm_shuffle_ps::<0b01_00_11_10>(v, v);
            // In band 3 the other member of each pair carries `ρ` (see `paired`).
            let lh = _mm_movelh_ps(a.lo, a.hi);
            let hl = _mm_movelh_ps(a.hi, a.lo);
            let turn = |i: usize, lo: V, hi: V| {
                let (e, o) = a.scale[i];
                let k = _mm_movelh_ps(e, o);
                let (c, s) = (_mm_mul_ps(cp[i], k), _mm_mul_ps(sp[i], k));
                let (sl, sh) = (_mm_mul_ps(s, lo), _mm_mul_ps(s, hi));
                Self {
                    even: (c, sl, sh),
                    odd: (swap(c), _mm_mul_ps(swap(s), lo), _mm_mul_ps(swap(s), hi)),
                }
            };
            let one = _mm_set1_ps(1.0);
            [turn(0, one, one), turn(1, one, one), turn(2, lh, hl)]
        }

        /// `Z_L(θ) v`: classes `0, 2` hold `|m| ≡ L`, classes `1, 3` the other parity; in each
        /// pair the member carrying `ρ` (β only) is the second for even `L`, the first for
        /// odd `L`.
        #[inline]
        #[target_feature(enable = "sse2")]
        fn rotate<const L: usize>(&self, v: [V; 4]) -> [V; 4] {
            let even_l = L.is_multiple_of(2);
            let (a, b) = if even_l {
                (self.even, self.odd)
            } else {
                (self.odd, self.even)
            };
            // `(p, q) ↦ (p c − q s_p, p s_q + q c)` lane by lane.
            let turn = |(c, lo, hi): (V, V, V), p: V, q: V| {
                let (sp, sq) = if even_l { (lo, hi) } else { (hi, lo) };
                (
                    _mm_sub_ps(_mm_mul_ps(p, c), _mm_mul_ps(q, sp)),
                    _mm_add_ps(_mm_mul_ps(p, sq), _mm_mul_ps(q, c)),
                )
            };
            let (p0, q0) = turn(a, v[0], v[2]);
            let (p1, q1) = turn(b, v[1], v[3]);
            [p0, p1, q0, q1]
        }

        /// Bands 2 and 3 side by side (lanes 0–1 and 2–3) as a band of even `L` sees them:
        /// the pair of classes 0 and 2 is even `m` in band 2 and odd `m` in band 3, and in
        /// band 3 the other member of each pair carries `ρ`.
        #[inline]
        #[target_feature(enable = "sse2")]
        fn paired(&self) -> Self {
            let lh = |a: V, b: V| _mm_movelh_ps(a, b);
            let (e, o) = (self.even, self.odd);
            Self {
                even: (lh(e.0, o.0), lh(e.1, o.2), lh(e.2, o.1)),
                odd: (lh(o.0, e.0), lh(o.1, e.2), lh(o.2, e.1)),
            }
        }
    }

    // Thresholds of the half angles' squared norms: below `DOWN` a half is rescaled, below
    // `TINY` (2^-60) replaced (module docs, range).
    const DOWN: f32 = 1.0;
    const TINY: f32 = 8.673_617e-19;

    /// The half angles as the powers below use them: `u, v`, their squared norms `a₁, b₁`,
    /// and the scales `s_u s_v` and `1/(s_u s_v)` applied to them.
    struct Halves {
        u: (f32, f32),
        v: (f32, f32),
        ab1: (f32, f32),
        susv: f32,
        dudv: f32,
    }

    impl Halves {
        /// `a + b ∈ [4, 16]`, so at most one of them is below 1. That half is scaled by a
        /// power of two `s` (exactly) to `a s² ∈ [1, 4)`, so that `ρ`, which the band
        /// carries, stays in `[√3, 8]`; below `2^-60` its phase is rounding noise (it enters
        /// only through terms of size `√a < 2^-30`) and it is replaced by `1`, its sine
        /// factors by 0.
        #[inline(always)]
        fn rescaled(u0: f32, u1: f32, v0: f32, v1: f32, a: f32, b: f32) -> Self {
            let scale = |x0: f32, x1: f32, n: f32| {
                if n < TINY {
                    ((1.0, 0.0), 1.0, 0.0, 0.0)
                } else if n < DOWN {
                    // `s = 2^k`, `k = −⌊log₂ n / 2⌋`: `n s² ∈ [1, 4)`.
                    let k = -<f32 as Real>::exponent(n).div_euclid(2);
                    let (s, d) = (<f32 as Real>::pow2(k), <f32 as Real>::pow2(-k));
                    ((x0 * s, x1 * s), n * (s * s), s, d)
                } else {
                    ((x0, x1), n, 1.0, 1.0)
                }
            };
            let (u, a1, su, du) = scale(u0, u1, a);
            let (v, b1, sv, dv) = scale(v0, v1, b);
            Self {
                u,
                v,
                ab1: (a1, b1),
                susv: su * sv,
                dudv: du * dv,
            }
        }
    }

    /// The three z-rotations of one rotation.
    pub(super) struct Euler {
        alpha: Turn,
        beta: Turn,
        gamma: Turn,
    }

    impl Euler {
        /// The z-rotations `[γ, α, β]` as [`Turn::three`] or [`Turn::three_paired`] give them.
        #[inline]
        #[target_feature(enable = "sse2")]
        fn of([gamma, alpha, beta]: [Turn; 3]) -> Self {
            Self { alpha, beta, gamma }
        }
    }

    /// The three angles as [`Turn`]s are built from them: the side-by-side powers
    /// ([`powers`]), per angle the scales of even and odd `m`, and β's sine factors.
    struct Angles {
        c: [V; MAX_L + 1],
        s: [V; MAX_L + 1],
        scale: [(V, V); 3],
        lo: V,
        hi: V,
    }

    impl Angles {
        /// The angles of `r` (module docs).
        #[inline]
        #[target_feature(enable = "sse2")]
        fn new<const N: usize>(r: &[[f32; 3]; 3]) -> Self {
            // Generic in `N = (L+1)²` so that each band limit has its own copy, inlined.
            let ((u0, u1), (v0, v1)) = half_angles(r);
            let (a, b) = (u0 * u0 + u1 * u1, v0 * v0 + v1 * v1);
            // `a + b ∈ [4, 16]` (module docs, range). The common case as it is; a half below 1
            // behind a branch whose outcome nothing waits for when it is not taken (selects in
            // the common path cost 15 % at `L = 3`). `(s_u s_v, 1/(s_u s_v))` are zero where a
            // half was replaced, and so are the sine factors.
            let mut h = Halves {
                u: (u0, u1),
                v: (v0, v1),
                ab1: (a, b),
                susv: 1.0,
                dudv: 1.0,
            };
            if (a < DOWN) | (b < DOWN) {
                h = Halves::rescaled(u0, u1, v0, v1, a, b);
            }
            let Halves {
                u: (u0, u1),
                v: (v0, v1),
                ab1: (a1, b1),
                susv,
                dudv,
            } = h;
            // `w = u v̄ = ρ e^{iγ}`, `u v = ρ e^{iα}`, `ρ² = p`; β as `z = (a − b) + i·2ρ =
            // (a + b) e^{iβ}`, `√k = 2ρ`. None of the three waits for a division: the
            // normalisations `p^{−⌊m/2⌋}`, `p^{−⌈m/2⌉}` and `(a + b)^{−m}` come after.
            let p = a1 * b1;
            let (q, ih) = (1.0 / p, 1.0 / (a + b));
            let (c, s) = powers::<N>(
                _mm_setr_ps(u0 * v0 + u1 * v1, u0 * v0 - u1 * v1, a - b, 0.0),
                _mm_setr_ps(u1 * v0 - u0 * v1, u0 * v1 + u1 * v0, 1.0, 0.0),
                _mm_setr_ps(1.0, 1.0, 4.0 * (a * b), 0.0),
            );
            // `[1, x, x², x³]`: the scales of lanes `j = 0…3`, i.e. `m = 2j` and `2j + 1`.
            let cubic = |x: f32| _mm_setr_ps(1.0, x, x * x, x * x * x);
            let (qe, ie) = (cubic(q), cubic(ih * ih));
            let (qo, io) = (
                _mm_mul_ps(qe, _mm_set1_ps(q)),
                _mm_mul_ps(ie, _mm_set1_ps(ih)),
            );
            // `sin mβ = s_m·2ρ·(a+b)^{−m}`; over `ρ` (with `ρ` scaled by `s_u s_v`) and times it.
            let (lo, hi) = (2.0 * dudv, 2.0 * (a * b) * susv);
            Self {
                c,
                s,
                // γ scaled before use, not after the z-rotation: unscaled `|w^m| = ρ^m` would
                // take the coefficients out of range (`ρ⁷` spans 2^±66).
                scale: [(qe, qe), (qe, qo), (ie, io)],
                lo: _mm_set1_ps(lo),
                hi: _mm_set1_ps(hi),
            }
        }
    }

    impl Euler {
        /// `D_L v` in the class layout with the tables `t`. (`N`, the band limit's `(L+1)²`,
        /// only makes each band limit's copy its own, so that it is inlined into its one
        /// caller: a shared copy takes the angles through memory.)
        #[inline]
        #[target_feature(enable = "sse2")]
        fn run<const L: usize, const N: usize>(&self, t: &Tables, v: [V; 4]) -> [V; 4] {
            let v = self.gamma.rotate::<L>(v);
            let v = product(&t.x, &t.x_used, &v);
            let v = self.beta.rotate::<L>(v);
            let v = product(&t.xt, &t.xt_used, &v);
            self.alpha.rotate::<L>(v)
        }

        /// Band `L` (`W = 2L + 1` coefficients) of `g` from band `L` of `f`.
        #[inline]
        #[target_feature(enable = "sse2")]
        fn band<const L: usize, const W: usize, const N: usize>(
            &self,
            f: &[f32; W],
            g: &mut [f32; W],
        ) {
            store::<L, W>(self.run::<L, N>(&Band::<L>::T, load::<L, W>(f)), g);
        }

        /// The three z-rotations for bands 2 and 3 side by side ([`Turn::paired`]).
        #[inline]
        #[target_feature(enable = "sse2")]
        fn paired<const N: usize>(&self) -> Self {
            Self {
                alpha: self.alpha.paired(),
                beta: self.beta.paired(),
                gamma: self.gamma.paired(),
            }
        }

        /// Bands 2 and 3 at once, `self` from [`Euler::paired`]: half the register work of
        /// two passes, their classes filling only two lanes each.
        #[inline]
        #[target_feature(enable = "sse2")]
        fn pair<const N: usize>(
            &self,
            f2: &[f32; 5],
            g2: &mut [f32; 5],
            f3: &[f32; 7],
            g3: &mut [f32; 7],
        ) {
            let (a, b) = (load::<2, 5>(f2), load::<3, 7>(f3));
            let lh = |i: usize| _mm_movelh_ps(a[i], b[i]);
            let v = self.run::<2, N>(&PAIR, [lh(0), lh(1), lh(2), lh(3)]);
            let hl = |i: usize| _mm_movehl_ps(v[i], v[i]);
            store::<2, 5>(v, g2);
            store::<3, 7>([hl(0), hl(1), hl(2), hl(3)], g3);
        }
    }

    /// Band `L` into the class layout: eight contiguous coefficients on either side of
    /// `m = 0` (zero outside the band) and one shuffle per class picking every other one.
    /// Lane 0 of the even negative class (`m = 0`, no partner) gets `f_{L,0}` rather than
    /// zero, one shuffle less: the z-rotations leave that lane's partner alone (`sin 0 = 0`)
    /// and the block diagonals are zero wherever it enters, so it never reaches an output.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn load<const L: usize, const W: usize>(f: &[f32; W]) -> [V; 4] {
        let at = |n: usize| f.get(n).copied().unwrap_or(0.0);
        let four = |n: usize| {
            let at = |i: usize| at(n.wrapping_add(i));
            vector([at(0), at(1), at(2), at(3)])
        };
        // Indices below 0 wrap to huge values, which `at` reads as zero.
        let (up0, up1) = (four(L), four(L + 4));
        let (lo0, lo1) = (four(L.wrapping_sub(3)), four(L.wrapping_sub(7)));
        let even_up = _mm_shuffle_ps::<0x88>(up0, up1); // m = 0, 2, 4, 6
        let odd_up = _mm_shuffle_ps::<0xDD>(up0, up1); // m = 1, 3, 5, 7
        let even_lo = _mm_shuffle_ps::<0x77>(lo0, lo1); // m = (0), −2, −4, −6
        let odd_lo = _mm_shuffle_ps::<0x22>(lo0, lo1); // m = −1, −3, −5, −7
        if L.is_multiple_of(2) {
            [even_up, odd_up, even_lo, odd_lo]
        } else {
            [odd_up, even_up, odd_lo, even_lo]
        }
    }

    /// The inverse of [`load`]: interleave the parities back into runs of ascending `|m|`
    /// and write the lanes that fall inside the band.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn store<const L: usize, const W: usize>(v: [V; 4], g: &mut [f32; W]) {
        let [even_up, odd_up, even_lo, odd_lo] = if L.is_multiple_of(2) {
            v
        } else {
            [v[1], v[0], v[3], v[2]]
        };
        let mut put = |n: usize, x: V| {
            for (i, y) in lanes(x).into_iter().enumerate() {
                // Indices below 0 wrap to huge values and are skipped like those above.
                if let Some(o) = g.get_mut(n.wrapping_add(i)) {
                    *o = y;
                }
            }
        };
        let rev = |x: V| _mm_shuffle_ps::<0b00_01_10_11>(x, x);
        // The negative runs first, reversed to ascending `n` (`m = −7…−4` and `−3…0`): their
        // `m = 0` lane is the padding, overwritten by the positive run after it.
        put(L.wrapping_sub(7), rev(_mm_unpackhi_ps(even_lo, odd_lo)));
        put(L.wrapping_sub(3), rev(_mm_unpacklo_ps(even_lo, odd_lo)));
        put(L, _mm_unpacklo_ps(even_up, odd_up));
        put(L + 4, _mm_unpackhi_ps(even_up, odd_up));
    }

    /// The `W` coefficients from index `off` as an `f32` array: `None` for another `T`.
    #[inline]
    fn view<T: Real, const W: usize>(f: &[T], off: usize) -> Option<&[f32; W]> {
        T::as_f32s(f)?.get(off..off + W)?.try_into().ok()
    }

    /// [`view`], mutable.
    #[inline]
    fn view_mut<T: Real, const W: usize>(f: &mut [T], off: usize) -> Option<&mut [f32; W]> {
        T::as_f32s_mut(f)?.get_mut(off..off + W)?.try_into().ok()
    }

    /// Band `L` of every channel through [`Euler::band`] (`f32` only: for another `T` the
    /// views are `None` and nothing is written).
    #[inline]
    #[target_feature(enable = "sse2")]
    fn bands<const L: usize, const W: usize, T: Real, const N: usize, const C: usize>(
        e: &Euler,
        f: &[Sh<T, N>; C],
        g: &mut [Sh<T, N>; C],
    ) {
        for (fc, gc) in f.iter().zip(g.iter_mut()) {
            let src = view::<T, W>(&fc.coeffs, L * L);
            if let (Some(src), Some(dst)) = (src, view_mut::<T, W>(&mut gc.coeffs, L * L)) {
                e.band::<L, W, N>(src, dst);
            }
        }
    }

    /// Bands 2 and 3 of every channel through [`Euler::pair`].
    #[inline]
    #[target_feature(enable = "sse2")]
    fn pairs<T: Real, const N: usize, const C: usize>(
        e: &Euler,
        f: &[Sh<T, N>; C],
        g: &mut [Sh<T, N>; C],
    ) {
        for (fc, gc) in f.iter().zip(g.iter_mut()) {
            // Bands 2 and 3 are `[4, 9)` and `[9, 16)`.
            let (f2, f3) = (view::<T, 5>(&fc.coeffs, 4), view::<T, 7>(&fc.coeffs, 9));
            let (lo, hi) = gc.coeffs.split_at_mut(9.min(N));
            if let (Some(f2), Some(f3), Some(g2), Some(g3)) =
                (f2, f3, view_mut::<T, 5>(lo, 4), view_mut::<T, 7>(hi, 0))
            {
                e.pair::<N>(f2, g2, f3, g3);
            }
        }
    }

    /// Bands `2..=L` of every channel `g[c]` from `f[c]`.
    #[inline]
    #[target_feature(enable = "sse2")]
    pub(super) fn rotate<T: Real, const N: usize, const C: usize>(
        r: &[[f32; 3]; 3],
        f: &[Sh<T, N>; C],
        g: &mut [Sh<T, N>; C],
    ) {
        let lmax = Sh::<T, N>::L;
        // One function per band limit, called once: everything inlines and folds.
        let a = Angles::new::<N>(r);
        let e = Euler::of(Turn::three(&a));
        if lmax >= 3 {
            // At `L = 3` nothing else uses `e` (so it is not computed) and the paired turns
            // come from their own transposes; above, moving lanes of `e` is cheaper (building
            // them by transposes there measured 3–7 % slower at `L = 4, 5`).
            let p = if lmax == 3 {
                Euler::of(Turn::three_paired(&a))
            } else {
                e.paired::<N>()
            };
            pairs::<T, N, C>(&p, f, g);
        } else if lmax >= 2 {
            bands::<2, 5, T, N, C>(&e, f, g);
        }
        if lmax >= 4 {
            bands::<4, 9, T, N, C>(&e, f, g);
        }
        if lmax >= 5 {
            bands::<5, 11, T, N, C>(&e, f, g);
        }
        if lmax >= 6 {
            bands::<6, 13, T, N, C>(&e, f, g);
        }
        if lmax >= 7 {
            bands::<7, 15, T, N, C>(&e, f, g);
        }
    }
}

use crate::{Real, Sh};

/// The largest band limit of the kernel (a parity class of band 7 has 4 members, one
/// register).
pub(crate) const MAX_L: usize = 7;

/// Bands `2..=L` of every channel of `g` from `f` by the kernel, and `true`, where the
/// kernel applies (x86-64, `f32`, `2 ≤ L ≤` [`MAX_L`]; a constant); otherwise `false` and
/// nothing is written.
#[inline(always)]
pub(crate) fn rotate<T: Real, const N: usize, const C: usize>(
    m: &[[T; 3]; 3],
    f: &[Sh<T, N>; C],
    g: &mut [Sh<T, N>; C],
) -> bool {
    let applies = cfg!(all(target_arch = "x86_64", target_feature = "sse2"))
        && T::MANTISSA_DIGITS == f32::MANTISSA_DIGITS
        && (2..=MAX_L).contains(&Sh::<T, N>::L);
    if !applies {
        return false;
    }
    let mut r = [[0.0f32; 3]; 3];
    for (ro, ri) in r.iter_mut().zip(m) {
        for (o, &v) in ro.iter_mut().zip(ri) {
            *o = v.to_f64() as f32;
        }
    }
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    // SAFETY: the kernel's only requirement is SSE2, which this `cfg` guarantees (it is part
    // of every x86-64 target); `target_feature` functions are unsafe to call only because the
    // compiler cannot see that from a function without the attribute.
    #[allow(unsafe_code)]
    unsafe {
        kernel::rotate(&r, f, g);
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    let _ = (r, f, g);
    true
}
