//! What the fuzz targets share: a reader that turns the fuzzer's bytes into values, the caps
//! that keep a fuzzed scene small, and the checks every error and framebuffer must pass.

use glam::{Vec3, Vec4};
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism_scene::limits;
use prism_scene::render::{self, RenderOptions};
use prism_scene::{EnvironmentSource, MeshSource, Scene};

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

/// Caps a fuzzed scene's costs before anything is built: faces of at most 64 texels, procedural
/// meshes of at most 64 segments a side (icospheres of level 3), 8 objects, a 32×32 frame, the
/// default thread count. The limits themselves have their own tests.
pub fn shrink(scene: &mut Scene) {
    scene.objects.truncate(8);
    if let EnvironmentSource::Procedural { size } = &mut scene.environment {
        *size = (*size).min(64);
    }
    for o in &mut scene.objects {
        match &mut o.mesh {
            MeshSource::UvSphere { stacks, slices, .. } => (*stacks, *slices) = ((*stacks).min(64), (*slices).min(64)),
            MeshSource::Torus { rings, sides, .. } => (*rings, *sides) = ((*rings).min(64), (*sides).min(64)),
            MeshSource::Plane { divisions, .. } => *divisions = (*divisions).min(64),
            MeshSource::Icosphere { level, .. } => *level = (*level).min(3),
            MeshSource::Cube { .. } | MeshSource::Obj(_) => {}
        }
    }
    scene.settings.threads = None;
    (scene.width, scene.height) = (scene.width.min(32), scene.height.min(32));
}

/// Panics when an error's message is more than one line.
pub fn one_line(e: &dyn std::fmt::Display) {
    let text = e.to_string();
    assert!(!text.contains('\n'), "an error of more than one line: {text:?}");
}

/// Whether fuzzed text names a device or a kernel file, which are not for reading (a FIFO or
/// `/dev/zero` never ends).
pub fn names_a_device(text: &str) -> bool {
    ["/dev", "/proc", "/sys"].iter().any(|d| text.contains(d))
}

/// Checks the scene's memory estimate as asked for, then [`shrink`]s it, prepares it and draws one
/// frame. Oracles: every error is one line and every pixel of the frame is in range
/// ([`check_framebuffer`]).
pub fn draw_small(mut scene: Scene) {
    if let Err(e) = limits::estimate(&scene) {
        return one_line(&e);
    }
    shrink(&mut scene);
    let prepared = match render::prepare(&scene) {
        Ok(p) => p,
        Err(e) => return one_line(&e),
    };
    match render::render_prepared(&prepared, &RenderOptions::default()) {
        Ok(frame) => {
            if let Err(e) = check_framebuffer(&frame.framebuffer) {
                panic!("{e}");
            }
        }
        Err(e) => one_line(&e),
    }
}
