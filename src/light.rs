//! Analytic lights and lobes, projected in closed form, and [`LightSet`], a fixed-capacity
//! scene of them.
//!
//! Every light here is zonal about an axis `a`, so its coefficients are
//! `L_lm[c] = λ_l·(I[c] + (−1)^l J[c])·Y_lm(a)` with the Funk–Hecke eigenvalues `λ_l` of its
//! shape ([`crate::zonal`]), its intensity `I` and an antipodal part `J` (used by the
//! hemisphere light: `Y_lm(−a) = (−1)^l Y_lm(a)`). Eigenvalues are computed with arithmetic
//! recurrences in `f64` when the light is projected; the backend `M` is used only by the
//! constructors (`cos α`, a square root).
//!
//! **Units.** A light is a radiance distribution `L(ω)` over incoming directions. Point-like
//! lights are given by their *intensity* `∫ L dω` (the irradiance they deliver to a surface
//! facing them), so a cone of any size with intensity `I` delivers `I` at normal incidence as
//! `α → 0`. DirectXMath's `XMSHEvalDirectionalLight` scales by π instead (unit "exit radiance
//! of a white diffuse surface"): multiply our intensities by π to match it, and flip the signs
//! of odd-`|m|` coefficients for its Condon–Shortley basis ([`Sh::to_condon_shortley`]).

use heapless::Vec;

use crate::zonal::{check_nonneg, cos_half_angle, eigenvalues, Profile};
use crate::{DefaultMath, Direction, Error, Math, Real, Sh};

/// An analytic light or lobe with `C` channels (e.g. `[r, g, b]`). Build it with the checked
/// constructors; project it with [`Light::project`] or [`Light::add_to`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Light<T, const C: usize> {
    axis: Direction<T>,
    profile: Profile,
    intensity: [T; C],
    antipodal: [T; C],
}

fn check_channels<T: Real, const C: usize>(v: &[T; C]) -> Result<(), Error> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite)
    }
}

impl<T: Real, const C: usize> Light<T, C> {
    fn new(
        axis: Direction<T>,
        profile: Profile,
        intensity: [T; C],
        antipodal: [T; C],
    ) -> Result<Self, Error> {
        check_channels(&intensity)?;
        check_channels(&antipodal)?;
        Ok(Self {
            axis,
            profile,
            intensity,
            antipodal,
        })
    }

    /// A directional (delta) light from `dir`: `L(ω) = I·δ(ω, dir)`, so `L_lm = I·Y_lm(dir)`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite intensity.
    pub fn directional(dir: Direction<T>, intensity: [T; C]) -> Result<Self, Error> {
        Self::new(dir, Profile::Delta, intensity, [T::ZERO; C])
    }

    /// A cone (disk) light of half-angle `α ∈ [0, π]` about `dir` with total intensity `I`,
    /// i.e. constant radiance `I/(2π(1 − cos α))` inside the cone and 0 outside. `α = 0` is
    /// exactly [`Light::directional`], `α = π` the constant `I/4π`; every size in between is
    /// exact (no small-radius switch, unlike DirectXMath's at 1e-4). For a given radiance `R`
    /// use [`Light::cone_radiance_with`].
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfDomain`] for a non-finite or out-of-range `α` or a
    /// non-finite intensity.
    pub fn cone_with<M: Math<T>>(
        dir: Direction<T>,
        alpha: T,
        intensity: [T; C],
    ) -> Result<Self, Error> {
        let x = cos_half_angle::<T, M>(alpha)?;
        Self::new(dir, Profile::Cone { cos_alpha: x }, intensity, [T::ZERO; C])
    }

    /// [`Light::cone_with`] with [`DefaultMath`].
    ///
    /// # Errors
    /// As [`Light::cone_with`].
    pub fn cone(dir: Direction<T>, alpha: T, intensity: [T; C]) -> Result<Self, Error>
    where
        DefaultMath: Math<T>,
    {
        Self::cone_with::<DefaultMath>(dir, alpha, intensity)
    }

    /// A cone light of constant radiance `R` inside half-angle `α`: intensity
    /// `R·2π(1 − cos α) = R·4π sin²(α/2)` (the second form keeps full precision for small `α`).
    ///
    /// # Errors
    /// As [`Light::cone_with`].
    pub fn cone_radiance_with<M: Math<T>>(
        dir: Direction<T>,
        alpha: T,
        radiance: [T; C],
    ) -> Result<Self, Error> {
        let light = Self::cone_with::<M>(dir, alpha, radiance)?;
        let s = M::sin_cos(alpha * T::HALF).0;
        let solid = T::from_f64(4.0 * core::f64::consts::PI) * s * s;
        Ok(Self {
            intensity: radiance.map(|r| r * solid),
            ..light
        })
    }

    /// A sphere of constant radiance `R` (per channel), centre `center`, radius `r ≥ 0`, seen
    /// from the origin. Outside it this is exactly a cone light of half-angle
    /// `α = asin(r/|c|)` and intensity `R·2π(1 − cos α)`, computed as
    /// `R·2π (r/|c|)²/(1 + cos α)` with `cos α = √((1 − r/|c|)(1 + r/|c|))` so tiny or distant
    /// spheres keep full precision (they tend to a directional light of intensity
    /// `R·π r²/|c|²`). When the origin is inside or on the sphere (`|c| ≤ r`) it sees radiance
    /// `R` from every direction, and the light is the constant `R` — the exact answer, where
    /// DirectXMath clamps to a hemisphere. `r = 0` is no light.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for non-finite input, [`Error::OutOfDomain`] for `r < 0`.
    pub fn sphere_with<M: Math<T>>(
        center: [T; 3],
        radius: T,
        radiance: [T; C],
    ) -> Result<Self, Error> {
        if !center.iter().all(|c| c.is_finite()) {
            return Err(Error::NonFinite);
        }
        let r = check_nonneg(radius)?;
        check_channels(&radiance)?;
        // |c| = c·(c/|c|): no squares, so no overflow for distant spheres.
        let seen = Direction::new_with::<M>(center[0], center[1], center[2])
            .ok()
            .map(|dir| {
                let c = Direction::new_unchecked(center[0], center[1], center[2]);
                (dir, dir.dot(c).to_f64())
            });
        match seen {
            Some((dir, d)) if r < d => {
                let sin_a = r / d;
                // cos α = √((1 − sin α)(1 + sin α)), full relative precision for small α.
                let cos_a = M::sqrt(T::from_f64((1.0 - sin_a) * (1.0 + sin_a))).to_f64();
                let solid = 2.0 * core::f64::consts::PI * sin_a * sin_a / (1.0 + cos_a);
                let s = T::from_f64(solid);
                Self::new(
                    dir,
                    Profile::Cone { cos_alpha: cos_a },
                    radiance.map(|v| v * s),
                    [T::ZERO; C],
                )
            }
            _ if r == 0.0 => Self::ambient([T::ZERO; C]),
            _ => Self::ambient(radiance),
        }
    }

    /// [`Light::sphere_with`] with [`DefaultMath`].
    ///
    /// # Errors
    /// As [`Light::sphere_with`].
    pub fn sphere(center: [T; 3], radius: T, radiance: [T; C]) -> Result<Self, Error>
    where
        DefaultMath: Math<T>,
    {
        Self::sphere_with::<DefaultMath>(center, radius, radiance)
    }

    /// A hemisphere (sky/ground) light: radiance `sky` from directions with `ω·up > 0`,
    /// `ground` from those with `ω·up < 0`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for non-finite radiances.
    pub fn hemisphere(up: Direction<T>, sky: [T; C], ground: [T; C]) -> Result<Self, Error> {
        // Each half is a cone of half-angle π/2 (intensity 2πR); the ground one about −up.
        let two_pi = T::TWO * T::PI;
        Self::new(
            up,
            Profile::Cone { cos_alpha: 0.0 },
            sky.map(|r| r * two_pi),
            ground.map(|r| r * two_pi),
        )
    }

    /// Constant (ambient) radiance `R` from every direction: `L_00 = √(4π)·R`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite radiance.
    pub fn ambient(radiance: [T; C]) -> Result<Self, Error> {
        // Profile::Constant is the function 1 (λ_0 = 4π), so the radiance is the intensity.
        Self::new(Direction::Z, Profile::Constant, radiance, [T::ZERO; C])
    }

    /// The normalised Phong lobe about `dir`: `L(ω) = I·(s+1)/(2π)·max(ω·dir, 0)^s`, `s ≥ 0`
    /// (integral `I` for every `s`; `s → ∞` tends to the directional light).
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfDomain`] unless `s` is finite and `≥ 0` and the
    /// intensity finite.
    pub fn phong(dir: Direction<T>, exponent: T, intensity: [T; C]) -> Result<Self, Error> {
        let s = check_nonneg(exponent)?;
        Self::new(dir, Profile::Phong { exponent: s }, intensity, [T::ZERO; C])
    }

    /// The clamped-cosine lobe `L(ω) = k·max(ω·dir, 0)` (the Phong lobe of exponent 1 with
    /// intensity `π k`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite `k`.
    pub fn clamped_cosine(dir: Direction<T>, k: [T; C]) -> Result<Self, Error> {
        Self::phong(dir, T::ONE, k.map(|v| v * T::PI))
    }

    /// Add this light's coefficients to `out`, band by band:
    /// `out[c]_lm += λ_l (I[c] + (−1)^l J[c]) Y_lm(axis)`.
    pub fn add_to<const N: usize>(&self, out: &mut [Sh<T, N>; C]) {
        let lambda = eigenvalues(self.profile);
        let y = Sh::<T, N>::basis(self.axis);
        for (c, o) in out.iter_mut().enumerate() {
            for ((l, band), (_, yb)) in o.bands_mut().zip(y.bands()) {
                let j = if l % 2 == 0 {
                    self.antipodal[c]
                } else {
                    -self.antipodal[c]
                };
                let k = T::from_f64(lambda[l]) * (self.intensity[c] + j);
                for (a, &yv) in band.iter_mut().zip(yb.iter()) {
                    *a += k * yv;
                }
            }
        }
    }

    /// This light's coefficients, one [`Sh`] per channel.
    pub fn project<const N: usize>(&self) -> [Sh<T, N>; C] {
        let mut out = [Sh::zero(); C];
        self.add_to(&mut out);
        out
    }
}

/// Up to `K` lights (`heapless` storage, no heap) projected together: the small scene a
/// probe, a particle system or a UI preview needs.
#[derive(Clone, Debug)]
pub struct LightSet<T, const C: usize, const K: usize> {
    lights: Vec<Light<T, C>, K>,
}

// heapless's `Vec` has no defmt 1 impl: log the lights as a slice.
#[cfg(feature = "defmt")]
impl<T: Real + defmt::Format, const C: usize, const K: usize> defmt::Format for LightSet<T, C, K> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(f, "LightSet {{ lights: {} }}", self.lights())
    }
}

impl<T: Real, const C: usize, const K: usize> Default for LightSet<T, C, K> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const C: usize, const K: usize> LightSet<T, C, K> {
    /// No lights.
    pub const fn new() -> Self {
        Self { lights: Vec::new() }
    }

    /// Add a light.
    ///
    /// # Errors
    /// [`Error::CapacityExceeded`] when `K` lights are already in the set (the set is
    /// unchanged).
    pub fn push(&mut self, light: Light<T, C>) -> Result<(), Error> {
        self.lights.push(light).map_err(|_| Error::CapacityExceeded)
    }

    /// The lights.
    pub fn lights(&self) -> &[Light<T, C>] {
        &self.lights
    }

    /// Remove every light.
    pub fn clear(&mut self) {
        self.lights.clear();
    }

    /// The radiance of the whole scene, `Σ_k L_k`, one [`Sh`] per channel.
    pub fn project<const N: usize>(&self) -> [Sh<T, N>; C] {
        let mut out = [Sh::zero(); C];
        for l in self.lights.iter() {
            l.add_to(&mut out);
        }
        out
    }

    /// The scene's irradiance `E_lm = Â_l L_lm` ([`Sh::irradiance`]).
    pub fn irradiance<const N: usize>(&self) -> [Sh<T, N>; C] {
        self.project::<N>().map(|s| s.irradiance())
    }
}
