//! Windowing (deringing): per-band weights `w_l` that taper high bands, `f_lm ← w_l f_lm`.
//!
//! Truncated SH of a sharp or HDR signal ring: Gibbs oscillations that go negative around a
//! bright light. A window trades sharpness for less ringing; [`smallest_nonnegative_window`]
//! finds the weakest window of a kind that makes a given function non-negative on a dense
//! point set (Sloan, "Deringing Spherical Harmonics", 2017, solves the same problem).
//!
//! | kind | `w_l` | parameter (stronger →) |
//! |---|---|---|
//! | Hanning | `(1 + cos(π l/W))/2` for `l < W`, else 0 | width `W > 0` (smaller) |
//! | Lanczos σ | `sin(π l/W)/(π l/W)` for `l < W`, else 0 (`w_0 = 1`) | width `W > 0` (smaller) |
//! | Gaussian | `exp(−λ l(l+1))` (the heat kernel, a Gaussian blur on the sphere) | `λ ≥ 0` (larger) |
//! | quadratic | `1/(1 + λ l²(l+1)²)` (minimises `‖g − f‖² + λ‖Δg‖²`) | `λ ≥ 0` (larger) |
//!
//! Every window has `w_0 = 1`, so it keeps the mean (`a_00`) and the total power of a light.

use crate::project::Fibonacci;
use crate::{DefaultMath, Error, Math, Real, Sh};

/// The window families.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum WindowKind {
    /// Hanning (raised cosine) of width `W`.
    Hanning,
    /// Lanczos σ-factors of width `W`.
    Lanczos,
    /// Gaussian `exp(−λ l(l+1))`.
    Gaussian,
    /// Quadratic (Laplacian-penalised) `1/(1 + λ l²(l+1)²)`.
    Quadratic,
}

/// A window: a kind and its parameter (width `W` for Hanning/Lanczos, `λ` otherwise).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Window<T> {
    kind: WindowKind,
    param: T,
}

impl<T: Real> Window<T> {
    /// A window of `kind` with its parameter (see the module table). `f64::INFINITY` as a
    /// width, or `λ = 0`, is the identity.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN (or an infinite `λ`); [`Error::OutOfDomain`] for a width
    /// `≤ 0` or `λ < 0`.
    pub fn new(kind: WindowKind, param: T) -> Result<Self, Error> {
        if param.is_nan() {
            return Err(Error::NonFinite);
        }
        match kind {
            WindowKind::Hanning | WindowKind::Lanczos if param <= T::ZERO => {
                Err(Error::OutOfDomain)
            }
            WindowKind::Gaussian | WindowKind::Quadratic if !param.is_finite() => {
                Err(Error::NonFinite)
            }
            WindowKind::Gaussian | WindowKind::Quadratic if param < T::ZERO => {
                Err(Error::OutOfDomain)
            }
            _ => Ok(Self { kind, param }),
        }
    }

    /// The kind.
    pub fn kind(&self) -> WindowKind {
        self.kind
    }

    /// The parameter (width or `λ`).
    pub fn param(&self) -> T {
        self.param
    }

    /// The weight `w_l` with backend `M`.
    pub fn weight_with<M: Math<T>>(&self, l: usize) -> T {
        let lt = T::from_usize(l);
        let ll1 = lt * (lt + T::ONE);
        match self.kind {
            WindowKind::Hanning | WindowKind::Lanczos => {
                if l == 0 {
                    return T::ONE;
                }
                if lt >= self.param {
                    return T::ZERO;
                }
                let x = T::PI * lt / self.param;
                if x == T::ZERO {
                    // Infinite width: the identity (and sin x / x → 1).
                    return T::ONE;
                }
                let (s, c) = M::sin_cos(x);
                if self.kind == WindowKind::Hanning {
                    (T::ONE + c) * T::HALF
                } else {
                    s / x
                }
            }
            WindowKind::Gaussian => M::exp(-self.param * ll1),
            WindowKind::Quadratic => T::ONE / (T::ONE + self.param * ll1 * ll1),
        }
    }

    /// Multiply every band of `f` by its weight, with backend `M`.
    pub fn apply_with<M: Math<T>, const N: usize>(&self, f: &mut Sh<T, N>) {
        for (l, band) in f.bands_mut() {
            let w = self.weight_with::<M>(l);
            for a in band {
                *a *= w;
            }
        }
    }

    /// [`Window::apply_with`] with [`DefaultMath`].
    pub fn apply<const N: usize>(&self, f: &mut Sh<T, N>)
    where
        DefaultMath: Math<T>,
    {
        self.apply_with::<DefaultMath, N>(f)
    }

    /// The window of `kind` at strength `t ∈ [0, ∞)`: `λ = t`, or width `W = 1/t`.
    fn at_strength(kind: WindowKind, t: T) -> Self {
        let param = match kind {
            WindowKind::Hanning | WindowKind::Lanczos => T::ONE / t,
            _ => t,
        };
        Self { kind, param }
    }
}

/// The minimum of `window·f` over `points` spherical-Fibonacci directions.
fn min_over<T: Real, M: Math<T>, const N: usize>(f: &Sh<T, N>, w: &Window<T>, points: usize) -> T {
    let mut g = *f;
    w.apply_with::<M, N>(&mut g);
    Fibonacci::<T, M>::new(points)
        .map(|(d, _)| g.eval(d))
        .fold(T::MAX, |a, b| a.min(b))
}

/// The weakest window of `kind` that makes `f` non-negative at `points` spherical-Fibonacci
/// directions (use a few times more points than coefficients; 4096 resolves `L ≤ 16`), with
/// backend `M`.
///
/// The identity is returned if `f` is already non-negative there. Otherwise the window
/// strength (`λ`, or `1/W`) is found by bisection to a relative `2⁻⁴⁰` between a failing and a
/// passing strength, and the passing end is returned, so the result always satisfies the
/// check. The strongest window keeps only `a_00`, so a solution exists iff `a_00 > 0`.
///
/// # Errors
/// [`Error::NonFinite`] for non-finite coefficients, [`Error::OutOfDomain`] for
/// `points == 0`, [`Error::NoSolution`] if `a_00 ≤ 0` and `f` is negative somewhere.
pub fn smallest_nonnegative_window_with<T: Real, M: Math<T>, const N: usize>(
    f: &Sh<T, N>,
    kind: WindowKind,
    points: usize,
) -> Result<Window<T>, Error> {
    if !f.is_finite() {
        return Err(Error::NonFinite);
    }
    if points == 0 {
        return Err(Error::OutOfDomain);
    }
    let identity = Window::at_strength(kind, T::ZERO);
    if min_over::<T, M, N>(f, &identity, points) >= T::ZERO {
        return Ok(identity);
    }
    if f[0] <= T::ZERO {
        return Err(Error::NoSolution);
    }
    let feasible = |t: T| min_over::<T, M, N>(f, &Window::at_strength(kind, t), points) >= T::ZERO;
    // Bracket: Hanning/Lanczos at strength 1 (W = 1) keep only band 0; Gaussian/quadratic
    // strengths grow by doubling until the check passes (it must: all bands but 0 → 0).
    let mut hi = T::ONE;
    let bounded = matches!(kind, WindowKind::Hanning | WindowKind::Lanczos);
    let mut tries = 0;
    while !bounded && !feasible(hi) {
        hi *= T::TWO;
        tries += 1;
        if tries > 200 {
            return Err(Error::NoSolution);
        }
    }
    let mut lo = T::ZERO;
    for _ in 0..64 {
        let mid = (lo + hi) * T::HALF;
        if feasible(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= hi * T::ONE.scale_pow2(-40).max(T::EPSILON) {
            break;
        }
    }
    Ok(Window::at_strength(kind, hi))
}

/// [`smallest_nonnegative_window_with`] with [`DefaultMath`].
///
/// # Errors
/// As [`smallest_nonnegative_window_with`].
pub fn smallest_nonnegative_window<T: Real, const N: usize>(
    f: &Sh<T, N>,
    kind: WindowKind,
    points: usize,
) -> Result<Window<T>, Error>
where
    DefaultMath: Math<T>,
{
    smallest_nonnegative_window_with::<T, DefaultMath, N>(f, kind, points)
}
