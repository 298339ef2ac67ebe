//! Deterministic sample sets: a seedable PRNG, uniform Monte-Carlo directions and the spherical
//! Fibonacci low-discrepancy set.

use core::marker::PhantomData;

use crate::{DefaultMath, Direction, Math, Real};

/// A small, fast, seedable pseudo-random generator: SplitMix64 (Steele, Lea & Flood 2014), the
/// generator Java's `SplittableRandom` and xoshiro's seeding use. Every seed, including 0, gives
/// a full-period (2⁶⁴) sequence that passes BigCrush. There is no hidden global state: the same
/// seed always gives the same samples, on every target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator starting from `seed`.
    #[inline]
    pub const fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform `f64` in `[0, 1)`: the top 53 bits times 2⁻⁵³ (exact).
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform number in `[0, 1)` rounded to `T` (for `f32` the result can round up to 1
    /// with probability 2⁻²⁵; callers that need `< 1` must not rely on it).
    #[inline]
    pub fn next_unit<T: Real>(&mut self) -> T {
        T::from_f64(self.next_f64())
    }
}

/// The direction with `z = cos θ` and azimuth `φ`. `1 − z² = (1 − z)(1 + z)`: the first factor is
/// exact for `z ≥ ½` (Sterbenz), so `sin θ` keeps full relative precision near the poles.
#[inline]
pub(crate) fn from_z_phi<T: Real, M: Math<T>>(z: T, phi: T) -> Direction<T> {
    let rho = M::sqrt(((T::ONE - z) * (T::ONE + z)).max(T::ZERO));
    from_polar::<T, M>(rho, z, phi)
}

/// The direction `(sin θ cos φ, sin θ sin φ, cos θ)` from `sin θ`, `cos θ` and `φ`,
/// renormalised so an approximate backend still gives a unit vector.
#[inline]
pub(crate) fn from_polar<T: Real, M: Math<T>>(sin_theta: T, cos_theta: T, phi: T) -> Direction<T> {
    let (s, c) = M::sin_cos(phi);
    // Never the zero vector: sin²θ + cos²θ = 1 up to rounding.
    Direction::new_with::<M>(sin_theta * c, sin_theta * s, cos_theta).unwrap_or(Direction::Z)
}

const TWO_PI: f64 = 2.0 * core::f64::consts::PI;
const FOUR_PI: f64 = 4.0 * core::f64::consts::PI;

/// `n` directions uniformly distributed on the sphere, each with weight `4π/n`: the plain
/// Monte-Carlo rule, error `O(n^{-1/2})` for any square-integrable function.
///
/// `z = 1 − 2u`, `φ = 2πv` with `u, v` from [`SplitMix64`] seeded with `seed` (Archimedes: `z`
/// uniform in `[−1, 1]` gives uniform area). Yields `(direction, weight)`.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct UniformSphere<T, M = DefaultMath> {
    rng: SplitMix64,
    remaining: usize,
    weight: T,
    _m: PhantomData<M>,
}

impl<T: Real, M: Math<T>> UniformSphere<T, M> {
    /// `n` samples from `seed`.
    pub fn new(n: usize, seed: u64) -> Self {
        Self {
            rng: SplitMix64::new(seed),
            remaining: n,
            weight: T::from_f64(FOUR_PI / n.max(1) as f64),
            _m: PhantomData,
        }
    }
}

impl<T: Real, M: Math<T>> Iterator for UniformSphere<T, M> {
    type Item = (Direction<T>, T);
    #[inline]
    fn next(&mut self) -> Option<Self::Item> {
        if self.remaining == 0 {
            return None;
        }
        self.remaining -= 1;
        let (u, v) = (self.rng.next_f64(), self.rng.next_f64());
        let d = from_z_phi::<T, M>(T::from_f64(1.0 - 2.0 * u), T::from_f64(TWO_PI * v));
        Some((d, self.weight))
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.remaining, Some(self.remaining))
    }
}

impl<T: Real, M: Math<T>> ExactSizeIterator for UniformSphere<T, M> {}

/// The spherical Fibonacci point set of `n` points, each with weight `4π/n`: `z_k = 1 −
/// (2k+1)/n`, `φ_k = 2π·frac(k/Φ)` (`Φ` the golden ratio), `k = 0..n`. Equal-area in `z` and
/// maximally spread in `φ`, it integrates smooth functions with error close to `O(n^{-1})`
/// against Monte-Carlo's `O(n^{-1/2})` (see the projection tests for the measured rates).
///
/// Deterministic; a set of exactly `2l+1` points is singular for some uses (field notes), so
/// for fitting prefer a few more points than coefficients.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Fibonacci<T, M = DefaultMath> {
    k: usize,
    n: usize,
    weight: T,
    _m: PhantomData<M>,
}

/// `1/Φ = (√5 − 1)/2`, correctly rounded.
const INV_GOLDEN: f64 = 0.618_033_988_749_894_9;

impl<T: Real, M: Math<T>> Fibonacci<T, M> {
    /// The set of `n` points.
    pub fn new(n: usize) -> Self {
        Self {
            k: 0,
            n,
            weight: T::from_f64(FOUR_PI / n.max(1) as f64),
            _m: PhantomData,
        }
    }
}

impl<T: Real, M: Math<T>> Iterator for Fibonacci<T, M> {
    type Item = (Direction<T>, T);
    #[inline]
    fn next(&mut self) -> Option<Self::Item> {
        if self.k >= self.n {
            return None;
        }
        let k = self.k as f64;
        self.k += 1;
        // frac(k/Φ) in f64 before rounding to T: for large k the product loses only the
        // integer part's bits, which the fraction does not need.
        let t = k * INV_GOLDEN;
        let frac = t - (t as u64) as f64;
        let z = 1.0 - (2.0 * k + 1.0) / self.n as f64;
        Some((
            from_z_phi::<T, M>(T::from_f64(z), T::from_f64(TWO_PI * frac)),
            self.weight,
        ))
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let r = self.n - self.k;
        (r, Some(r))
    }
}

impl<T: Real, M: Math<T>> ExactSizeIterator for Fibonacci<T, M> {}
