//! Cube-map projection with exact texel solid angles.

use super::accumulator::{Accumulator, Summation};
use crate::{DefaultMath, Direction, Error, Math, Real, Sh};

/// A cube face, in the storage order shared by OpenGL, Vulkan, Metal and Direct3D
/// (`GL_TEXTURE_CUBE_MAP_POSITIVE_X + i`, D3D array slice `i`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(u8)]
pub enum Face {
    /// Face 0, major axis `+x`.
    PosX = 0,
    /// Face 1, major axis `−x`.
    NegX = 1,
    /// Face 2, major axis `+y`.
    PosY = 2,
    /// Face 3, major axis `−y`.
    NegY = 3,
    /// Face 4, major axis `+z`.
    PosZ = 4,
    /// Face 5, major axis `−z`.
    NegZ = 5,
}

impl Face {
    /// All faces in storage order.
    pub const ALL: [Face; 6] = [
        Face::PosX,
        Face::NegX,
        Face::PosY,
        Face::NegY,
        Face::PosZ,
        Face::NegZ,
    ];
}

/// How texel `(face, column i, row j)` of an `n × n` face maps to a direction.
///
/// Both layouts store faces in the order of [`Face`], each face row-major (`i + j·n`, row 0
/// first), and address a face with `u = (2i + 1)/n − 1` (right) and `v = (2j + 1)/n − 1` (down),
/// the RenderMan addressing of the OpenGL spec's table "Selection of cube map images" that
/// Vulkan, Metal, Direct3D, Filament and DirectXMath's `SHProjectCubeMap` all share. The
/// unnormalised direction of a texel is, per face:
///
/// | face | direction `(x, y, z)` |
/// |---|---|
/// | +X | `( 1, −v, −u)` |
/// | −X | `(−1, −v,  u)` |
/// | +Y | `( u,  1,  v)` |
/// | −Y | `( u, −1, −v)` |
/// | +Z | `( u, −v,  1)` |
/// | −Z | `(−u, −v, −1)` |
///
/// The layouts differ in the frame that table is read in. [`CubeLayout::OpenGl`] reads it in
/// this crate's right-handed frame (OpenGL, Vulkan, Metal). Direct3D samples the same bytes with
/// a direction in its left-handed frame (`+z` into the screen); [`CubeLayout::Direct3D`] maps
/// that frame into the right-handed one by `z → −z`, so the `+Z` face lies towards `−z` and a
/// D3D-authored map projects to coefficients of the same world a right-handed renderer sees.
/// (DirectXMath's `SHProjectCubeMap` keeps the left-handed coordinates instead: to match its
/// numbers, apart from its Condon–Shortley signs, use `OpenGl`.)
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum CubeLayout {
    /// OpenGL / Vulkan / Metal: the table read in the right-handed frame.
    #[default]
    OpenGl,
    /// Direct3D: the table read in D3D's left-handed frame, mapped here by `z → −z`.
    Direct3D,
}

/// The unnormalised direction of face point `(u, v)`, `u, v ∈ [−1, 1]`, per [`CubeLayout`].
#[inline]
fn face_vector<T: Real>(layout: CubeLayout, face: Face, u: T, v: T) -> [T; 3] {
    let one = T::ONE;
    let [x, y, z] = match face {
        Face::PosX => [one, -v, -u],
        Face::NegX => [-one, -v, u],
        Face::PosY => [u, one, v],
        Face::NegY => [u, -one, -v],
        Face::PosZ => [u, -v, one],
        Face::NegZ => [-u, -v, -one],
    };
    match layout {
        CubeLayout::OpenGl => [x, y, z],
        CubeLayout::Direct3D => [x, y, -z],
    }
}

/// The face coordinate `2k/n − 1` of texel edge `k` (`k = 0..=n`).
#[inline]
fn edge<T: Real>(k: usize, n: usize) -> T {
    T::from_usize(2 * k) / T::from_usize(n) - T::ONE
}

/// The direction through the centre of texel `(i, j)` of `face` (`n × n`, see [`CubeLayout`]),
/// normalised with backend `M`. Indices beyond the face are not checked: they extrapolate the
/// face plane.
#[inline]
pub fn texel_direction<T: Real, M: Math<T>>(
    layout: CubeLayout,
    face: Face,
    i: usize,
    j: usize,
    n: usize,
) -> Direction<T> {
    let (u, v) = (centre::<T>(i, n), centre::<T>(j, n));
    let [x, y, z] = face_vector(layout, face, u, v);
    // The major-axis component is ±1, so the vector is never zero or non-finite.
    Direction::new_with::<M>(x, y, z).unwrap_or(Direction::Z)
}

#[inline]
fn centre<T: Real>(k: usize, n: usize) -> T {
    T::from_usize(2 * k + 1) / T::from_usize(n) - T::ONE
}

/// The exact solid angle of texel `(i, j)` of an `n × n` face (the same on every face).
///
/// The texel is the spherical quadrilateral spanned by its corners `(x, y, 1)`; it is split into
/// two triangles whose solid angles follow from Van Oosterom and Strackee's formula
/// `tan(Ω/2) = |a·(b×c)| / (|a||b||c| + (a·b)|c| + (a·c)|b| + (b·c)|a|)`. For both triangles the
/// triple product is exactly `Δx·Δy` and every term of the denominator is positive, so the
/// result has a few ulp of relative error for any texel size, where the four-corner
/// inclusion–exclusion of `atan2(xy, √(x²+y²+1))` (Filament, AMD CubeMapGen) subtracts numbers
/// of order 1 to get one of order `1/n²`, losing `log₂ n²` bits (≈ 1e-2 relative in `f32` at
/// `n = 512`). The texel weights of a face sum to `4π/6` up to that rounding.
///
/// The precision is that of the backend's `atan2` and `sqrt`: a few ulp with `Libm`.
/// `Micromath`'s `atan2` has an *absolute* error of about 2e-3 rad, larger than a texel's solid
/// angle beyond `n ≈ 32` (measured: weights 6 % off at 64²), so project cube maps with `Libm`.
pub fn texel_solid_angle<T: Real, M: Math<T>>(i: usize, j: usize, n: usize) -> T {
    let (x0, x1) = (edge::<T>(i, n), edge::<T>(i + 1, n));
    let (y0, y1) = (edge::<T>(j, n), edge::<T>(j + 1, n));
    let area = (x1 - x0) * (y1 - y0);
    let corner = |x: T, y: T| ([x, y, T::ONE], M::sqrt(x * x + y * y + T::ONE));
    let (a, b, c, d) = (
        corner(x0, y0),
        corner(x1, y0),
        corner(x1, y1),
        corner(x0, y1),
    );
    let dot = |p: &[T; 3], q: &[T; 3]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
    let triangle = |(p, lp): ([T; 3], T), (q, lq): ([T; 3], T), (r, lr): ([T; 3], T)| {
        let den = lp * lq * lr + dot(&p, &q) * lr + dot(&p, &r) * lq + dot(&q, &r) * lp;
        T::TWO * M::atan2(area, den)
    };
    triangle(a, b, c) + triangle(a, c, d)
}

/// Six borrowed `n × n` faces of `C`-channel texels (`[T; C]`, e.g. `[f32; 3]` for RGB), in
/// [`Face`] order, each row-major with no padding. Nothing is copied.
///
/// For other texel formats (half floats, RGBE, strided rows) use
/// [`CubeMap::project_with`], which reads texels through a closure.
#[derive(Clone, Copy, Debug)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct CubeMap<'a, T, const C: usize> {
    faces: [&'a [[T; C]]; 6],
    n: usize,
    layout: CubeLayout,
}

impl<'a, T: Real, const C: usize> CubeMap<'a, T, C> {
    /// Wrap six faces; the face size `n ≥ 1` is taken from their length `n²`.
    ///
    /// # Errors
    /// [`Error::OutOfDomain`] for empty faces, [`Error::SizeMismatch`] if a face is not a
    /// square number of texels or the faces differ in size.
    pub fn new(faces: [&'a [[T; C]]; 6], layout: CubeLayout) -> Result<Self, Error> {
        let len = faces[0].len();
        if len == 0 {
            return Err(Error::OutOfDomain);
        }
        let n = len.isqrt();
        if n * n != len || faces.iter().any(|f| f.len() != len) {
            return Err(Error::SizeMismatch);
        }
        Ok(Self { faces, n, layout })
    }

    /// The face size `n`.
    #[inline]
    pub fn size(&self) -> usize {
        self.n
    }

    /// The layout.
    #[inline]
    pub fn layout(&self) -> CubeLayout {
        self.layout
    }

    /// Texel `(i, j)` of `face`.
    #[inline]
    pub fn texel(&self, face: Face, i: usize, j: usize) -> Option<&[T; C]> {
        if i >= self.n {
            return None;
        }
        self.faces[face as usize].get(i + j * self.n)
    }

    /// Project onto bands `0..=L` (`N = (L+1)²`) with backend `M`:
    /// `a_lm[c] = Σ_texels Ω_texel · texel[c] · Y_lm(d_texel)`, `Ω` the exact solid angle of
    /// [`texel_solid_angle`], `d` the texel centre (the midpoint rule per texel: error `O(1/n²)`
    /// for smooth maps).
    ///
    /// # Errors
    /// [`Error::NonFinite`] if a texel is NaN or infinite; nothing is returned then.
    pub fn project_with_math<M: Math<T>, const N: usize>(
        &self,
        summation: Summation,
    ) -> Result<[Sh<T, N>; C], Error> {
        project_cube::<T, M, N, C>(self.n, self.layout, summation, |f, i, j| {
            self.faces[f as usize][i + j * self.n]
        })
    }

    /// [`project_with_math`](Self::project_with_math) with [`DefaultMath`] and compensated
    /// summation.
    ///
    /// # Errors
    /// As [`project_with_math`](Self::project_with_math).
    pub fn project<const N: usize>(&self) -> Result<[Sh<T, N>; C], Error>
    where
        DefaultMath: Math<T>,
    {
        self.project_with_math::<DefaultMath, N>(Summation::Compensated)
    }

    /// Project a cube map of face size `n` whose texels are read by `texel(face, i, j)`, for
    /// formats other than packed `[T; C]` (decode half floats, RGBE or sRGB in the closure).
    ///
    /// # Errors
    /// [`Error::OutOfDomain`] if `n == 0`, [`Error::NonFinite`] if a texel is not finite.
    pub fn project_with<M: Math<T>, const N: usize>(
        n: usize,
        layout: CubeLayout,
        summation: Summation,
        texel: impl FnMut(Face, usize, usize) -> [T; C],
    ) -> Result<[Sh<T, N>; C], Error> {
        if n == 0 {
            return Err(Error::OutOfDomain);
        }
        project_cube::<T, M, N, C>(n, layout, summation, texel)
    }
}

fn project_cube<T: Real, M: Math<T>, const N: usize, const C: usize>(
    n: usize,
    layout: CubeLayout,
    summation: Summation,
    mut texel: impl FnMut(Face, usize, usize) -> [T; C],
) -> Result<[Sh<T, N>; C], Error> {
    let mut acc = Accumulator::<T, N, C>::new(summation);
    for j in 0..n {
        for i in 0..n {
            // The solid angle depends on (i, j) only: computed once for the six faces.
            let w = texel_solid_angle::<T, M>(i, j, n);
            for face in Face::ALL {
                let d = texel_direction::<T, M>(layout, face, i, j, n);
                acc.add(d, texel(face, i, j), w)?;
            }
        }
    }
    Ok(acc.finish())
}
