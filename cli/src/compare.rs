//! `prism compare`: the scene rendered on the CPU and on a peer (wgpu on lavapipe or llvmpipe
//! without a GPU, or the slides' GLSL on desktop OpenGL), the report printed with the worst
//! pixels explained stage by stage, and the images and JSON report written when asked
//! (docs/oracle.md). Exit status 1 when a tolerance of the scene is exceeded.

use std::path::Path;

use prism::output::write_atomically;
use prism::state::{BlendArithmetic, FillRule, Interpolation};
use prism::texture::FilterModel;
use prism_glsl::GlslRenderer;
use prism_gpu::compare::{
    CompareOptions, CompareSceneError, Peer, SceneComparison, compare_with_peer, driver_arithmetic,
    driver_interpolation,
};
use prism_oracle::{CoverageImage, Rgba8Image};
use prism_scene::render::PreparedScene;

use crate::CliResult;
use crate::args::{CompareArgs, CompareBackend};
use crate::scene_input::load_prepared;

/// The GLSL backend as a comparison peer: GL cube maps follow the scene's `seamless`.
pub(crate) struct GlslPeer(pub(crate) GlslRenderer);

impl Peer for GlslPeer {
    fn name(&self) -> &'static str {
        "glsl"
    }

    fn adapter_info(&self) -> String {
        self.0.info()
    }

    fn fill_rule(&self) -> FillRule {
        prism_glsl::MEASURED_FILL_RULE
    }

    fn seamless(&self, scene_seamless: bool) -> bool {
        scene_seamless
    }

    fn blend_arithmetic(&self) -> BlendArithmetic {
        driver_arithmetic(&self.0.info(), true).1
    }

    fn filter_model(&self, seamless: bool) -> FilterModel {
        driver_arithmetic(&self.0.info(), seamless).0
    }

    /// GL's default provoking-vertex convention: the last vertex.
    fn interpolation(&self) -> Interpolation {
        driver_interpolation(&self.0.info(), false)
    }

    fn render(&self, p: &PreparedScene) -> Result<(Rgba8Image, CoverageImage), CompareSceneError> {
        let frame = self
            .0
            .render(p)
            .map_err(|e| CompareSceneError::Peer("GLSL", e.to_string()))?;
        Ok((frame.image, frame.coverage))
    }
}

/// `prism compare`: exit status 1 when a tolerance of the scene is exceeded.
pub fn compare_command(a: CompareArgs) -> CliResult<()> {
    if a.all {
        if a.json.is_some() || a.out.is_some() || a.html.is_some() {
            return Err("command line: --all prints one table; it takes no --json, --out or --html".into());
        }
        return crate::compare_all::compare_all_command(&a);
    }
    let prepared = load_prepared(a.scene.as_deref(), &a.overrides)?;
    if a.vertices {
        return compare_vertices_command(&a, &prepared);
    }
    let peer: Box<dyn Peer> = match a.backend {
        CompareBackend::Wgpu(backend) => Box::new(prism_gpu::GpuRenderer::new(crate::wgpu_backend(backend))?),
        CompareBackend::Glsl => Box::new(GlslPeer(GlslRenderer::new()?)),
    };
    let c = compare_with_peer(&prepared, peer.as_ref(), &prepared.scene.tolerance, &options(&a))?;
    print!("{c}");
    if let Some(dir) = &a.out {
        write_images(&c, dir)?;
    }
    if let Some(path) = &a.json {
        write_json(&c, path)?;
    }
    if let Some(dir) = &a.html {
        let page = crate::html::write_compare_page(&c, dir)?;
        println!("wrote {}", page.display());
    }
    if c.report.passed() {
        Ok(())
    } else {
        Err(format!(
            "{}: the CPU and GPU images differ beyond the scene's tolerance",
            c.scene
        )
        .into())
    }
}

/// `prism compare --vertices`: the vertex stage of every draw on both sides, and which outputs
/// are apart (docs/oracle.md).
fn compare_vertices_command(a: &CompareArgs, prepared: &PreparedScene) -> CliResult<()> {
    if a.json.is_some() || a.out.is_some() || a.html.is_some() {
        return Err("command line: --vertices prints its table; it takes no --json, --out or --html".into());
    }
    let CompareBackend::Wgpu(backend) = a.backend else {
        return Err("command line: --vertices compares with a wgpu backend (vulkan or gl), not glsl".into());
    };
    let gpu = prism_gpu::GpuRenderer::new(crate::wgpu_backend(backend))?;
    let mut prepared = prepared.clone();
    prepared.vertex_arithmetic = a
        .vertex_arithmetic
        .unwrap_or_else(|| prism_gpu::compare::Peer::vertex_arithmetic(&gpu));
    let draws = prism_gpu::compare::compare_vertices(&prepared, &gpu)?;
    println!(
        "vertex stage of {}: the CPU's closures in {} arithmetic against {} (its WGSL run as a compute shader), bit for bit",
        prepared.scene.name,
        prepared.vertex_arithmetic.name(),
        gpu.adapter_info()
    );
    for d in &draws {
        print!("{d}");
    }
    Ok(())
}

/// The comparison the command line asks for.
pub(crate) fn options(a: &CompareArgs) -> CompareOptions {
    CompareOptions {
        fill_rule: a.cpu_fill_rule,
        explain: a.explain as usize,
        threads: a.overrides.threads.map(|t| t as usize),
        filter_model: a.overrides.filter_model,
        blend_arithmetic: a.overrides.blend_arithmetic,
        interpolation: a.overrides.interpolation,
        vertex_arithmetic: a.vertex_arithmetic,
        peer_vertices: a.peer_vertices,
    }
}

/// `--out DIR`: the CPU, GPU and difference images, into `DIR` (created if missing).
fn write_images(c: &SceneComparison, dir: &Path) -> CliResult<()> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for path in c.write_images(dir)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// `--json REPORT.json`: the report as JSON, written atomically.
fn write_json(c: &SceneComparison, path: &Path) -> CliResult<()> {
    write_atomically(path, |tmp| std::fs::write(tmp, c.to_json()))
        .map_err(|e: std::io::Error| format!("{}: {e}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}
