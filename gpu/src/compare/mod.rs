//! The pixel-diff oracle for whole scenes: the same prepared scene on the CPU pipeline and on
//! wgpu (or any other [`Peer`]), compared, and the worst pixels explained (by prism-scene's
//! tracer, [`trace_pixel`]).
//!
//! Like is compared with like, and the report says how: the CPU side samples cube maps with the
//! peer's seams ([`Peer::seamless`]: Vulkan's always are; wgpu's desktop-GL backend never
//! enables them; the GLSL peer follows the scene) and a model of its driver's texture arithmetic
//! ([`Peer::filter_model`]), blends in its arithmetic ([`Peer::blend_arithmetic`]), and uses its
//! fill rule (the Vulkan top-left rule for both wgpu backends, established by comparing coverage
//! with both rules). Coverage comes from both rasterizers (an object-id buffer on each side, and
//! the triangle of each pixel where the peer reports it), not from colours.
//!
//! ```no_run
//! use prism_gpu::compare::{CompareOptions, compare_scene};
//! use prism_gpu::{Backend, GpuRenderer};
//! let scene = prism_scene::Scene::builtin();
//! let prepared = prism_scene::render::prepare(&scene).unwrap();
//! let gpu = GpuRenderer::new(Backend::Vulkan).unwrap();
//! let c = compare_scene(&prepared, &gpu, &scene.tolerance, &CompareOptions::default()).unwrap();
//! println!("{}", c.report);
//! assert!(c.report.passed());
//! ```

mod conditioning;
mod gpu_scene;
mod peer;
mod vertices;

use std::path::Path;

use serde::Serialize;

pub use gpu_scene::{GpuObject, PLAIN_WGSL, SKY_WGSL, Unsupported, frame, gpu_objects};
pub use peer::{Peer, driver_arithmetic, driver_interpolation, measured_fill_rule};
pub use vertices::{ComponentDiff, DrawVertices, compare_vertices, ulps_apart};

use crate::{GpuError, GpuRenderer};
use prism::framebuffer::ColorFormat;
use prism::state::{BlendArithmetic, FillRule, Interpolation};
use prism::texture::FilterModel;
use prism_oracle::{self, CompareError, CoverageImage, Options, Report, Rgba8Image, Tolerance};
use prism_scene::render::{
    PreparedScene, RenderError, RenderOptions, VertexOutputs, render_with, render_with_vertices,
};
use prism_scene::trace::{TracedFragment, trace_pixel};
use prism_shaders::arithmetic::VertexArithmetic;

use conditioning::{steps_apart, with_varyings_ulps};

/// How to compare.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompareOptions {
    /// The CPU's fill rule; `None` uses the one the backend was measured to use.
    pub fill_rule: Option<FillRule>,
    /// How many of the worst pixels to explain stage by stage.
    pub explain: usize,
    /// CPU threads (`None`: rayon's default).
    pub threads: Option<usize>,
    /// The CPU's texture arithmetic; `None` uses the one that models the adapter
    /// ([`GpuRenderer::filter_model`]).
    pub filter_model: Option<FilterModel>,
    /// The CPU's blend arithmetic; `None` uses the peer's ([`Peer::blend_arithmetic`]).
    pub blend_arithmetic: Option<BlendArithmetic>,
    /// The CPU's interpolation arithmetic; `None` uses the peer's ([`Peer::interpolation`]).
    pub interpolation: Option<Interpolation>,
    /// The arithmetic of the CPU's vertex stages; `None` uses the peer's
    /// ([`Peer::vertex_arithmetic`]).
    pub vertex_arithmetic: Option<VertexArithmetic>,
    /// The CPU draws from the peer's vertex outputs ([`Peer::vertex_outputs`]) instead of its
    /// own vertex stage, so that what is left apart is the later stages'. No pixel is
    /// explained then (a trace runs the CPU's own vertex stage).
    pub peer_vertices: bool,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            fill_rule: None,
            explain: 3,
            threads: None,
            filter_model: None,
            blend_arithmetic: None,
            interpolation: None,
            vertex_arithmetic: None,
            peer_vertices: false,
        }
    }
}

/// One explained pixel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PixelExplanation {
    /// Image x (top row first, as in the PNGs and the report).
    pub x: u32,
    /// Image y (top row first).
    pub y: u32,
    /// The CPU's pixel.
    pub cpu: [u8; 4],
    /// The GPU's pixel.
    pub gpu: [u8; 4],
    /// The triangle (index in its draw) each side kept here, `[cpu, gpu]`, where both cover
    /// the pixel with the same object and the adapter reports triangles.
    pub triangles: Option<[u32; 2]>,
    /// What the CPU pipeline did there, fragment by fragment.
    pub fragments: Vec<TracedFragment>,
    /// How far (in steps, the largest over the channels) the CPU's pixel moves when every
    /// vertex's varyings move one ulp up, and one down ([`State::varyings_ulps`]): the
    /// pixel's sensitivity to the vertex stage's last bit, which drivers round their own way.
    ///
    /// [`State::varyings_ulps`]: prism::state::State::varyings_ulps
    pub conditioning: [u8; 2],
}

/// A scene compared on both sides.
#[derive(Clone, Debug, Serialize)]
pub struct SceneComparison {
    /// The scene's name.
    pub scene: String,
    /// The peer's name: `vulkan`, `gl`, ...
    pub backend: &'static str,
    /// The peer's adapter or driver (name, driver, backend).
    pub adapter: String,
    /// The cube-map mode each side used.
    pub cube_maps: CubeMapModes,
    /// The CPU's fill rule.
    pub fill_rule: &'static str,
    /// The CPU's interpolation arithmetic.
    pub interpolation: &'static str,
    /// The arithmetic of the CPU's vertex stages.
    pub vertex_arithmetic: &'static str,
    /// The measurements and the tolerance verdict.
    pub report: Report,
    /// The worst pixels, explained.
    pub explanations: Vec<PixelExplanation>,
    /// The CPU image.
    #[serde(skip)]
    pub cpu: Rgba8Image,
    /// The GPU image.
    #[serde(skip)]
    pub gpu: Rgba8Image,
    /// The CPU coverage.
    #[serde(skip)]
    pub cpu_coverage: CoverageImage,
    /// The GPU coverage.
    #[serde(skip)]
    pub gpu_coverage: CoverageImage,
}

/// The cube-map filtering each side used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct CubeMapModes {
    /// `seamless` or `clamped per face`: the peer's mode.
    pub cpu: &'static str,
    /// `seamless` (Vulkan, OpenGL ES, the GLSL peer when the scene asks) or `clamped per face`
    /// (wgpu on a desktop-GL context, the GLSL peer by GL's default).
    pub gpu: &'static str,
    /// `linear` or `nearest`, both sides.
    pub filter: &'static str,
    /// The CPU's texture arithmetic: `exact`, `mesa-float` or `fixed8`.
    pub model: &'static str,
}

/// Why a comparison could not be made.
#[derive(Debug)]
pub enum CompareSceneError {
    /// The CPU render.
    Render(RenderError),
    /// The scene uses something the wgpu backend cannot draw the same way.
    Unsupported(Unsupported),
    /// The GPU render.
    Gpu(GpuError),
    /// Another peer's render (its name, and what failed).
    Peer(&'static str, String),
    /// The images.
    Compare(CompareError),
}

impl std::fmt::Display for CompareSceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CompareSceneError::Render(e) => write!(f, "CPU render: {e}"),
            CompareSceneError::Unsupported(e) => e.fmt(f),
            CompareSceneError::Gpu(e) => write!(f, "GPU render: {e}"),
            CompareSceneError::Peer(name, e) => write!(f, "{name} render: {e}"),
            CompareSceneError::Compare(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for CompareSceneError {}

/// Renders `p` on the CPU and on `gpu`, compares them under `tolerance`, and explains the worst
/// pixels.
pub fn compare_scene(
    p: &PreparedScene,
    gpu: &GpuRenderer,
    tolerance: &Tolerance,
    options: &CompareOptions,
) -> Result<SceneComparison, CompareSceneError> {
    compare_with_peer(p, gpu, tolerance, options)
}

/// [`compare_scene`] against any [`Peer`].
pub fn compare_with_peer(
    p: &PreparedScene,
    peer: &dyn Peer,
    tolerance: &Tolerance,
    options: &CompareOptions,
) -> Result<SceneComparison, CompareSceneError> {
    let rule = options.fill_rule.unwrap_or_else(|| peer.fill_rule());
    // The CPU side of the comparison: the scene as the peer draws it, its cube maps sampled
    // with the peer's seams and a model of its driver's texture arithmetic.
    let seamless = peer.seamless(p.seamless);
    let mut p = like_the_peer(p, rule, seamless);
    p.filter_model = options.filter_model.unwrap_or_else(|| peer.filter_model(seamless));
    let arithmetic = options.blend_arithmetic.unwrap_or_else(|| peer.blend_arithmetic());
    let interpolation = options.interpolation.unwrap_or_else(|| peer.interpolation());
    p.vertex_arithmetic = options.vertex_arithmetic.unwrap_or_else(|| peer.vertex_arithmetic());
    for state in p.states_mut() {
        state.interpolation = interpolation;
    }
    for o in &mut p.objects {
        if let Some(b) = &mut o.state.blend {
            b.arithmetic = arithmetic;
        }
    }
    let render_options = RenderOptions {
        threads: options.threads,
        format: ColorFormat::Rgba8Unorm,
        coverage: true,
        ..RenderOptions::default()
    };
    let peer_vertices = options.peer_vertices.then(|| peer.vertex_outputs(&p)).transpose()?;
    let (cpu, cpu_coverage) = render_cpu(&p, &render_options, peer_vertices.as_deref())?;
    let (gpu_image, gpu_coverage) = peer.render(&p)?;
    let explain = if peer_vertices.is_some() { 0 } else { options.explain };
    let report = measure((&cpu, &cpu_coverage), (&gpu_image, &gpu_coverage), tolerance, explain)?;
    let explanations = explain_worst(&p, &render_options, &report, (&cpu_coverage, &gpu_coverage), explain)?;
    Ok(SceneComparison {
        scene: p.scene.name.clone(),
        backend: peer.name(),
        adapter: peer.adapter_info(),
        cube_maps: cube_map_modes(&p),
        fill_rule: match rule {
            FillRule::Vulkan => "vulkan",
            FillRule::Gl => "gl",
        },
        interpolation: interpolation.name(),
        vertex_arithmetic: p.vertex_arithmetic.name(),
        report,
        explanations,
        cpu,
        gpu: gpu_image,
        cpu_coverage,
        gpu_coverage,
    })
}

/// The CPU side: `p` through prism's pipeline (from `vertices`, the peer's vertex outputs,
/// where given), its RGBA8 image and its coverage, top row first.
fn render_cpu(
    p: &PreparedScene,
    options: &RenderOptions,
    vertices: Option<&[VertexOutputs]>,
) -> Result<(Rgba8Image, CoverageImage), CompareSceneError> {
    let pipeline = prism_scene::render::pipeline(options.threads).map_err(CompareSceneError::Render)?;
    let cpu = match vertices {
        Some(v) => render_with_vertices(&pipeline, p, options, v),
        None => render_with(&pipeline, p, options),
    };
    Ok(cpu.map_err(CompareSceneError::Render)?.oracle_images())
}

/// The GPU side: `p` as a wgpu frame on `gpu`, its image and its coverage, with the sky's id
/// read as background (the CPU draws the sky before it keeps coverage).
fn render_gpu(p: &PreparedScene, gpu: &GpuRenderer) -> Result<(Rgba8Image, CoverageImage), CompareSceneError> {
    let objects = gpu_objects(p).map_err(CompareSceneError::Unsupported)?;
    let image = gpu.render(&frame(p, &objects)).map_err(CompareSceneError::Gpu)?;
    let sky_id = p.sky.map(|s| s.state.object_id.wrapping_add(1));
    let without_sky =
        |ids: &[u32]| -> Vec<u32> { ids.iter().map(|&id| if Some(id) == sky_id { 0 } else { id }).collect() };
    let ids = without_sky(&image.coverage);
    let primitives = match image.primitives.len() == ids.len() {
        true => ids
            .iter()
            .zip(&image.primitives)
            .map(|(&id, &p)| if id == 0 { 0 } else { p })
            .collect(),
        false => Vec::new(),
    };
    let coverage = CoverageImage {
        width: image.width,
        height: image.height,
        ids,
        primitives,
        samples: without_sky(&image.sample_coverage),
    };
    let image = Rgba8Image {
        width: image.width,
        height: image.height,
        data: image.rgba8,
    };
    Ok((image, coverage))
}

/// The oracle's report on both sides' colours and coverage under `tolerance`, keeping at
/// least 16 worst pixels (and at least the `explain` to be explained).
fn measure(
    cpu: (&Rgba8Image, &CoverageImage),
    gpu: (&Rgba8Image, &CoverageImage),
    tolerance: &Tolerance,
    explain: usize,
) -> Result<Report, CompareSceneError> {
    let oracle_options = Options {
        worst: explain.max(16),
        ..Options::default()
    };
    prism_oracle::compare_with(cpu.0, gpu.0, Some((cpu.1, gpu.1)), tolerance, &oracle_options)
        .map_err(CompareSceneError::Compare)
}

/// The first `explain` of the report's worst pixels that differ at all, each explained
/// fragment by fragment on the CPU.
fn explain_worst(
    p: &PreparedScene,
    render_options: &RenderOptions,
    report: &Report,
    (cpu, gpu): (&CoverageImage, &CoverageImage),
    explain: usize,
) -> Result<Vec<PixelExplanation>, CompareSceneError> {
    let triangles = |x: u32, y: u32| {
        let i = (y * cpu.width + x) as usize;
        let same_object = cpu.ids.get(i).is_some_and(|&id| id != 0 && Some(&id) == gpu.ids.get(i));
        let (&a, &b) = (cpu.primitives.get(i)?, gpu.primitives.get(i)?);
        same_object.then_some([a, b])
    };
    let worst: Vec<_> = report.worst.iter().filter(|w| w.diff > 0).take(explain).collect();
    if worst.is_empty() {
        return Ok(Vec::new());
    }
    let nudged = |ulps| render_cpu(&with_varyings_ulps(p, ulps), render_options, None).map(|(image, _)| image);
    let (up, down) = (nudged(1)?, nudged(-1)?);
    let mut explanations = Vec::new();
    for w in worst {
        // The report's rows are top row first; GL's window origin is the lower left.
        let window = (w.x, p.height - 1 - w.y);
        let (_, fragments) = trace_pixel(p, render_options, window).map_err(CompareSceneError::Render)?;
        explanations.push(PixelExplanation {
            x: w.x,
            y: w.y,
            cpu: w.a,
            triangles: triangles(w.x, w.y),
            gpu: w.b,
            fragments,
            conditioning: [&up, &down].map(|image| steps_apart(image, (w.x, w.y), w.a)),
        });
    }
    Ok(explanations)
}

/// Both sides sample as the peer does; the filter is the scene's, the CPU's arithmetic the one
/// chosen.
fn cube_map_modes(p: &PreparedScene) -> CubeMapModes {
    let seams = if p.seamless { "seamless" } else { "clamped per face" };
    CubeMapModes {
        cpu: seams,
        gpu: seams,
        filter: if p.filter == prism::texture::Filter::Linear {
            "linear"
        } else {
            "nearest"
        },
        model: p.filter_model.name(),
    }
}

/// The scene as a [`Peer`] will draw it: its fill `rule`, and cube maps `seamless` or not as
/// the peer samples them ([`Peer::seamless`]). [`compare_with_peer`] renders this on the CPU.
pub fn like_the_peer(p: &PreparedScene, rule: FillRule, seamless: bool) -> PreparedScene {
    let mut p = p.clone();
    p.seamless = seamless;
    for state in p.states_mut() {
        state.fill_rule = rule;
    }
    p
}

impl SceneComparison {
    /// Writes `cpu.png`, `gpu.png`, the amplified difference, the FLIP heatmap and the coverage
    /// difference into `dir` (which must exist), each atomically.
    pub fn write_images(&self, dir: &Path) -> Result<Vec<std::path::PathBuf>, String> {
        let mut written = Vec::new();
        for (name, img) in [("cpu.png", &self.cpu), ("gpu.png", &self.gpu)] {
            let path = dir.join(name);
            let buffer = image::RgbaImage::from_raw(img.width, img.height, img.data.clone())
                .ok_or("image buffer has the wrong size")?;
            prism::output::write_atomically(&path, |tmp| buffer.save_with_format(tmp, image::ImageFormat::Png))
                .map_err(|e| format!("{}: {e}", path.display()))?;
            written.push(path);
        }
        let diff = prism_oracle::write_diff_images(
            dir,
            "diff",
            &self.cpu,
            &self.gpu,
            Some((&self.cpu_coverage, &self.gpu_coverage)),
        )
        .map_err(|e| e.to_string())?;
        written.push(diff.difference);
        written.push(diff.flip);
        written.extend(diff.coverage);
        Ok(written)
    }

    /// The stable JSON form (documented in the README): the report's fields under `report`.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}

impl std::fmt::Display for SceneComparison {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "scene {} · backend {} · adapter {}",
            self.scene, self.backend, self.adapter
        )?;
        writeln!(
            f,
            "cube maps: CPU {}, GPU {} ({} filtering); CPU texture arithmetic {}; CPU fill rule {}; CPU interpolation {}; CPU vertex arithmetic {}",
            self.cube_maps.cpu,
            self.cube_maps.gpu,
            self.cube_maps.filter,
            self.cube_maps.model,
            self.fill_rule,
            self.interpolation,
            self.vertex_arithmetic
        )?;
        write!(f, "{}", self.report)?;
        for e in &self.explanations {
            write!(f, "\n{e}")?;
        }
        Ok(())
    }
}

impl std::fmt::Display for PixelExplanation {
    /// The pixel, both sides' colours, the triangles each kept, and the CPU's fragments.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let e = self;
        writeln!(
            f,
            "pixel ({}, {}) (image coordinates, top row first): CPU {:?} GPU {:?}",
            e.x, e.y, e.cpu, e.gpu
        )?;
        match e.triangles {
            Some([a, b]) if a != b => writeln!(
                f,
                "    the two sides kept different triangles of the same object: CPU {a}, GPU {b} (geometry, not colour)"
            )?,
            Some([a, _]) => writeln!(f, "    both sides kept triangle {a}")?,
            None => {}
        }
        if e.fragments.is_empty() {
            writeln!(f, "    no CPU fragment here: the CPU shows the clear colour")?;
        }
        writeln!(f, "    {}", e.conditioning_text())?;
        for fr in &e.fragments {
            writeln!(f, "{fr}")?;
        }
        Ok(())
    }
}
