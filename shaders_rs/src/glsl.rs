//! GLSL built-ins (GLSL 4.60 §8) with GL's definitions, and the sampler a shader reads through.

use glam::{Vec3, Vec4};

/// A cube-map sampler as a shader sees it: `texture(samplerCube, dir)`.
///
/// The rasterizer's texture unit implements this, so shaders never depend on it.
pub trait SamplerCube {
    /// `texture(sampler, dir)`: the filtered RGBA value seen along `dir` (any length).
    fn texture(&self, dir: Vec3) -> Vec4;

    /// One channel (0 = r, 1 = g, 2 = b, 3 = a) of `texture(sampler, dir)`, for shaders that read
    /// only `.r` (say) of a lookup. Implementations should override it to filter one channel only.
    #[inline]
    fn texture_channel(&self, dir: Vec3, channel: usize) -> f32 {
        self.texture(dir)[channel]
    }
}
