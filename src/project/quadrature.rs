//! The exact product quadrature: Gauss–Legendre in `z = cos θ` times uniform azimuths.

use core::marker::PhantomData;

use super::samples::from_z_phi;
use crate::{DefaultMath, Direction, Error, Math, Real};

/// The largest degree accepted by [`GaussLegendre::new`]: the Newton iteration below has been
/// checked to converge from its initial guesses well beyond this (`n = 4·64 + 1` nodes).
pub const MAX_QUADRATURE_DEGREE: usize = 4 * 64;

/// A product rule on the sphere, exact for every function of band ≤ `2·l` (so it projects a
/// band-`l` function onto bands `≤ l` exactly, up to rounding): `l + 1` Gauss–Legendre nodes
/// `z_k` in `z = cos θ` (exact for polynomials in `z` of degree ≤ `2l + 1`) times `2l + 1`
/// equally spaced azimuths `φ_j = 2πj/(2l+1)` (exact for `e^{ikφ}`, `|k| ≤ 2l`). Weight of point
/// `(k, j)`: `w_k · 2π/(2l+1)` with the Gauss weights `w_k = 2/((1 − z_k²) P'_{l+1}(z_k)²)`,
/// summing to `4π`.
///
/// The product of two real SH of bands `l₁, l₂` is a polynomial of degree `l₁ + l₂` in `z` times
/// `e^{ikφ}` with `|k| ≤ l₁ + l₂`, so the rule of degree `l` integrates `f·Y_lm` exactly when
/// `band(f) + band(Y) ≤ 2l`.
///
/// No table: each node is computed when its ring is reached, by Newton's iteration on
/// `P_{l+1}` (three-term recurrence, arithmetic only) from the guess
/// `cos(π(k + 3/4)/(l + 3/2))` (Tricomi), in `f64` whatever `T` (correctly rounded `f32`
/// rules); nodes are computed for one hemisphere and mirrored so the rule is exactly symmetric.
/// The azimuths and directions use the backend's `sin_cos` and `sqrt`: exactness to rounding
/// needs an accurate backend (`Libm`); with `Micromath` (`sin`/`cos` ≈ 2e-3) projected
/// coefficients are off by about 1e-3 (measured at `L = 8`). Cost `O(l²)` per ring, negligible
/// against the `(2l+1)·N` work of projecting it.
#[derive(Debug)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct GaussLegendre<T, M = DefaultMath> {
    l: usize,
    _m: PhantomData<(T, M)>,
}

// Manual impls: a derive would demand `M: Copy` of the backend marker type.
impl<T, M> Clone for GaussLegendre<T, M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T, M> Copy for GaussLegendre<T, M> {}

impl<T: Real, M: Math<T>> GaussLegendre<T, M> {
    /// The rule of degree `l` (exact projection of band-`l` functions onto bands `≤ l`).
    ///
    /// # Errors
    /// [`Error::OutOfDomain`] if `l > MAX_QUADRATURE_DEGREE`.
    pub fn new(l: usize) -> Result<Self, Error> {
        if l > MAX_QUADRATURE_DEGREE {
            return Err(Error::OutOfDomain);
        }
        Ok(Self { l, _m: PhantomData })
    }

    /// The degree `l`.
    #[inline]
    pub fn degree(&self) -> usize {
        self.l
    }

    /// The number of rings (Gauss nodes in `z`), `l + 1`.
    #[inline]
    pub fn rings(&self) -> usize {
        self.l + 1
    }

    /// The number of azimuths per ring, `2l + 1`.
    #[inline]
    pub fn azimuths(&self) -> usize {
        2 * self.l + 1
    }

    /// The number of points, `(l + 1)(2l + 1)`.
    #[inline]
    pub fn len(&self) -> usize {
        self.rings() * self.azimuths()
    }

    /// Never empty (the degree-0 rule has one point); provided for API symmetry with `len`.
    #[inline]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Gauss–Legendre node `k` (`0 ≤ k ≤ l`, descending `z`) and its weight on `[−1, 1]`
    /// (the weights sum to 2), or `None` if `k > l`.
    pub fn node(&self, k: usize) -> Option<(T, T)> {
        let n = self.l + 1;
        if k >= n {
            return None;
        }
        if 2 * k + 1 > n {
            let (z, w) = self.node(n - 1 - k)?;
            return Some((-z, w));
        }
        // The guess needs a cosine (backend M); the Newton refinement and the weight need
        // only arithmetic and run in f64, so f32 rules get correctly rounded nodes too.
        let guess = T::PI * (T::from_usize(k) + T::from_f64(0.75)) / (T::from_usize(n) + T::HALF);
        let mut z = if 2 * k + 1 == n {
            // The middle node of an odd rule is exactly 0.
            0.0
        } else {
            M::sin_cos(guess).1.to_f64()
        };
        if z != 0.0 {
            for _ in 0..64 {
                let (p, d) = legendre_with_derivative(n, z);
                let dz = p / d;
                z -= dz;
                if dz.abs() <= 2.0 * f64::EPSILON {
                    break;
                }
            }
        }
        let dp = legendre_with_derivative(n, z).1;
        Some((T::from_f64(z), T::from_f64(2.0 / ((1.0 - z * z) * dp * dp))))
    }

    /// Every point `(direction, weight)` of the rule, ring by ring.
    pub fn points(&self) -> GaussPoints<T, M> {
        GaussPoints {
            rule: *self,
            ring: 0,
            j: 0,
            z: T::ZERO,
            w: T::ZERO,
        }
    }
}

/// `(P_n(z), P'_n(z))` by the three-term recurrence and `P'_n = n(z P_n − P_{n−1})/(z² − 1)`
/// (`|z| < 1`).
#[inline]
fn legendre_with_derivative(n: usize, z: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, z);
    for j in 1..n {
        let jf = j as f64;
        let p2 = ((2.0 * jf + 1.0) * z * p1 - jf * p0) / (jf + 1.0);
        (p0, p1) = (p1, p2);
    }
    (p1, n as f64 * (z * p1 - p0) / (z * z - 1.0))
}

/// Iterator over the points of a [`GaussLegendre`] rule, yielding `(direction, weight)`.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct GaussPoints<T, M = DefaultMath> {
    rule: GaussLegendre<T, M>,
    ring: usize,
    j: usize,
    z: T,
    w: T,
}

impl<T: Real, M: Math<T>> Iterator for GaussPoints<T, M> {
    type Item = (Direction<T>, T);
    fn next(&mut self) -> Option<Self::Item> {
        let p = self.rule.azimuths();
        if self.j == 0 {
            let (z, w) = self.rule.node(self.ring)?;
            self.z = z;
            self.w = w * T::TWO * T::PI / T::from_usize(p);
        }
        let phi = T::TWO * T::PI * T::from_usize(self.j) / T::from_usize(p);
        let d = from_z_phi::<T, M>(self.z, phi);
        self.j += 1;
        if self.j == p {
            self.j = 0;
            self.ring += 1;
        }
        Some((d, self.w))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let r = self.rule.len() - (self.ring * self.rule.azimuths() + self.j).min(self.rule.len());
        (r, Some(r))
    }
}

impl<T: Real, M: Math<T>> ExactSizeIterator for GaussPoints<T, M> {}
