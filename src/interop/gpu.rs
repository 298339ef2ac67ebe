//! GPU upload with bytemuck: `Pod`/`Zeroable` coefficient arrays and a shader-ready RGB layout.

/// An RGB coefficient set as `N` `vec4`s `(r, g, b, 0)`: the std140 and std430 layout of
/// `vec4 sh[N]` (16-byte stride, no other padding).
///
/// [`Sh<f32, N>`](crate::Sh) is `Pod` (it is `#[repr(transparent)]` over `[f32; N]`), so
/// `bytemuck::cast_slice(&[r, g, b])` gives the bytes of an RGB set stored channel by channel:
/// `float sh[3 * N]` (`r_0 … r_{N−1}, g_0 …, b_0 …`), which matches a **std430** `float` array
/// (stride 4) but **not** std140, where every array element is padded to 16 bytes.
///
/// `GpuShRgb<N>` is the layout that matches both: one `vec4` per coefficient, `(r, g, b, 0)`.
/// For `L = 2` (`N = 9`):
///
/// ```glsl
/// layout(std140, binding = 0) uniform Sh { vec4 sh[9]; };        // or std430 buffer
/// vec3 eval_sh(vec3 n) {                                         // n = (x, y, z), unit
///     return sh[0].rgb * 0.282095
///          + 0.488603 * (sh[1].rgb * n.y + sh[2].rgb * n.z + sh[3].rgb * n.x) + …;
/// }
/// ```
///
/// | offset (bytes) | `sh[i]` | contents |
/// |---|---|---|
/// | `16·i` | `i = l(l+1)+m`, `0 ≤ i < 9` | `(r_i, g_i, b_i, 0)` |
/// | 144 | — | end; `size_of::<GpuShRgb<9>>() = 144` |
///
/// A `vec4` array has stride 16 in std140 and std430 alike, and `vec3 sh[9]` would also have
/// stride 16 in both, so the padding is not avoidable with `vec3`; packing 27 floats into seven
/// `vec4`s (112 bytes) saves the padding at the cost of swizzling in the shader and is left to the
/// engine.
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(transparent)]
pub struct GpuShRgb<const N: usize> {
    /// `texels[i] = [r_i, g_i, b_i, 0.0]`, `i = l(l+1)+m`.
    pub texels: [[f32; 4]; N],
}

impl<const N: usize> GpuShRgb<N> {
    /// Interleave three channels into the GPU layout.
    pub fn from_channels(rgb: &[crate::Sh<f32, N>; 3]) -> Self {
        let _ = crate::Sh::<f32, N>::L;
        Self {
            texels: core::array::from_fn(|i| [rgb[0][i], rgb[1][i], rgb[2][i], 0.0]),
        }
    }

    /// The three channels back (the fourth component is ignored).
    pub fn to_channels(&self) -> [crate::Sh<f32, N>; 3] {
        core::array::from_fn(|c| crate::Sh::from_array(core::array::from_fn(|i| self.texels[i][c])))
    }
}
