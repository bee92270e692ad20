//! Helpers shared by the integration tests.
#![allow(dead_code)]

use glam::Vec4;
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::state::{BlendState, DepthState, State};
use prism::{Draw, DrawReport, Pipeline};

/// SplitMix64: a tiny deterministic generator, so every test has a fixed seed.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.f64()
    }
}

/// A cube map of pseudo-random texels (`size` a side, from `seed`), so a wrong texel or
/// weight shows.
pub fn random_map(size: u32, seed: u64) -> prism::texture::CubeMap {
    let mut rng = Rng(seed);
    let faces: Vec<Vec<u8>> = (0..6)
        .map(|_| (0..size * size * 4).map(|_| rng.next_u64() as u8).collect())
        .collect();
    prism::texture::CubeMap::from_rgba8(size, std::array::from_fn(|f| faces[f].as_slice())).unwrap()
}

/// NDC for a window position on a `w`×`h` viewport.
pub fn ndc(x: f64, y: f64, w: u32, h: u32) -> (f32, f32) {
    ((2.0 * x / w as f64 - 1.0) as f32, (2.0 * y / h as f64 - 1.0) as f32)
}

/// Draws clip-space triangles (no varyings) additively into a float framebuffer and returns the
/// number of times each pixel (GL order, bottom row first) was covered.
pub fn coverage_counts(
    width: u32,
    height: u32,
    clip: &[Vec4],
    indices: &[u32],
    state: State,
) -> (Vec<u32>, DrawReport) {
    let mut fb = Framebuffer::new(width, height, ColorFormat::Rgba32Float).unwrap();
    let state = State {
        blend: Some(BlendState::ADDITIVE),
        depth: DepthState::DISABLED,
        ..state
    };
    let report = Pipeline::new()
        .draw(
            &mut fb,
            &state,
            &Draw::new(
                clip,
                indices,
                |&p: &Vec4| (p, ()),
                |_, _: &()| Vec4::new(1.0, 0.0, 0.0, 0.0),
            ),
        )
        .unwrap();
    let mut counts = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            counts.push(fb.color_at(x, y).x as u32);
        }
    }
    (counts, report)
}

/// The framebuffer size of the draw tests.
pub const W: u32 = 160;
/// The framebuffer size of the draw tests.
pub const H: u32 = 120;

/// A `W`×`H` framebuffer.
pub fn fb(format: ColorFormat) -> Framebuffer {
    Framebuffer::new(W, H, format).unwrap()
}

/// A quad in window pixels at NDC depth `z`, as two CCW triangles.
pub fn quad(x0: f64, y0: f64, x1: f64, y1: f64, z: f32) -> (Vec<Vec4>, Vec<u32>) {
    let v = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)].map(|(x, y)| {
        let (x, y) = ndc(x, y, W, H);
        Vec4::new(x, y, z, 1.0)
    });
    (v.to_vec(), vec![0, 1, 2, 0, 2, 3])
}
