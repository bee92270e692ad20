//! What the fuzz targets share: a reader that turns the fuzzer's bytes into values, and the
//! checks every framebuffer must pass after a draw.

use glam::{Vec3, Vec4};
use prism::framebuffer::{ColorFormat, Framebuffer};

/// Reads values from the fuzzer's bytes, front to back; past the end every read gives zeros.
pub struct Bytes<'a> {
    data: &'a [u8],
}

/// Floats that break arithmetic: NaN, infinities, the extremes, denormals, signed zeros, values
/// at the clip planes and `w ≤ 0`.
pub const SPECIAL_FLOATS: [f32; 24] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    -0.5,
    2.0,
    f32::NAN,
    f32::INFINITY,
    f32::NEG_INFINITY,
    f32::MAX,
    f32::MIN,
    1e38,
    -1e38,
    f32::MIN_POSITIVE,
    1e-40,
    -1e-40,
    f32::EPSILON,
    1e-7,
    -1e-7,
    1e7,
    1e30,
    0.999_999_94,
    1.000_000_1,
];

impl<'a> Bytes<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data }
    }

    /// Whether every byte has been read.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The bytes not read yet.
    pub fn rest(&self) -> &'a [u8] {
        self.data
    }

    /// The next byte (0 past the end).
    pub fn u8(&mut self) -> u8 {
        match self.data.split_first() {
            Some((&b, rest)) => {
                self.data = rest;
                b
            }
            None => 0,
        }
    }

    /// The next four bytes, little-endian.
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }

    /// A choice among `n` (`n > 0`).
    pub fn choose(&mut self, n: usize) -> usize {
        usize::from(self.u8()) % n
    }

    /// A value in `lo..=hi`.
    pub fn range(&mut self, lo: u32, hi: u32) -> u32 {
        lo + self.u32() % (hi - lo + 1)
    }

    /// A boolean.
    pub fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }

    /// Any float: one of [`SPECIAL_FLOATS`], a small multiple of 1/16, or raw bits.
    pub fn f32(&mut self) -> f32 {
        match self.u8() % 4 {
            0 => SPECIAL_FLOATS[self.choose(SPECIAL_FLOATS.len())],
            1 => (self.u8() as i8) as f32 / 16.0,
            2 => f32::from_bits(self.u32()),
            _ => (self.u32() as i32) as f32 / 65536.0,
        }
    }

    /// A finite float in `[-2, 2]`.
    pub fn small(&mut self) -> f32 {
        (self.u8() as i8) as f32 / 64.0
    }

    /// Any vector.
    pub fn vec3(&mut self) -> Vec3 {
        Vec3::new(self.f32(), self.f32(), self.f32())
    }

    /// Any 4-vector.
    pub fn vec4(&mut self) -> Vec4 {
        Vec4::new(self.f32(), self.f32(), self.f32(), self.f32())
    }
}

/// Every pixel of `fb` is in range: RGBA32F colour finite, depth in `[0, 1]` (RGBA8 colour is in
/// range by construction). The message names the first pixel that is not.
pub fn check_framebuffer(fb: &Framebuffer) -> Result<(), String> {
    for y in 0..fb.height() {
        for x in 0..fb.width() {
            let c = fb.color_at(x, y);
            if fb.format() == ColorFormat::Rgba32Float && !c.is_finite() {
                return Err(format!("colour {c} at ({x}, {y})"));
            }
            if fb.format() == ColorFormat::Rgba8Unorm && !(c.cmpge(Vec4::ZERO).all() && c.cmple(Vec4::ONE).all()) {
                return Err(format!("RGBA8 colour {c} at ({x}, {y})"));
            }
            let d = fb.depth_at(x, y);
            if !(0.0..=1.0).contains(&d) {
                return Err(format!("depth {d} at ({x}, {y})"));
            }
        }
    }
    Ok(())
}

/// Everything a framebuffer holds, as bytes: colour, depth and coverage (to compare two renders).
pub fn framebuffer_bytes(fb: &Framebuffer) -> Vec<u8> {
    let mut out = match fb.format() {
        ColorFormat::Rgba8Unorm => fb.to_rgba8(),
        ColorFormat::Rgba32Float => fb.to_rgba32f().iter().flat_map(|v| v.to_bits().to_le_bytes()).collect(),
    };
    for y in 0..fb.height() {
        for x in 0..fb.width() {
            out.extend(fb.depth_at(x, y).to_bits().to_le_bytes());
            out.extend(fb.coverage_at(x, y).unwrap_or(0).to_le_bytes());
        }
    }
    out
}
