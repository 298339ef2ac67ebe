//! Coefficient storage: [`Sh<T, N>`], `N = (L+1)²` real coefficients in index order
//! `i = l(l+1) + m`.

use core::ops::{Add, AddAssign, Index, IndexMut, Mul, MulAssign, Neg, Sub, SubAssign};

use crate::{Math, Real};

/// The number of coefficients of a band limit: `(L+1)²`.
///
/// Use it to name a type by its band limit: `Sh<f32, { coeff_count(4) }>` holds bands `0..=4`.
#[inline(always)]
pub const fn coeff_count(l: usize) -> usize {
    (l + 1) * (l + 1)
}

/// The band limit `L` of a coefficient count `N = (L+1)²`, or `None` if `N` is not a non-zero
/// perfect square.
#[inline(always)]
pub const fn band_limit(n: usize) -> Option<usize> {
    let r = n.isqrt();
    if r * r == n && r > 0 {
        Some(r - 1)
    } else {
        None
    }
}

/// The index of `Y_l^m` in a coefficient array: `l(l+1) + m`, for `|m| ≤ l`.
#[inline(always)]
pub const fn index(l: usize, m: isize) -> usize {
    (l * (l + 1)).wrapping_add_signed(m)
}

/// Real SH coefficients of bands `0..=L`, where `N = (L+1)²` is fixed at compile time.
///
/// Stable Rust cannot write `[T; (L+1)*(L+1)]` for a const `L`, so the type carries the
/// coefficient count `N` and derives [`Sh::L`] from it; a count that is not a perfect square, or a
/// band limit above [`Real::MAX_L`], is a compile-time error:
///
/// ```compile_fail
/// let _ = shkernel::Sh::<f32, 10>::zero(); // 10 is not (L+1)²
/// ```
/// ```compile_fail
/// let _ = shkernel::Sh::<f64, { shkernel::coeff_count(65) }>::zero(); // above MAX_L = 64
/// ```
/// ```
/// use shkernel::{coeff_count, Sh};
/// let a = Sh::<f32, { coeff_count(2) }>::zero();
/// assert_eq!(Sh::<f32, 9>::L, 2);
/// assert_eq!(a.as_array().len(), 9);
/// ```
///
/// `Sh` is `Copy`, `#[repr(transparent)]` over `[T; N]`, and never allocates. It is a vector
/// space (`+`, `−`, scalar `*`), with the L2 inner product of the functions it represents
/// ([`Sh::dot`]: `⟨f, g⟩ = ∫ f g dω = Σ a_i b_i` by orthonormality).
#[derive(Clone, Copy, PartialEq)]
#[cfg_attr(feature = "bytemuck", derive(bytemuck::Pod, bytemuck::Zeroable))]
#[repr(transparent)]
pub struct Sh<T, const N: usize> {
    /// The coefficients `a_i`, `i = l(l+1) + m`.
    pub coeffs: [T; N],
}

impl<T: Real, const N: usize> Sh<T, N> {
    /// The band limit `L` (`N = (L+1)²`); evaluating it rejects bad `N` at compile time.
    pub const L: usize = {
        let l = match band_limit(N) {
            Some(l) => l,
            None => panic!("Sh<T, N>: N must be a perfect square (L+1)^2"),
        };
        assert!(
            l <= T::MAX_L,
            "Sh<T, N>: band limit L exceeds T::MAX_L for this precision"
        );
        l
    };
    /// The number of coefficients, `N`.
    pub const LEN: usize = N;

    /// All coefficients zero (the zero function).
    #[inline(always)]
    pub const fn zero() -> Self {
        let _ = Self::L;
        Self {
            coeffs: [T::ZERO; N],
        }
    }

    /// Wrap an array of coefficients in index order `l(l+1)+m`.
    #[inline(always)]
    pub const fn from_array(coeffs: [T; N]) -> Self {
        let _ = Self::L;
        Self { coeffs }
    }

    /// The coefficients as an array.
    #[inline(always)]
    pub const fn as_array(&self) -> &[T; N] {
        &self.coeffs
    }

    /// The coefficients as a mutable array.
    #[inline(always)]
    pub fn as_mut_array(&mut self) -> &mut [T; N] {
        &mut self.coeffs
    }

    /// The coefficients in index order.
    #[inline]
    pub fn iter(&self) -> core::slice::Iter<'_, T> {
        self.coeffs.iter()
    }

    /// The coefficients in index order, mutably.
    #[inline]
    pub fn iter_mut(&mut self) -> core::slice::IterMut<'_, T> {
        self.coeffs.iter_mut()
    }

    /// The coefficient of `Y_l^m`, or `None` if `l > L` or `|m| > l`.
    #[inline]
    pub fn get(&self, l: usize, m: isize) -> Option<T> {
        if l > Self::L || m.unsigned_abs() > l {
            return None;
        }
        Some(self.coeffs[index(l, m)])
    }

    /// Band `l` (`2l+1` coefficients, `m = −l..=l`), or `None` if `l > L`.
    #[inline]
    pub fn band(&self, l: usize) -> Option<&[T]> {
        if l > Self::L {
            return None;
        }
        self.coeffs.get(l * l..(l + 1) * (l + 1))
    }

    /// Band `l` mutably, or `None` if `l > L`.
    #[inline]
    pub fn band_mut(&mut self, l: usize) -> Option<&mut [T]> {
        if l > Self::L {
            return None;
        }
        self.coeffs.get_mut(l * l..(l + 1) * (l + 1))
    }

    /// The bands in order, `(l, &[a_l,−l … a_l,l])`.
    #[inline]
    pub fn bands(&self) -> Bands<'_, T> {
        Bands {
            rest: &self.coeffs,
            l: 0,
        }
    }

    /// The bands in order, mutably.
    #[inline]
    pub fn bands_mut(&mut self) -> BandsMut<'_, T> {
        BandsMut {
            rest: &mut self.coeffs,
            l: 0,
        }
    }

    /// The inner product `⟨f, g⟩ = ∫ f g dω = Σ_i a_i b_i`.
    ///
    /// On targets with SIMD floats (x86-64, AArch64, WASM-SIMD) summed in 8 interleaved partial
    /// sums (`i mod 8`, two or one vector registers) added pairwise at the end: 8 chains of
    /// `⌈N/8⌉` additions instead of one of `N`, so the sum runs at the adders' throughput
    /// rather than their latency (`Sh::eval` in f32 on x86-64: 0.52–0.77× the time at
    /// `L = 4 … 16`; no bounds check is left in the loop), with rounding error at most
    /// `(⌈N/8⌉ + 3)·ε·Σ|a_i b_i|` (one chain: `(N − 1)·ε·Σ|a_i b_i|`). Elsewhere (Cortex-M,
    /// RISC-V: one lane per instruction, and an in-order adder whose result is ready the next
    /// cycle) in one chain, which there is the shortest code.
    #[inline]
    pub fn dot(&self, other: &Self) -> T {
        const W: usize = 8;
        let (a, b) = (&self.coeffs, &other.coeffs);
        if !crate::real::SIMD_FLOATS {
            let mut s = T::ZERO;
            for (a, b) in a.iter().zip(b) {
                s += *a * *b;
            }
            return s;
        }
        let mut s = [T::ZERO; W];
        let full = a.chunks_exact(W).zip(b.chunks_exact(W));
        for (a, b) in full {
            for k in 0..W {
                s[k] += a[k] * b[k];
            }
        }
        let tail = a.chunks_exact(W).remainder().iter();
        for (k, (a, b)) in tail.zip(b.chunks_exact(W).remainder()).enumerate() {
            s[k] += *a * *b;
        }
        ((s[0] + s[4]) + (s[2] + s[6])) + ((s[1] + s[5]) + (s[3] + s[7]))
    }

    /// Parseval: `‖f‖² = ∫ f² dω = Σ_i a_i²`.
    #[inline]
    pub fn norm_squared(&self) -> T {
        self.dot(self)
    }

    /// `‖f‖ = √(Σ a_i²)` with backend `M`.
    #[inline]
    pub fn norm_with<M: Math<T>>(&self) -> T {
        M::sqrt(self.norm_squared())
    }

    /// `‖f‖` with the type's default backend.
    #[inline]
    pub fn norm(&self) -> T {
        self.norm_with::<T::DefaultMath>()
    }

    /// The energy of band `l`, `Σ_m a_lm²` (zero for `l > L`). The energies of all bands sum to
    /// [`Sh::norm_squared`]; band energies are invariant under rotation.
    #[inline]
    pub fn band_energy(&self, l: usize) -> T {
        match self.band(l) {
            Some(b) => b.iter().map(|&a| a * a).sum(),
            None => T::ZERO,
        }
    }

    /// The squared L2 error of keeping only bands `0..=keep`: `‖f − f_keep‖² = Σ_{l > keep}
    /// Σ_m a_lm²` (Parseval). Zero when `keep ≥ L`.
    #[inline]
    pub fn truncation_error_squared(&self, keep: usize) -> T {
        let start = coeff_count(keep).min(N);
        self.coeffs[start..].iter().map(|&a| a * a).sum()
    }

    /// The relative L2 error of keeping bands `0..=keep`, `‖f − f_keep‖ / ‖f‖` (zero for the zero
    /// function), with backend `M`.
    #[inline]
    pub fn relative_truncation_error_with<M: Math<T>>(&self, keep: usize) -> T {
        let total = self.norm_squared();
        if total == T::ZERO {
            return T::ZERO;
        }
        M::sqrt(self.truncation_error_squared(keep) / total)
    }

    /// Change the band limit: keep bands `0..=min(L, L2)` and zero any new ones. Truncation is
    /// the best L2 approximation with fewer bands (its error is
    /// [`Sh::truncation_error_squared`]).
    #[inline]
    pub fn resize<const N2: usize>(&self) -> Sh<T, N2> {
        let mut out = Sh::<T, N2>::zero();
        let n = if N < N2 { N } else { N2 };
        out.coeffs[..n].copy_from_slice(&self.coeffs[..n]);
        out
    }

    /// Multiply band `l` by `w[l]` for every band (a zonal filter, window or convolution in
    /// coefficient space). Bands beyond `w.len()` are multiplied by zero.
    #[inline]
    pub fn scale_bands(&mut self, w: &[T]) {
        for (l, band) in self.bands_mut() {
            let f = w.get(l).copied().unwrap_or(T::ZERO);
            for a in band {
                *a *= f;
            }
        }
    }

    /// Apply `f` to every coefficient.
    #[inline]
    pub fn map(self, mut f: impl FnMut(T) -> T) -> Self {
        let mut out = self;
        for a in out.coeffs.iter_mut() {
            *a = f(*a);
        }
        out
    }

    /// Convert the precision of every coefficient (through `f64`, rounding to nearest).
    #[inline]
    pub fn cast<U: Real>(&self) -> Sh<U, N> {
        let mut out = Sh::<U, N>::zero();
        for (o, &a) in out.coeffs.iter_mut().zip(self.coeffs.iter()) {
            *o = U::from_f64(a.to_f64());
        }
        out
    }

    /// Whether every coefficient is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.coeffs.iter().all(|a| a.is_finite())
    }
}

impl<T: Real, const N: usize> Default for Sh<T, N> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<T: Real, const N: usize> core::fmt::Debug for Sh<T, N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Sh")
            .field("L", &Self::L)
            .field("coeffs", &&self.coeffs[..])
            .finish()
    }
}

#[cfg(feature = "defmt")]
impl<T: Real + defmt::Format, const N: usize> defmt::Format for Sh<T, N> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Sh {{ L: {=usize}, coeffs: {=[?]} }}",
            Self::L,
            &self.coeffs[..]
        )
    }
}

impl<T: Real, const N: usize> From<[T; N]> for Sh<T, N> {
    fn from(coeffs: [T; N]) -> Self {
        Self::from_array(coeffs)
    }
}

impl<T: Real, const N: usize> From<Sh<T, N>> for [T; N] {
    fn from(s: Sh<T, N>) -> [T; N] {
        s.coeffs
    }
}

impl<T, const N: usize> Index<usize> for Sh<T, N> {
    type Output = T;
    #[inline(always)]
    fn index(&self, i: usize) -> &T {
        &self.coeffs[i]
    }
}

impl<T, const N: usize> IndexMut<usize> for Sh<T, N> {
    #[inline(always)]
    fn index_mut(&mut self, i: usize) -> &mut T {
        &mut self.coeffs[i]
    }
}

macro_rules! elementwise {
    ($Op:ident, $op:ident, $OpAssign:ident, $op_assign:ident) => {
        impl<T: Real, const N: usize> $OpAssign for Sh<T, N> {
            #[inline]
            fn $op_assign(&mut self, rhs: Self) {
                for (a, b) in self.coeffs.iter_mut().zip(rhs.coeffs.iter()) {
                    a.$op_assign(*b);
                }
            }
        }
        impl<T: Real, const N: usize> $Op for Sh<T, N> {
            type Output = Self;
            #[inline]
            fn $op(mut self, rhs: Self) -> Self {
                self.$op_assign(rhs);
                self
            }
        }
    };
}
elementwise!(Add, add, AddAssign, add_assign);
elementwise!(Sub, sub, SubAssign, sub_assign);

impl<T: Real, const N: usize> MulAssign<T> for Sh<T, N> {
    #[inline]
    fn mul_assign(&mut self, s: T) {
        for a in self.coeffs.iter_mut() {
            *a *= s;
        }
    }
}

impl<T: Real, const N: usize> Mul<T> for Sh<T, N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, s: T) -> Self {
        self *= s;
        self
    }
}

impl<T: Real, const N: usize> Neg for Sh<T, N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

/// Iterator over the bands of an [`Sh`], yielding `(l, band)`.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Bands<'a, T> {
    rest: &'a [T],
    l: usize,
}

impl<'a, T> Iterator for Bands<'a, T> {
    type Item = (usize, &'a [T]);
    #[inline]
    fn next(&mut self) -> Option<Self::Item> {
        let w = 2 * self.l + 1;
        if self.rest.len() < w {
            return None;
        }
        let (band, rest) = self.rest.split_at(w);
        self.rest = rest;
        self.l += 1;
        Some((self.l - 1, band))
    }
}

/// Iterator over the bands of an [`Sh`], mutably, yielding `(l, band)`.
#[derive(Debug)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BandsMut<'a, T> {
    rest: &'a mut [T],
    l: usize,
}

impl<'a, T> Iterator for BandsMut<'a, T> {
    type Item = (usize, &'a mut [T]);
    #[inline]
    fn next(&mut self) -> Option<Self::Item> {
        let w = 2 * self.l + 1;
        if self.rest.len() < w {
            return None;
        }
        let rest = core::mem::take(&mut self.rest);
        let (band, rest) = rest.split_at_mut(w);
        self.rest = rest;
        self.l += 1;
        Some((self.l - 1, band))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_layout_and_bands() {
        assert_eq!(index(0, 0), 0);
        assert_eq!(index(1, -1), 1);
        assert_eq!(index(1, 1), 3);
        assert_eq!(index(2, -2), 4);
        assert_eq!(index(3, 3), 15);
        let mut a = Sh::<f64, 16>::zero();
        for i in 0..16 {
            a[i] = i as f64;
        }
        let bands: [(usize, usize, f64); 4] = [(0, 1, 0.0), (1, 3, 1.0), (2, 5, 4.0), (3, 7, 9.0)];
        let mut it = a.bands();
        for (l, w, first) in bands {
            let (bl, b) = it.next().unwrap();
            assert_eq!((bl, b.len(), b[0]), (l, w, first));
        }
        assert!(it.next().is_none());
        assert_eq!(a.get(3, -3), Some(9.0));
        assert_eq!(a.get(4, 0), None);
        assert_eq!(a.get(2, 3), None);
        assert!(a.band(4).is_none());
    }

    #[test]
    fn parseval_pieces_add_up() {
        let a = Sh::<f64, 16>::from_array(core::array::from_fn(|i| (i as f64 * 0.37).sin()));
        let total: f64 = (0..4).map(|l| a.band_energy(l)).sum();
        assert!((total - a.norm_squared()).abs() < 1e-14);
        assert!(
            (a.truncation_error_squared(1) - a.band_energy(2) - a.band_energy(3)).abs() < 1e-15
        );
        assert_eq!(a.truncation_error_squared(3), 0.0);
        let b: Sh<f64, 4> = a.resize();
        assert!(
            (a.norm_squared() - b.norm_squared() - a.truncation_error_squared(1)).abs() < 1e-14
        );
        let c: Sh<f64, 25> = a.resize();
        assert_eq!(c.norm_squared(), a.norm_squared());
    }
}
