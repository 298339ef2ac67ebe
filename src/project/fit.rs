//! Weighted least-squares fit of SH coefficients to scattered samples.

use heapless::Vec;

use super::accumulator::Sample;
use crate::{Error, Real, Sh};

/// A bounded set of scattered samples (at most `CAP`, stored in a `heapless::Vec`, no heap) and
/// the weighted least-squares fit of `N = (L+1)²` coefficients per channel to them:
/// `minimise Σ_k w_k (Σ_i a_i Y_i(d_k) − v_k)² + λ Σ_i a_i²` for each channel.
///
/// Unlike a quadrature, the fit needs no particular point set: any samples that determine the
/// coefficients reproduce a band-`≤ L` function exactly (up to rounding), and for other data
/// give the best weighted L2 fit at the samples. The weight is the sample's reliability (or
/// the solid angle it stands for), `w ≥ 0`.
///
/// Solved through the normal equations `(YᵀWY + λI) a = YᵀW v` on a fixed `N × N` matrix (on
/// the stack: `N²` numbers, 26 KiB for `L = 8` in `f32`) with a square-root-free Cholesky
/// (`LDLᵀ`) factorisation, whose error grows like `κ(YᵀWY)·ε`. The factorisation rejects the
/// system ([`Error::Underdetermined`]) when a pivot falls below `√ε` times its diagonal entry, i.e.
/// when the samples leave some combination of coefficients (nearly) free and the answer would
/// lose more than about half its digits; fewer samples than coefficients are rejected at once.
/// A ridge `λ > 0` ([`solve_regularized`](Self::solve_regularized)) makes any sample set
/// solvable, at the price of shrinking the coefficients the samples do not pin down.
#[derive(Clone, Debug)]
pub struct LeastSquares<T, const N: usize, const C: usize, const CAP: usize> {
    samples: Vec<Sample<T, C>, CAP>,
}

// heapless's `Vec` has no defmt 1 impl: log the samples as a slice.
#[cfg(feature = "defmt")]
impl<T: Real + defmt::Format, const N: usize, const C: usize, const CAP: usize> defmt::Format
    for LeastSquares<T, N, C, CAP>
{
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(f, "LeastSquares {{ samples: {} }}", self.samples.as_slice())
    }
}

impl<T: Real, const N: usize, const C: usize, const CAP: usize> Default
    for LeastSquares<T, N, C, CAP>
{
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const N: usize, const C: usize, const CAP: usize> LeastSquares<T, N, C, CAP> {
    /// No samples.
    pub const fn new() -> Self {
        let _ = Sh::<T, N>::L;
        Self {
            samples: Vec::new(),
        }
    }

    /// The samples added so far.
    #[inline]
    pub fn samples(&self) -> &[Sample<T, C>] {
        &self.samples
    }

    /// Remove every sample.
    #[inline]
    pub fn clear(&mut self) {
        self.samples.clear();
    }

    /// Add one sample.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite value or weight, [`Error::OutOfDomain`] for a
    /// negative weight, [`Error::CapacityExceeded`] when `CAP` samples are already stored;
    /// nothing is added then.
    pub fn push(&mut self, sample: Sample<T, C>) -> Result<(), Error> {
        sample.validate()?;
        self.samples
            .push(sample)
            .map_err(|_| Error::CapacityExceeded)
    }

    /// Add all of `samples` or none.
    ///
    /// # Errors
    /// As [`push`](Self::push); everything is checked (values and the remaining capacity)
    /// before anything is added.
    pub fn push_slice(&mut self, samples: &[Sample<T, C>]) -> Result<(), Error> {
        samples.iter().try_for_each(Sample::validate)?;
        self.samples
            .extend_from_slice(samples)
            .map_err(|_| Error::CapacityExceeded)
    }

    /// The least-squares coefficients, one [`Sh`] per channel (no regularisation).
    ///
    /// # Errors
    /// [`Error::Underdetermined`] if the samples do not determine the coefficients (see the
    /// type's docs).
    pub fn solve(&self) -> Result<[Sh<T, N>; C], Error> {
        if self.samples.len() < N {
            return Err(Error::Underdetermined);
        }
        self.solve_regularized(T::ZERO)
    }

    /// The ridge-regularised coefficients, minimising `Σ w (f − v)² + λ‖a‖²`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfDomain`] for a non-finite or negative `λ`;
    /// [`Error::Underdetermined`] if even the regularised system is singular to working
    /// precision.
    pub fn solve_regularized(&self, lambda: T) -> Result<[Sh<T, N>; C], Error> {
        if !lambda.is_finite() {
            return Err(Error::NonFinite);
        }
        if lambda < T::ZERO {
            return Err(Error::OutOfDomain);
        }
        let mut a = [[T::ZERO; N]; N];
        let mut rhs = [Sh::<T, N>::zero(); C];
        for s in self.samples.iter() {
            let y = Sh::<T, N>::basis(s.dir);
            for i in 0..N {
                let wy = s.weight * y[i];
                for (j, aij) in a[i].iter_mut().enumerate().take(i + 1) {
                    *aij += wy * y[j];
                }
                for (r, &v) in rhs.iter_mut().zip(s.value.iter()) {
                    r[i] += wy * v;
                }
            }
        }
        for (i, row) in a.iter_mut().enumerate() {
            row[i] += lambda;
        }
        ldlt_in_place(&mut a)?;
        for r in rhs.iter_mut() {
            ldlt_solve(&a, &mut r.coeffs);
        }
        // The pivot test is relative; at subnormal scale the pivots themselves lose their
        // precision and the solve can overflow. Such data determines nothing reliably.
        if rhs.iter().all(|r| r.is_finite()) {
            Ok(rhs)
        } else {
            Err(Error::Underdetermined)
        }
    }

    /// The weighted root-mean-square residual `√(Σ w (f(d) − v)² / Σ w)` per channel of a fit
    /// (zero for no samples or zero total weight); `sqrt` through backend `M`.
    pub fn residual_rms<M: crate::Math<T>>(&self, fit: &[Sh<T, N>; C]) -> [T; C] {
        let mut sum = [T::ZERO; C];
        let mut wsum = T::ZERO;
        for s in self.samples.iter() {
            let y = Sh::<T, N>::basis(s.dir);
            wsum += s.weight;
            for ((acc, f), &v) in sum.iter_mut().zip(fit.iter()).zip(s.value.iter()) {
                let r = y.dot(f) - v;
                *acc += s.weight * r * r;
            }
        }
        if wsum > T::ZERO {
            for acc in sum.iter_mut() {
                *acc = M::sqrt(*acc / wsum);
            }
        }
        sum
    }
}

/// Overwrite the lower triangle of the symmetric `a` with its `LDLᵀ` factorisation (unit lower
/// `L` below the diagonal, `1/D_jj` on it): Cholesky without square roots, so no math backend
/// is needed. Rejects a pivot `D_jj ≤ √ε·a_jj` (or a non-finite one).
fn ldlt_in_place<T: Real, const N: usize>(a: &mut [[T; N]; N]) -> Result<(), Error> {
    let rel = T::ONE.scale_pow2(-((T::MANTISSA_DIGITS as i32 - 1) / 2));
    let mut dk = [T::ZERO; N];
    for j in 0..N {
        let diag = a[j][j];
        let mut d = diag;
        for k in 0..j {
            d -= a[j][k] * a[j][k] * dk[k];
        }
        if !(d > rel * diag && d.is_finite()) {
            return Err(Error::Underdetermined);
        }
        dk[j] = d;
        let inv = T::ONE / d;
        a[j][j] = inv;
        for i in j + 1..N {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k] * dk[k];
            }
            a[i][j] = s * inv;
        }
    }
    Ok(())
}

/// Solve `LDLᵀx = b` in place with the factorisation from [`ldlt_in_place`].
fn ldlt_solve<T: Real, const N: usize>(f: &[[T; N]; N], b: &mut [T; N]) {
    for i in 0..N {
        let mut s = b[i];
        for k in 0..i {
            s -= f[i][k] * b[k];
        }
        b[i] = s;
    }
    for (i, bi) in b.iter_mut().enumerate() {
        *bi *= f[i][i];
    }
    for i in (0..N).rev() {
        let mut s = b[i];
        for k in i + 1..N {
            s -= f[k][i] * b[k];
        }
        b[i] = s;
    }
}
