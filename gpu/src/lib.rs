//! # The GPU oracle: the same scene rendered headless on wgpu
//!
//! prism compares every CPU image with the one a real driver draws. This module is that
//! driver's side: plain data in (meshes, WGSL source, packed uniform bytes, cube faces), an
//! image out (RGBA8 colour, a per-pixel coverage id, and the adapter that drew it). It knows
//! nothing about the rest of prism.
//!
//! ```text
//! GpuFrame ──► GpuRenderer::prepare_with ──► PreparedGpuFrame: pipelines, cube texture, buffers,
//!              (validate, build, upload)       bind groups, targets, readback buffers (made once)
//!
//! PreparedGpuFrame ──► GpuRenderer::render_prepared ──► pass 1: colour  (the draw's own WGSL)   ─┐
//!                      (every frame)                    pass 2: coverage (same vertex stage,    ├─► readback ─► GpuImage
//!                                                                fragment writes object_id + 1) ─┘
//! ```
//!
//! [`GpuRenderer::render`] does both for one image, with the coverage pass; the oracle uses it.
//! [`GpuRenderer::prepare`] leaves the coverage pass out: a frame drawn the way an application
//! draws the same scene every frame, which `prism bench --against` times.
//!
//! ## Where each step lives
//! - `device.rs`: [`GpuRenderer::new`]: the instance, the adapter, the device and the sink for
//!   errors outside any scope.
//! - `shared.rs`: what every frame shares: bind group and pipeline layouts, the coverage
//!   shader (`coverage.wgsl`), the black cube.
//! - `render/`: one frame, in the order it runs: validation, pipelines (and the GL state they
//!   carry), the environment and per-draw resources, kept in a [`PreparedGpuFrame`]; then the
//!   passes and the readback.
//! - [`compare`]: whole scenes on the CPU and on wgpu, compared and explained.
//!
//! ## Backends
//! - [`Backend::Vulkan`]: on a machine without a GPU this is Mesa's **lavapipe**
//!   (`mesa-vulkan-drivers`), a CPU Vulkan driver.
//! - [`Backend::Gl`]: wgpu's GLES backend over **surfaceless EGL** (`EGL_MESA_platform_surfaceless`),
//!   which on a GPU-less machine is Mesa's **llvmpipe** (`libegl-mesa0`, `libgl1-mesa-dri`).
//!   No display handle is given, so wgpu-hal opens `EGL_PLATFORM_SURFACELESS_MESA`; where EGL
//!   offers desktop OpenGL (Mesa does) wgpu creates a desktop core context, not GLES, and the
//!   adapter reads `4.5 (Core Profile) Mesa …`.
//!
//! [`Backend::from_env`] reads `PRISM_GPU_BACKEND` (`vulkan`, the default, or `gl`);
//! `PRISM_GPU_ADAPTER` picks an adapter whose name contains the given text (say `llvmpipe` on a
//! machine that also has a real GPU). `scripts/install-gpu-deps.sh` installs the drivers. Set
//! `NODEVICE_SELECT=1` to keep Mesa's device-select Vulkan layer out of the way on headless
//! machines.
//!
//! ## Conventions (what the CPU side has to match)
//! - Colour target `Rgba8Unorm` (no sRGB encoding), cleared to [`GpuFrame::clear`].
//! - Depth `Depth32Float`, cleared to 1.0, compare `Less`. As in GL, a draw with the depth test
//!   off neither tests nor writes depth (GL 4.6 §17.3.4), whatever `depth_write` says.
//! - Front faces are counter-clockwise, as `glFrontFace(GL_CCW)`.
//! - Clip space: wgpu's depth range is `0 ≤ z ≤ w`, GL's `-w ≤ z ≤ w`; feed GL projections
//!   through [`gl_to_wgpu_depth`]. x and y mean the same on both (NDC y points up), so the same
//!   clip coordinates give the same picture; [`GpuImage::rgba8`] is stored top row first, the
//!   way an image file is, so the CPU image must be flipped once at output, as GL's is.
//! - Cube maps: faces in GL order (+X −X +Y −Y +Z −Z), each uploaded top row first, which puts
//!   row 0 at `t = 0` exactly as in GL. Vulkan and WebGPU cube maps are **always seamless**
//!   (GL's `TEXTURE_CUBE_MAP_SEAMLESS` on): filtering across a face edge reads the neighbour
//!   face. Compare with the CPU sampler in seamless mode.
//! - Coverage ([`GpuImage::coverage`]) comes from the rasterizer, not from colours: a second
//!   pass runs each draw's own vertex stage (so the positions are bit-identical to pass 1) with
//!   the same cull and depth state and a fragment stage that writes `object_id + 1` into an
//!   `R32Uint` target. A pixel therefore holds the last draw whose fragment passed that draw's
//!   depth state there, which for depth-tested, depth-writing draws is the front-most one.
//!   A fragment shader that `discard`s is not mirrored (the coverage pass does not run it).
//!
//! ## Shader binding contract
//! ```wgsl
//! @group(0) @binding(0) var<uniform> u: Uniforms;          // GpuDraw::uniforms, as bytes
//! @group(0) @binding(1) var env: texture_cube<f32>;        // GpuFrame::environment, or 1×1 black
//! @group(0) @binding(2) var env_sampler: sampler;          // clamp-to-edge, mipmaps if given
//! // vertex inputs: @location(0) position: vec3<f32>, @location(1) normal: vec3<f32>
//! //   (two separate vertex buffers, slot 0 and slot 1)
//! // fragment output: @location(0) vec4<f32>
//! ```
//! Group 1 is reserved for the coverage pass.

pub mod compare;
mod device;
mod render;
mod shared;

pub use device::GpuRenderer;
pub use render::{AdapterVertices, PreparedGpuFrame};

use glam::Mat4;
use std::fmt;

/// Which wgpu backend draws the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Backend {
    /// Vulkan: lavapipe on a machine without a GPU.
    Vulkan,
    /// wgpu's OpenGL ES backend on surfaceless EGL: llvmpipe on a machine without a GPU.
    Gl,
}

/// The environment variable [`Backend::from_env`] reads.
pub const BACKEND_ENV: &str = "PRISM_GPU_BACKEND";
/// The environment variable that restricts adapters to those whose name contains its value.
pub const ADAPTER_ENV: &str = "PRISM_GPU_ADAPTER";

impl Backend {
    /// The backend named by `PRISM_GPU_BACKEND` (`vulkan` or `gl`, any case); Vulkan when unset.
    pub fn from_env() -> Result<Backend, GpuError> {
        match std::env::var(BACKEND_ENV) {
            Err(_) => Ok(Backend::Vulkan),
            Ok(v) => Backend::parse(&v).ok_or(GpuError::BadEnv {
                var: BACKEND_ENV,
                value: v,
                expected: "vulkan or gl",
            }),
        }
    }

    /// Parses `vulkan`/`vk` or `gl`/`gles`/`opengl` (any case).
    pub fn parse(name: &str) -> Option<Backend> {
        match name.trim().to_ascii_lowercase().as_str() {
            "vulkan" | "vk" => Some(Backend::Vulkan),
            "gl" | "gles" | "opengl" => Some(Backend::Gl),
            _ => None,
        }
    }

    /// The Debian packages that provide this backend's software driver.
    pub fn install_hint(self) -> &'static str {
        match self {
            Backend::Vulkan => "apt-get install -y mesa-vulkan-drivers libvulkan1",
            Backend::Gl => "apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri",
        }
    }
}

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Backend::Vulkan => "Vulkan",
            Backend::Gl => "GL (EGL)",
        })
    }
}

/// A triangle mesh: positions and normals per vertex, three indices per triangle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GpuMesh {
    /// Object-space positions, vertex input `@location(0)`.
    pub positions: Vec<[f32; 3]>,
    /// Normals, vertex input `@location(1)`; one per position, or empty for all zeros.
    pub normals: Vec<[f32; 3]>,
    /// Triangle list, counter-clockwise front faces.
    pub indices: Vec<u32>,
}

/// The depth test's comparison, as `glDepthFunc`: `LESS` for the objects, `LEQUAL` for the sky
/// box drawn behind them on the far plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum GpuDepthFunc {
    /// `GL_LESS`.
    #[default]
    Less,
    /// `GL_LEQUAL`.
    LessEqual,
}

/// Face culling, as `glCullFace` (front faces are counter-clockwise).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum GpuCull {
    /// Draw both faces (`glDisable(GL_CULL_FACE)`).
    #[default]
    None,
    /// Cull front (counter-clockwise) faces.
    Front,
    /// Cull back (clockwise) faces.
    Back,
}

/// A blend factor, as in `glBlendFunc`.
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GpuBlendFactor {
    Zero,
    One,
    SrcColor,
    OneMinusSrcColor,
    SrcAlpha,
    OneMinusSrcAlpha,
    DstColor,
    OneMinusDstColor,
    DstAlpha,
    OneMinusDstAlpha,
}

/// `glBlendFunc(src, dst)` with `glBlendEquation(GL_FUNC_ADD)`: the same factors for colour and
/// alpha, `src·sfactor + dst·dfactor` (GL 4.6 §17.3.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct GpuBlend {
    /// Factor on the fragment's colour.
    pub src: GpuBlendFactor,
    /// Factor on the colour already in the framebuffer.
    pub dst: GpuBlendFactor,
}

impl GpuBlend {
    /// `SRC_ALPHA, ONE_MINUS_SRC_ALPHA`: ordinary transparency.
    pub const ALPHA: GpuBlend = GpuBlend {
        src: GpuBlendFactor::SrcAlpha,
        dst: GpuBlendFactor::OneMinusSrcAlpha,
    };
    /// `ONE, ONE`: additive.
    pub const ADD: GpuBlend = GpuBlend {
        src: GpuBlendFactor::One,
        dst: GpuBlendFactor::One,
    };
}

/// One draw call: a mesh, its shader and its fixed-function state.
#[derive(Clone, Debug)]
pub struct GpuDraw<'a> {
    /// The geometry.
    pub mesh: &'a GpuMesh,
    /// WGSL source following the binding contract (module docs).
    pub wgsl: &'a str,
    /// Vertex entry point in `wgsl`.
    pub vs_entry: &'a str,
    /// Fragment entry point in `wgsl`.
    pub fs_entry: &'a str,
    /// The bytes of the WGSL `Uniforms` struct at binding 0, packed by the shader crate
    /// (padded here with zeros to a multiple of 16 bytes).
    pub uniforms: &'a [f32],
    /// The MVP that is also inside `uniforms`, in wgpu's `0..w` depth convention. The default
    /// coverage pass runs the draw's own vertex stage instead, which is bit-identical to the
    /// colour pass; [`CoverageSource::ClipFromObject`] uses this matrix, which checks it.
    pub clip_from_object: Mat4,
    /// Face culling.
    pub cull: GpuCull,
    /// `glEnable(GL_DEPTH_TEST)`, with [`depth_func`](Self::depth_func).
    pub depth_test: bool,
    /// `glDepthFunc`, when the test is on.
    pub depth_func: GpuDepthFunc,
    /// `glDepthMask`; ignored when `depth_test` is off (GL writes no depth then).
    pub depth_write: bool,
    /// Blending, or `None` to replace.
    pub blend: Option<GpuBlend>,
    /// Written to the coverage image as `object_id + 1`; below `u32::MAX`.
    pub object_id: u32,
}

/// A cube map: six square RGBA8 faces.
#[derive(Clone, Debug)]
pub struct GpuCubeMap<'a> {
    /// Width and height of each face, in texels.
    pub size: u32,
    /// RGBA8 faces in GL order +X −X +Y −Y +Z −Z, each `size·size·4` bytes, top row first.
    pub faces: [&'a [u8]; 6],
    /// Bilinear (`true`) or nearest (`false`) for both minification and magnification.
    pub linear: bool,
    /// The mipmap levels below the base, level 1 first (each half the one before, down to
    /// 1×1; faces as in `faces`): empty for no mipmaps. With levels the sampler blends two
    /// levels (`mipmap_filter` linear: `LINEAR_MIPMAP_LINEAR` with a linear base filter).
    pub levels: Vec<[&'a [u8]; 6]>,
}

/// Everything one image needs.
#[derive(Clone, Debug)]
pub struct GpuFrame<'a> {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Clear colour, RGBA in 0..1.
    pub clear: [f32; 4],
    /// The cube map at bindings 1 and 2, or `None` for a 1×1 black cube.
    pub environment: Option<GpuCubeMap<'a>>,
    /// Draws, in order.
    pub draws: Vec<GpuDraw<'a>>,
    /// Samples per pixel: 1, or 4 or 8 where the adapter multisamples (the colour resolved,
    /// the coverage read back per sample: [`GpuImage::sample_coverage`]).
    pub samples: u32,
}

/// Where the coverage pass takes its vertex positions from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum CoverageSource {
    /// The draw's own vertex stage: rasterizes exactly like the colour pass.
    #[default]
    DrawShader,
    /// `GpuDraw::clip_from_object · position` in prism's own tiny shader: agrees with
    /// `DrawShader` only if the matrix is the one packed in the uniforms.
    ClipFromObject,
}

/// What the GPU drew.
#[derive(Clone, Debug, PartialEq)]
pub struct GpuImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA8, `width·height·4` bytes, top row first.
    pub rgba8: Vec<u8>,
    /// Per pixel, top row first: `object_id + 1` of the draw that covers it (module docs), or 0.
    /// Empty for a frame prepared without the coverage pass ([`GpuRenderer::prepare`]).
    pub coverage: Vec<u32>,
    /// Per pixel, top row first: the index in its draw of the triangle that covers it
    /// (`primitive_index`, GL's `gl_PrimitiveID`). Empty without the coverage pass, or where the
    /// adapter lacks `Features::PRIMITIVE_INDEX`.
    pub primitives: Vec<u32>,
    /// Multisampled: per pixel, top row first, each sample's coverage in sample order
    /// (`width·height·samples`; [`GpuImage::coverage`] is then sample 0's, as
    /// [`GpuImage::primitives`] is). Empty for one sample or without the coverage pass.
    pub sample_coverage: Vec<u32>,
    /// Adapter name, driver and backend, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) | Mesa 22.3.6 | Vulkan`.
    pub adapter: String,
}

impl GpuImage {
    /// The RGBA of pixel `(x, y)`, `y = 0` the top row.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [self.rgba8[i], self.rgba8[i + 1], self.rgba8[i + 2], self.rgba8[i + 3]]
    }

    /// The coverage value of pixel `(x, y)`, `y = 0` the top row.
    pub fn coverage_at(&self, x: u32, y: u32) -> u32 {
        self.coverage[(y * self.width + x) as usize]
    }
}

/// What went wrong, named so that the fix is plain.
#[derive(Clone, Debug, PartialEq)]
pub enum GpuError {
    /// No adapter of the backend: the driver is not installed (or not found).
    NoAdapter {
        /// The backend asked for.
        backend: Backend,
        /// What wgpu said, and which adapters it did see.
        detail: String,
    },
    /// The adapter refused to create a device.
    Device(String),
    /// An environment variable holds a value prism cannot use.
    BadEnv {
        /// The variable.
        var: &'static str,
        /// Its value.
        value: String,
        /// What it may hold.
        expected: &'static str,
    },
    /// The frame's data are inconsistent (sizes, indices, faces).
    InvalidFrame(String),
    /// wgpu rejected a shader or pipeline (WGSL error, binding mismatch, ...).
    Shader {
        /// Which draw.
        draw: usize,
        /// wgpu's message.
        message: String,
    },
    /// wgpu reported an error while recording or submitting the frame.
    Validation(String),
    /// Reading the image back failed.
    Readback(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter { backend, detail } => write!(
                f,
                "no wgpu {backend} adapter found ({detail}). Install the software driver with \
                 `{}` (or run scripts/install-gpu-deps.sh as root); choose the backend with \
                 {BACKEND_ENV}=vulkan|gl{}",
                backend.install_hint(),
                match backend {
                    Backend::Vulkan => "; set NODEVICE_SELECT=1 on headless machines",
                    Backend::Gl => "; the GL backend needs EGL_MESA_platform_surfaceless",
                }
            ),
            GpuError::Device(m) => write!(f, "wgpu could not create a device: {m}"),
            GpuError::BadEnv { var, value, expected } => {
                write!(f, "{var}={value:?} is not valid: expected {expected}")
            }
            GpuError::InvalidFrame(m) => write!(f, "invalid GPU frame: {m}"),
            GpuError::Shader { draw, message } => {
                write!(f, "wgpu rejected the shader or pipeline of draw {draw}: {message}")
            }
            GpuError::Validation(m) => write!(f, "wgpu validation error: {m}"),
            GpuError::Readback(m) => write!(f, "GPU readback failed: {m}"),
        }
    }
}

impl std::error::Error for GpuError {}

/// Remaps a GL projection's clip depth `-w..w` to wgpu's `0..w` (the shaders crate's, which
/// the CPU's model of wgpu's GL backend uses too).
pub use prism_shaders::transforms::gl_to_wgpu_depth;
