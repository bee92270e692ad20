//! The `prism` command line's grammar (clap): subcommands, options, and the parsers of their
//! values; and the scene a command starts from ([`scene_input`]). Every value is checked here, so
//! a bad one gets clap's one-line message naming the option.
//!
//! A crate of its own, apart from the commands (crate `prism-cli`), so that what a command line
//! asks for can be parsed and checked against every limit without the GPU stack: the `cli` fuzz
//! target does that to arbitrary argument lists.

pub mod scene_input;
mod values;

use values::{parse_bool, parse_eta_rgb, parse_f32, parse_fovy, parse_non_negative, parse_positive};
pub use values::{parse_size, parse_vec3, parse_vec4};

use std::error::Error;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use glam::{Vec3, Vec4};

use prism::state::{BlendArithmetic, CullMode, FillRule, Interpolation};
use prism::texture::FilterModel;
use prism_scene::limits::MAX_THREADS;
use prism_scene::render::Ablation;
use prism_scene::views::View;
use prism_scene::{
    ShaderName, parse_blend_arithmetic, parse_cull, parse_fill_rule, parse_filter_model, parse_interpolation,
};
use prism_shaders::arithmetic::VertexArithmetic;
use prism_shaders::materials::Material;

/// A failure, already worded for the user.
pub type CliResult<T> = Result<T, Box<dyn Error>>;

/// The most frames `--turntable` renders: one every 0.1°.
pub const MAX_TURNTABLE_FRAMES: u32 = 3600;

/// The most frames `prism bench --frames` times.
pub const MAX_BENCH_FRAMES: u32 = 10_000;

/// The most pixels a turntable writes, or a bench renders, in all frames together: 2^32 (4096
/// frames of 1024×1024, 16 of 16384×16384), checked once the size is known.
pub const MAX_PIXELS_IN_ALL: u64 = 1 << 32;

/// The most worst pixels `prism compare --explain` explains (each one a traced frame).
pub const MAX_EXPLAIN: u32 = 64;

/// `frames` frames of `width`×`height` must stay within [`MAX_PIXELS_IN_ALL`].
pub fn check_frames(option: &str, frames: u32, width: u32, height: u32) -> Result<(), String> {
    let pixels = u64::from(frames) * u64::from(width) * u64::from(height);
    if pixels > MAX_PIXELS_IN_ALL {
        return Err(format!(
            "command line: {option}: {frames} frames of {width}x{height} are {pixels} pixels; at most \
             {MAX_PIXELS_IN_ALL} (2^32) in all"
        ));
    }
    Ok(())
}

/// prism: the OpenGL pipeline on the CPU. Renders the refraction lecture's scenes.
#[derive(Debug, Parser)]
#[command(name = "prism", version, about, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a scene to PNG (and EXR); with no scene, the built-in chromatic scene.
    Render(RenderArgs),
    /// Show what a scene contains, render it once and print the pipeline's counts and times per stage.
    Info(InfoArgs),
    /// Print the index table: indices, critical angles and normal-incidence reflectance.
    Materials,
    /// Render a scene on the CPU and on wgpu, report how far apart they are, and explain the worst pixels.
    Compare(CompareArgs),
    /// Time a scene's frames per stage, and weigh run time against error: per-vertex against per-fragment shading.
    Bench(BenchArgs),
    /// Follow one pixel through the frame: every fragment that reached it, stage by stage.
    Trace(TraceArgs),
    /// Render the analytic reference: exact surfaces, the slide shaders and cube-map rules in f64, supersampled.
    Truth(TruthArgs),
    /// Draw one of the lecture's figures to PNG, computed from the shaders' optics.
    Diagram(DiagramArgs),
}

/// `prism diagram`.
#[derive(Debug, Args)]
pub struct DiagramArgs {
    /// The figure: snell, refraction-vector, fresnel, critical, cube-faces or pipeline.
    #[arg(value_name = "NAME")]
    pub name: String,
    /// The PNG to write (default: NAME.png).
    #[arg(short, long, value_name = "OUT.png")]
    pub output: Option<PathBuf>,
    /// snell, refraction-vector, fresnel: the medium the light comes from (a material of the table).
    #[arg(long, value_name = "MATERIAL", value_parser = parse_material)]
    pub from: Option<Material>,
    /// snell, refraction-vector: the medium the light enters (a material of the table).
    #[arg(long, value_name = "MATERIAL", value_parser = parse_material)]
    pub to: Option<Material>,
    /// snell, refraction-vector: the angle of incidence, degrees from the normal (0 to 90).
    #[arg(long, value_name = "DEG", value_parser = parse_incidence, allow_negative_numbers = true)]
    pub angle: Option<f32>,
    /// fresnel: one material's panel instead of one per material of the table.
    #[arg(long, value_name = "MATERIAL", value_parser = parse_material)]
    pub material: Option<Material>,
    /// pipeline: the scene whose frame is counted (the built-in chromatic scene when left out).
    #[arg(long, value_name = "SCENE")]
    pub scene: Option<PathBuf>,
}

/// A material of the index table, by name.
fn parse_material(s: &str) -> Result<Material, String> {
    Material::by_name(s).map_err(|e| e.to_string())
}

/// Degrees from the normal, 0 to 90.
fn parse_incidence(s: &str) -> Result<f32, String> {
    let v = parse_f32(s)?;
    if (0.0..=90.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v} must be 0 to 90 degrees"))
    }
}

/// `prism trace`.
#[derive(Debug, Args)]
pub struct TraceArgs {
    /// The scene file (TOML) and the pixel: `[SCENE] X Y`; the built-in chromatic scene when
    /// the scene is left out.
    #[arg(value_name = "[SCENE] X Y", num_args = 2..=3, required = true, allow_negative_numbers = true)]
    pub args: Vec<String>,
    /// X Y are GL window coordinates (origin lower left) instead of image coordinates (top row first).
    #[arg(long)]
    pub gl: bool,
    /// Write the trace as JSON to standard output (format in docs/cli.md).
    #[arg(long)]
    pub json: bool,
    /// Also write OUT.html: one self-contained page with the frame, the pixel circled and
    /// enlarged, and the trace.
    #[arg(long, value_name = "OUT.html")]
    pub html: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub overrides: Overrides,
}

impl TraceArgs {
    /// The scene (if given) and the pixel's two coordinates, each a whole number.
    pub fn scene_and_pixel(&self) -> Result<(Option<PathBuf>, i64, i64), String> {
        let (scene, xy) = match self.args.as_slice() {
            [s, x, y] => (Some(PathBuf::from(s)), [x, y]),
            [x, y] => (None, [x, y]),
            _ => return Err("expected [SCENE] X Y".into()),
        };
        let coord = |v: &String| {
            v.trim()
                .parse::<i64>()
                .map_err(|_| format!("pixel coordinate {v:?} is not a whole number"))
        };
        Ok((scene, coord(xy[0])?, coord(xy[1])?))
    }
}

/// `prism bench`.
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("timings").args(["against", "sweep"]).multiple(true)))]
pub struct BenchArgs {
    /// The scene file (TOML); the built-in chromatic scene when left out.
    pub scene: Option<PathBuf>,
    /// Frames to time (the minimum and the median are reported).
    #[arg(long, value_name = "N", default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=MAX_BENCH_FRAMES as i64))]
    pub frames: u32,
    /// Time the CPU frame against the same scene on wgpu, frame by frame in turn: vulkan
    /// (lavapipe without a GPU) or gl (llvmpipe through EGL).
    #[arg(long, value_name = "vulkan|gl", value_parser = parse_backend)]
    pub against: Option<Backend>,
    /// Sweep tessellation, per-vertex against per-fragment shading and supersampling, each point's
    /// time against its error measured against the truth (`prism truth`; the scene's objects must
    /// be analytic). Best at a modest --size. With --against, also the peer's point, and prism's
    /// fastest point at least as close to the truth timed in turn with it.
    #[arg(long)]
    pub sweep: bool,
    /// The error budget against the truth: the share of the squared error that goes with each
    /// source (tessellation, shading rate, coverage and aliasing, 8-bit output), each taken away
    /// alone. The scene's objects must be analytic.
    #[arg(long, conflicts_with_all = ["against", "sweep"])]
    pub budget: bool,
    /// With --sweep: draw the points, time against PSNR, to OUT.png.
    #[arg(long, value_name = "OUT.png", requires = "sweep")]
    pub plot: Option<PathBuf>,
    /// Turn off one of prism's skips (comma-separated, or repeated): the frame does that work
    /// although the scene does not need it, with the same image, so the time it adds is what
    /// the skip saves. channel-lookups: single-channel lookups filter whole texels; early-z:
    /// the depth test after shading; blending: opaque draws blended (ONE, ZERO); coverage-ids:
    /// a coverage buffer written; sky-last: the sky box drawn first, shaded under opaque
    /// objects too. (No sky at all: --clear.)
    #[arg(long, value_name = "SKIP", value_delimiter = ',', value_parser = Ablation::parse, conflicts_with_all = ["sweep", "budget"])]
    pub ablate: Vec<Ablation>,
    /// With --against or --sweep: also write the timings as JSON (formats in docs/performance.md).
    #[arg(long, value_name = "OUT.json", requires = "timings")]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// `prism compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The scene file (TOML); the built-in chromatic scene when left out. With --all, the folder
    /// of scenes (default assets/scenes).
    pub scene: Option<PathBuf>,
    /// Every scene of the folder, on every peer (vulkan, gl, glsl), under every texture
    /// arithmetic model, as one Markdown table (the peer's own model starred).
    #[arg(long)]
    pub all: bool,
    /// The peer: wgpu on vulkan (lavapipe without a GPU) or gl (llvmpipe through EGL), or glsl
    /// (the slides' GLSL on desktop OpenGL through EGL).
    #[arg(long, value_name = "vulkan|gl|glsl", default_value = "vulkan", value_parser = parse_compare_backend)]
    pub backend: CompareBackend,
    /// Write the report as JSON (format in docs/oracle.md).
    #[arg(long, value_name = "REPORT.json")]
    pub json: Option<PathBuf>,
    /// Write cpu.png, gpu.png, diff-difference.png, diff-flip.png and diff-coverage.png into DIR (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write DIR/index.html (created if missing): one self-contained page with the CPU, peer and
    /// difference images side by side and in a viewer (toggle, swipe), the heatmaps, the report
    /// and the worst pixels' traces.
    #[arg(long, value_name = "DIR")]
    pub html: Option<PathBuf>,
    /// How many of the worst pixels to explain stage by stage (at most 64).
    #[arg(long, value_name = "N", default_value_t = 3, value_parser = clap::value_parser!(u32).range(0..=MAX_EXPLAIN as i64))]
    pub explain: u32,
    /// The CPU's fill rule (default: the rule measured for the backend).
    #[arg(long = "cpu-fill-rule", value_name = "gl|vulkan", value_parser = parse_fill_rule)]
    pub cpu_fill_rule: Option<FillRule>,
    /// Compare the vertex stage instead of the image: every draw's vertex outputs from the
    /// CPU's closures against the peer's WGSL run as a compute shader, bit for bit (wgpu
    /// backends only).
    #[arg(long)]
    pub vertices: bool,
    /// The CPU draws from the peer's vertex outputs (captured as --vertices does) instead of
    /// its own vertex stage: what is left apart is rasterization and the fragment stage's.
    #[arg(long = "peer-vertices")]
    pub peer_vertices: bool,
    /// The arithmetic of the CPU's vertex stages: exact (prism's), lavapipe (Mesa's, as
    /// lavapipe compiles the WGSL twins) or llvmpipe-gl (as llvmpipe compiles them behind
    /// wgpu's GL backend); default: the peer's.
    #[arg(
        long = "vertex-arithmetic",
        value_name = "exact|lavapipe|llvmpipe-gl",
        value_parser = parse_vertex_arithmetic
    )]
    pub vertex_arithmetic: Option<VertexArithmetic>,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// What `prism compare` compares the CPU with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompareBackend {
    /// A wgpu backend, with the WGSL twins.
    Wgpu(Backend),
    /// Desktop OpenGL with the slides' GLSL (prism-glsl).
    Glsl,
}

/// `vulkan`, `gl` or `glsl`.
fn parse_compare_backend(s: &str) -> Result<CompareBackend, String> {
    if s.eq_ignore_ascii_case("glsl") {
        return Ok(CompareBackend::Glsl);
    }
    parse_backend(s)
        .map(CompareBackend::Wgpu)
        .map_err(|_| format!("unknown backend {s:?} (expected vulkan, gl or glsl)"))
}

/// A wgpu backend, by name: what `--against` and `compare --backend` ask for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// Vulkan (lavapipe without a GPU).
    Vulkan,
    /// OpenGL ES through EGL (llvmpipe without a GPU).
    Gl,
}

/// `vulkan` or `gl`.
fn parse_backend(s: &str) -> Result<Backend, String> {
    match s.to_ascii_lowercase().as_str() {
        "vulkan" | "vk" => Ok(Backend::Vulkan),
        "gl" | "gles" | "opengl" => Ok(Backend::Gl),
        _ => Err(format!("unknown backend {s:?} (expected vulkan or gl)")),
    }
}

/// `prism truth`.
#[derive(Debug, Args)]
pub struct TruthArgs {
    /// The scene file (TOML); the built-in chromatic scene when left out.
    pub scene: Option<PathBuf>,
    /// The PNG to write (8-bit, GL's unorm rounding).
    #[arg(short, long, value_name = "OUT.png", default_value = "truth.png")]
    pub output: PathBuf,
    /// Also write the image as 32-bit float EXR.
    #[arg(long, value_name = "OUT.exr")]
    pub float: Option<PathBuf>,
    /// Samples a pixel: N×N on a regular grid of cell centres (1: the pixel centre), N from 1 to 64.
    #[arg(long, value_name = "N", default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=prism_truth::MAX_SPP as i64))]
    pub spp: u32,
    /// Render at 8×8 and 16×16 samples a pixel, print the PSNR between them, and write the 16×16 image.
    #[arg(long, conflicts_with = "spp")]
    pub converge: bool,
    /// Compare IMAGE.png (say, `prism render`'s of the same scene) with the reference: PSNR, FLIP,
    /// differences. May be given more than once.
    #[arg(long, value_name = "IMAGE.png")]
    pub against: Vec<PathBuf>,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// `prism render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The scene file (TOML); the built-in chromatic scene when left out.
    pub scene: Option<PathBuf>,
    /// The PNG to write (with --turntable, frames are OUT_000.png, OUT_001.png, ...).
    #[arg(short, long, value_name = "OUT.png", default_value = "prism.png")]
    pub output: PathBuf,
    /// Also write the colour as 32-bit float EXR (rendered into a float framebuffer).
    #[arg(long, value_name = "OUT.exr")]
    pub float: Option<PathBuf>,
    /// Render N frames orbiting the camera around its target (about `up`), at most 3600.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=MAX_TURNTABLE_FRAMES as i64))]
    pub turntable: Option<u32>,
    /// A debug view instead of the colour, with its key: depth, normals, facing, triangles,
    /// overdraw, tiles, faces, faces-refract, faces-refract-r, faces-refract-g, faces-refract-b,
    /// faces-reflect, ratio, weights, tir, clipped, vertex-error.
    #[arg(long, value_name = "NAME", value_parser = parse_view, conflicts_with_all = ["turntable", "float"])]
    pub view: Option<View>,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// A sample count: 1, 4 or 8.
fn parse_samples(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if prism::multisample::positions(n).is_some() => Ok(n),
        _ => Err(format!("{s:?} samples per pixel; prism draws 1, 4 or 8")),
    }
}

/// A debug view, by name.
fn parse_view(s: &str) -> Result<View, String> {
    s.parse()
}

/// `prism info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// The scene file (TOML); the built-in chromatic scene when left out.
    pub scene: Option<PathBuf>,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Changes to the scene from the command line, so anyone can render without writing a file.
#[derive(Debug, Default, Args)]
pub struct Overrides {
    /// Draw this OBJ instead of the scene's objects (identity model matrix; the first object's shader).
    #[arg(long, value_name = "FILE.obj")]
    pub mesh: Option<PathBuf>,
    /// Environment cube map: a folder with faces px nx py ny pz nz (any image extension), or one
    /// image: a 4:3 or 3:4 cross or a 2:1 equirectangular panorama (.hdr, .exr, .png, .jpg).
    #[arg(long, value_name = "DIR|FILE")]
    pub env: Option<PathBuf>,
    /// Shader for every object: fresnel, chromatic, phong-refract, plain.
    #[arg(long, value_name = "NAME", value_parser = ShaderName::parse)]
    pub shader: Option<ShaderName>,
    /// Output size in pixels (each side 1 to 16384).
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// Camera position.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub eye: Option<Vec3>,
    /// Point the camera looks at.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub target: Option<Vec3>,
    /// Camera up direction.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub up: Option<Vec3>,
    /// Vertical field of view, degrees (0 to 180, exclusive).
    #[arg(long, value_name = "DEG", value_parser = parse_fovy, allow_negative_numbers = true)]
    pub fovy: Option<f32>,
    /// Near plane distance (> 0).
    #[arg(long, value_name = "N", value_parser = parse_positive, allow_negative_numbers = true)]
    pub near: Option<f32>,
    /// Far plane distance (> near).
    #[arg(long, value_name = "F", value_parser = parse_positive, allow_negative_numbers = true)]
    pub far: Option<f32>,
    /// Eta = n_outside / n_object for every object (chromatic: EtaG, with EtaR, EtaB 0.02 either side).
    #[arg(long, value_name = "E", value_parser = parse_positive, allow_negative_numbers = true)]
    pub eta: Option<f32>,
    /// EtaR, EtaG, EtaB of the chromatic shader.
    #[arg(long, value_name = "R,G,B", value_parser = parse_eta_rgb, allow_negative_numbers = true)]
    pub eta_rgb: Option<[f32; 3]>,
    /// Schlick's exponent (FresnelPower, >= 0).
    #[arg(long, value_name = "P", value_parser = parse_non_negative, allow_negative_numbers = true)]
    pub fresnel_power: Option<f32>,
    /// Samples per pixel: 1, 4 or 8 (multisampling: coverage and depth per sample, one shading
    /// per pixel, the samples averaged).
    #[arg(long, value_name = "N", value_parser = parse_samples)]
    pub samples: Option<usize>,
    /// Seamless cube-map filtering (true/false).
    #[arg(long, value_name = "BOOL", value_parser = parse_bool)]
    pub seamless: Option<bool>,
    /// Mipmapped cube-map lookups (true/false): LINEAR_MIPMAP_LINEAR, each 2×2 quad's level
    /// of detail from its lookups' derivatives (multisampled too).
    #[arg(long, value_name = "BOOL", value_parser = parse_bool)]
    pub mipmaps: Option<bool>,
    /// Texture arithmetic: exact (the default), mesa-float (Mesa's float path) or fixed8 (8.8
    /// fixed point); `compare` picks the backend's own unless this is given.
    #[arg(long, value_name = "MODEL", value_parser = parse_filter_model)]
    pub filter_model: Option<FilterModel>,
    /// Blend arithmetic on RGBA8: float (the default) or unorm8 (8-bit integers, as Mesa's
    /// drivers); `compare` picks the peer's own unless this is given.
    #[arg(long, value_name = "ARITHMETIC", value_parser = parse_blend_arithmetic)]
    pub blend_arithmetic: Option<BlendArithmetic>,
    /// Interpolation arithmetic: exact (the default), llvmpipe (Mesa's llvmpipe and lavapipe)
    /// or llvmpipe-last-vertex (the same with GL's provoking-vertex order); `compare` picks
    /// the peer's own unless this is given.
    #[arg(long, value_name = "MODEL", value_parser = parse_interpolation)]
    pub interpolation: Option<Interpolation>,
    /// The rule for pixel centres on an edge: gl or vulkan.
    #[arg(long, value_name = "RULE", value_parser = parse_fill_rule)]
    pub fill_rule: Option<FillRule>,
    /// Face culling for every object: back, front or none.
    #[arg(long, value_name = "MODE", value_parser = parse_cull)]
    pub cull: Option<CullMode>,
    /// Clear colour (replaces a sky box background), components 0 to 1.
    #[arg(long, value_name = "R,G,B,A", value_parser = parse_vec4, allow_negative_numbers = true)]
    pub clear: Option<Vec4>,
    /// Shade every object per fragment instead of per vertex.
    #[arg(long)]
    pub per_fragment: bool,
    /// Interpolate the varyings as GLSL's `centroid` qualifier does: multisampled, at the first
    /// covered sample where the pixel centre is outside the triangle.
    #[arg(long)]
    pub centroid: bool,
    /// Worker threads, 1 to 1024 (the image is the same for any count).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=MAX_THREADS as i64))]
    pub threads: Option<u32>,
}

/// `--vertex-arithmetic`'s value.
fn parse_vertex_arithmetic(s: &str) -> Result<VertexArithmetic, String> {
    VertexArithmetic::ALL
        .into_iter()
        .find(|a| a.name() == s)
        .ok_or_else(|| format!("{s:?}: expected exact, lavapipe or llvmpipe-gl"))
}
