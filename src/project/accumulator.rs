//! The streaming projection accumulator.

use crate::{Direction, Error, Real, Sh};

/// How an [`Accumulator`] adds up its terms: the speed/accuracy switch.
///
/// Projection sums one term `w·v·Y_lm(d)` per sample and coefficient. With plain summation the
/// rounding error of the running sum grows with the number of samples: in `f32`, 10⁷ samples of
/// a constant come out 14 % low on `a_00` (measured; the sum stagnates once each term is below
/// half an ulp of it). Compensated summation carries the lost low-order part of every addition
/// in a second accumulator, folded block-wise into a compensated total, and keeps the error at
/// a few ulp independent of the sample count (1.4e-7 relative on the same test), for about
/// twice the cost per term (one more add, one compare and two subtractions).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Summation {
    /// Plain recursive summation: fastest, error grows like `n·ε` in the worst case.
    Plain,
    /// Neumaier (improved Kahan–Babuška) compensated summation: error `≈ 2ε·Σ|terms|`
    /// independent of `n`. The default.
    #[default]
    Compensated,
}

/// Where an [`Accumulator`] takes its [`Summation`] from: a runtime value ([`Summation`]
/// itself, the default) or a zero-sized type that fixes the mode at compile time
/// ([`PlainSum`], [`CompensatedSum`]), so the other mode's code is never linked — what a
/// firmware with a flash budget wants (`Accumulator::<f32, 9, 1, PlainSum>::new(PlainSum)`;
/// about 60 bytes less code on a Cortex-M4F at `L = 2`, and the compensated mode's extra state
/// is still carried but never touched).
pub trait SumMode: Copy + core::fmt::Debug + PartialEq {
    /// The mode in effect.
    fn summation(self) -> Summation;
}

impl SumMode for Summation {
    #[inline(always)]
    fn summation(self) -> Summation {
        self
    }
}

/// [`Summation::Plain`], fixed at compile time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PlainSum;

impl SumMode for PlainSum {
    #[inline(always)]
    fn summation(self) -> Summation {
        Summation::Plain
    }
}

/// [`Summation::Compensated`], fixed at compile time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct CompensatedSum;

impl SumMode for CompensatedSum {
    #[inline(always)]
    fn summation(self) -> Summation {
        Summation::Compensated
    }
}

/// One weighted sample of a `C`-channel function: `value = f(dir)` with quadrature weight
/// `weight` (the solid angle the sample stands for, in steradians).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Sample<T, const C: usize> {
    /// Where the function was sampled.
    pub dir: Direction<T>,
    /// The function's value in each channel (e.g. `[r, g, b]`, or `[v]` for a scalar).
    pub value: [T; C],
    /// The quadrature weight `w ≥ 0`.
    pub weight: T,
}

impl<T: Real, const C: usize> Sample<T, C> {
    /// The checks every checked entry point applies: finite values, finite non-negative weight.
    #[inline]
    pub(crate) fn validate(&self) -> Result<(), Error> {
        validate(&self.value, self.weight)
    }
}

#[inline]
pub(crate) fn validate<T: Real, const C: usize>(value: &[T; C], weight: T) -> Result<(), Error> {
    if !crate::real::all_finite(value.iter().copied().chain([weight])) {
        return Err(Error::NonFinite);
    }
    if weight < T::ZERO {
        return Err(Error::OutOfDomain);
    }
    Ok(())
}

/// Streaming projection of a `C`-channel function onto real SH of `N = (L+1)²` coefficients:
/// `a_lm[c] ≈ Σ_k w_k · v_k[c] · Y_lm(d_k)`, the quadrature form of `∫ f_c(ω) Y_lm(ω) dω`.
///
/// **Channels.** A sample carries `[T; C]` (a scalar is `C = 1`, RGB is `C = 3`) and the result
/// is one coefficient vector per channel, `[Sh<T, N>; C]`: the basis is evaluated once per sample
/// and shared by all channels, and every channel stays an ordinary [`Sh`] for evaluation,
/// rotation and convolution.
///
/// Samples are added one at a time ([`add`](Self::add)) or in slices
/// ([`add_slice`](Self::add_slice)); [`finish`](Self::finish) can be called at any time and does
/// not consume the accumulator. Nothing allocates; the state is `4·C·N + 4` numbers.
///
/// The checked entry points reject a non-finite value or weight ([`Error::NonFinite`]) and a
/// negative weight ([`Error::OutOfDomain`]) before touching the sums, so an error leaves the
/// accumulator exactly as it was (a slice is validated as a whole first).
#[derive(Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Accumulator<T, const N: usize, const C: usize = 1, S = Summation> {
    // Compensated mode sums each block of `BLOCK` samples in (sum, comp) and folds the block
    // into (total, total_comp): a single Neumaier level is not enough in f32, because with
    // 10⁷ same-signed terms its own compensation grows large and loses the tiny corrections
    // added to it (measured 3e-3 relative on a constant).
    sum: [Sh<T, N>; C],
    comp: [Sh<T, N>; C],
    total: [Sh<T, N>; C],
    total_comp: [Sh<T, N>; C],
    weight: [T; 4],
    // Σ_k w_k · max(1, max_c |v_k[c]|) over the samples added through the checked entry
    // points: it bounds the weight sum and, times max |Y_lm|, every partial sum, so they refuse
    // a sample that could make any of them overflow.
    magnitude: T,
    in_block: usize,
    count: usize,
    summation: S,
}

/// A bound on `|Y_lm|` for every supported band (`√((2l+1)/4π) ≤ 3.21` for `l ≤ 64`), with
/// room for a sum and its compensation term: `magnitude · HEADROOM` finite means no
/// accumulated value can overflow.
const HEADROOM: f64 = 8.0;

/// The running magnitude after one more validated sample, or `OutOfDomain` if it would leave
/// no headroom below overflow.
#[inline(always)]
fn headroom<T: Real, const C: usize>(magnitude: T, value: &[T; C], weight: T) -> Result<T, Error> {
    let m = magnitude + weight * value.iter().fold(T::ONE, |a, v| a.max(v.abs()));
    if (m * T::from_f64(HEADROOM)).is_finite() {
        Ok(m)
    } else {
        Err(Error::OutOfDomain)
    }
}

/// Samples per block of the compensated mode: small enough that a block's compensation stays
/// a few ulp of the block sum, large enough that folding (two Neumaier steps per coefficient)
/// costs < 1 %.
const BLOCK: usize = 256;

/// Neumaier's step: add `x` to `s`, carrying the rounding error into `c`.
///
/// The error `e = (s + x) − fl(s + x)` is computed by Knuth's branch-free TwoSum (six
/// additions, exact for any two finite operands whose sum does not overflow) instead of
/// Neumaier's `|s| ≥ |x|` test and Fast2Sum: the same `e` bit for bit — both are the exact,
/// representable rounding error — without a comparison and a branch per coefficient, which cost
/// most of a sample on a Cortex-M4F and keep the x86 loop from vectorising.
#[inline(always)]
fn neumaier<T: Real>(s: &mut T, c: &mut T, x: T) {
    let t = *s + x;
    let xp = t - *s;
    let sp = t - xp;
    *c += (*s - sp) + (x - xp);
    *s = t;
}

impl<T: Real, const N: usize, const C: usize, S: SumMode> Accumulator<T, N, C, S> {
    /// An empty accumulator using `summation`: a [`Summation`] chosen at run time, or
    /// [`PlainSum`] / [`CompensatedSum`] to fix it at compile time (see [`SumMode`]).
    #[inline]
    pub fn new(summation: S) -> Self {
        let _ = Sh::<T, N>::L;
        Self {
            sum: [Sh::zero(); C],
            comp: [Sh::zero(); C],
            total: [Sh::zero(); C],
            total_comp: [Sh::zero(); C],
            weight: [T::ZERO; 4],
            magnitude: T::ZERO,
            in_block: 0,
            count: 0,
            summation,
        }
    }

    /// The summation mode chosen at construction.
    #[inline]
    pub fn summation(&self) -> Summation {
        self.summation.summation()
    }

    /// Add one sample `(d, value, weight)`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite value or weight, [`Error::OutOfDomain`] for a
    /// negative weight, or for a sample so large that a coefficient sum could overflow (finite
    /// input near `T::MAX`); the accumulator is then unchanged.
    #[inline]
    pub fn add(&mut self, d: Direction<T>, value: [T; C], weight: T) -> Result<(), Error> {
        validate(&value, weight)?;
        self.magnitude = headroom(self.magnitude, &value, weight)?;
        self.add_unchecked(d, value, weight);
        Ok(())
    }

    /// Add every sample of `samples`, or none of them.
    ///
    /// # Errors
    /// As [`add`](Self::add), for the first bad sample; all samples are checked before any is
    /// added, so on error the accumulator is unchanged.
    pub fn add_slice(&mut self, samples: &[Sample<T, C>]) -> Result<(), Error> {
        samples.iter().try_for_each(Sample::validate)?;
        self.magnitude = samples
            .iter()
            .try_fold(self.magnitude, |m, s| headroom(m, &s.value, s.weight))?;
        for s in samples {
            self.add_unchecked(s.dir, s.value, s.weight);
        }
        Ok(())
    }

    /// Add one sample without checking it: the fast path for trusted data. A NaN or infinite
    /// value or weight makes the affected sums NaN or infinite (IEEE propagation); nothing
    /// panics. Unchecked samples are not counted in the overflow headroom of the checked entry
    /// points.
    #[inline]
    pub fn add_unchecked(&mut self, d: Direction<T>, value: [T; C], weight: T) {
        let y = Sh::<T, N>::basis(d);
        self.add_basis_unchecked(&y, value, weight);
    }

    /// Add a sample whose basis `y = Sh::basis(d)` the caller already has (for example to
    /// project several functions at the same directions). Unchecked, as
    /// [`add_unchecked`](Self::add_unchecked).
    #[inline]
    pub fn add_basis_unchecked(&mut self, y: &Sh<T, N>, value: [T; C], weight: T) {
        self.count += 1;
        match self.summation.summation() {
            Summation::Plain => {
                self.weight[0] += weight;
                for (s, &v) in self.sum.iter_mut().zip(value.iter()) {
                    let wv = weight * v;
                    for (a, &yi) in s.coeffs.iter_mut().zip(y.coeffs.iter()) {
                        *a += wv * yi;
                    }
                }
            }
            Summation::Compensated => {
                let [w, wc, ..] = &mut self.weight;
                neumaier(w, wc, weight);
                for ((s, c), &v) in self
                    .sum
                    .iter_mut()
                    .zip(self.comp.iter_mut())
                    .zip(value.iter())
                {
                    let wv = weight * v;
                    for ((a, e), &yi) in s
                        .coeffs
                        .iter_mut()
                        .zip(c.coeffs.iter_mut())
                        .zip(y.coeffs.iter())
                    {
                        neumaier(a, e, wv * yi);
                    }
                }
                self.in_block += 1;
                if self.in_block == BLOCK {
                    self.fold_block();
                }
            }
        }
    }

    /// Move the block sums into the totals (compensated mode). The block sum goes in by a
    /// Neumaier step; its compensation, a few ulp of the block sum, is added to the total's
    /// compensation directly: that addition's rounding is `ε²`-small against the total
    /// (measured: the same error on the 10⁸-sample test as a second Neumaier step).
    fn fold_block(&mut self) {
        self.in_block = 0;
        let [w, wc, tw, twc] = &mut self.weight;
        neumaier(tw, twc, *w);
        *twc += *wc;
        (*w, *wc) = (T::ZERO, T::ZERO);
        for c in 0..C {
            for i in 0..N {
                let (t, tc) = (&mut self.total[c][i], &mut self.total_comp[c][i]);
                neumaier(t, tc, self.sum[c][i]);
                *tc += self.comp[c][i];
            }
        }
        self.sum = [Sh::zero(); C];
        self.comp = [Sh::zero(); C];
    }

    /// Merge another accumulator's sums into this one (for splitting work across cores or
    /// tiles), keeping both compensations.
    pub fn merge(&mut self, other: &Self) {
        let mut o = *other;
        o.fold_block();
        self.fold_block();
        self.count += o.count;
        self.magnitude += o.magnitude;
        let [.., tw, twc] = &mut self.weight;
        neumaier(tw, twc, o.weight[2] + o.weight[0]);
        neumaier(tw, twc, o.weight[3] + o.weight[1]);
        for c in 0..C {
            for i in 0..N {
                let (t, tc) = (&mut self.total[c][i], &mut self.total_comp[c][i]);
                neumaier(t, tc, o.total[c][i] + o.sum[c][i]);
                neumaier(t, tc, o.total_comp[c][i]);
            }
        }
    }

    /// The number of samples added.
    #[inline]
    pub fn count(&self) -> usize {
        self.count
    }

    /// `Σ w_k`: `4π` for a full-sphere quadrature rule.
    #[inline]
    pub fn weight_sum(&self) -> T {
        let [w, wc, tw, twc] = self.weight;
        tw + (twc + (w + wc))
    }

    /// The coefficients `a_lm[c] = Σ_k w_k v_k[c] Y_lm(d_k)`, one [`Sh`] per channel.
    #[inline]
    pub fn finish(&self) -> [Sh<T, N>; C] {
        let mut out = self.total;
        for (c, o) in out.iter_mut().enumerate() {
            for (i, a) in o.coeffs.iter_mut().enumerate() {
                *a += self.total_comp[c][i] + (self.sum[c][i] + self.comp[c][i]);
            }
        }
        out
    }

    /// The coefficients with the weights rescaled to sum to `4π`: `a_lm · 4π / Σ w_k`. This is
    /// what DirectXMath and Filament do after summing approximate texel solid angles; with exact
    /// weights it changes nothing but rounding, and it turns relative weights (importance
    /// samples of a uniform density, unnormalised pixel weights) into a projection.
    ///
    /// # Errors
    /// [`Error::OutOfDomain`] if the weights sum to zero (nothing was added) or the rescaled
    /// coefficients would not be finite (a subnormal `Σ w` against large sums).
    pub fn finish_normalized(&self) -> Result<[Sh<T, N>; C], Error> {
        let w = self.weight_sum();
        if w <= T::ZERO {
            return Err(Error::OutOfDomain);
        }
        // Divide first: 4π/Σw overflows for a subnormal Σw even when every a/Σw is moderate.
        let four_pi = T::from_f64(4.0 * core::f64::consts::PI);
        let mut out = self.finish();
        for o in out.iter_mut() {
            for a in o.coeffs.iter_mut() {
                *a = (*a / w) * four_pi;
                if !a.is_finite() {
                    return Err(Error::OutOfDomain);
                }
            }
        }
        Ok(out)
    }
}

impl<T: Real, const N: usize, const C: usize, S: SumMode> core::fmt::Debug
    for Accumulator<T, N, C, S>
{
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Accumulator")
            .field("coeffs", &self.finish())
            .field("weight_sum", &self.weight_sum())
            .field("count", &self.count)
            .field("summation", &self.summation())
            .finish()
    }
}

impl<T: Real, const N: usize, const C: usize, S: SumMode + Default> Default
    for Accumulator<T, N, C, S>
{
    fn default() -> Self {
        Self::new(S::default())
    }
}

#[cfg(test)]
mod tests {
    use super::neumaier;

    /// The branch-free step carries exactly the error Neumaier's branchy Fast2Sum form carries,
    /// over operands spread across 120 binary orders of magnitude, both signs, and exact ties.
    #[test]
    fn twosum_step_equals_neumaier_fast2sum() {
        fn fast2sum(s: f32, x: f32) -> f32 {
            let t = s + x;
            if s.abs() >= x.abs() {
                (s - t) + x
            } else {
                (x - t) + s
            }
        }
        // xorshift: a fixed stream of bit patterns turned into finite floats of any exponent
        let mut state = 0x9e37_79b9_u32;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            let mant = state & 0x007f_ffff;
            let exp = 67 + (state >> 24) % 120; // 2^-60 .. 2^60
            let sign = (state >> 23 & 1) << 31;
            f32::from_bits(sign | exp << 23 | mant)
        };
        for _ in 0..200_000 {
            let (s, x) = (next(), next());
            for (s, x) in [(s, x), (s, -s), (s, s), (s, x * 1e-7), (x * 1e-7, s)] {
                let (mut a, mut c) = (s, 0.0f32);
                neumaier(&mut a, &mut c, x);
                assert_eq!(a, s + x);
                assert_eq!(c.to_bits(), fast2sum(s, x).to_bits(), "{s:e} + {x:e}");
            }
        }
    }
}
