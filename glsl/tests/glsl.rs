//! The slides' GLSL on desktop OpenGL (llvmpipe without a GPU) against the CPU pipeline.
//!
//! These run wherever Mesa's EGL is installed (`scripts/install-gpu-deps.sh`); a machine where
//! EGL does not open fails them with the reason, it does not skip them.

use std::path::Path;
use std::sync::Arc;

use glam::Vec3;
use prism::framebuffer::ColorFormat;
use prism::mesh::{Mesh, Vertex};
use prism::state::{DepthState, FillRule, Interpolation, State};
use prism_glsl::{GlslError, GlslRenderer, MEASURED_FILL_RULE};
use prism_oracle::{CoverageImage, Options, Report, Rgba8Image};
use prism_scene::Scene;
use prism_scene::render::{PreparedScene, RenderOptions, prepare, render_with};
use prism_shaders::Transforms;

fn renderer() -> GlslRenderer {
    GlslRenderer::new().unwrap_or_else(|e| panic!("the GLSL backend needs EGL with desktop OpenGL: {e}"))
}

/// `assets/scenes/NAME.toml` prepared at `size`², in cube-map mode `seamless`, with the fill
/// rule of GL drawing into a framebuffer object.
fn scene(name: &str, size: u32, seamless: bool) -> PreparedScene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/scenes/{name}.toml"));
    let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut p = prepare(&scene).expect("the scene prepares");
    p.set_size(size, size).expect("a small size");
    p.seamless = seamless;
    for o in &mut p.objects {
        o.state.fill_rule = MEASURED_FILL_RULE;
    }
    p
}

/// The CPU's image and coverage of `p`, top row first.
fn cpu(p: &PreparedScene) -> (Rgba8Image, CoverageImage) {
    let options = RenderOptions {
        format: ColorFormat::Rgba8Unorm,
        coverage: true,
        ..RenderOptions::default()
    };
    let pipeline = prism_scene::render::pipeline(None).expect("a pipeline");
    let frame = render_with(&pipeline, p, &options).expect("the CPU renders");
    let (image, coverage) = frame.oracle_images();
    assert!(!coverage.ids.is_empty(), "coverage was kept");
    (image, coverage)
}

/// The CPU against the GLSL backend on `p`, under the scene's tolerance.
fn compare(glsl: &GlslRenderer, p: &PreparedScene) -> Report {
    let (image, coverage) = cpu(p);
    let frame = glsl.render(p).unwrap_or_else(|e| panic!("{e}"));
    prism_oracle::compare_with(
        &image,
        &frame.image,
        Some((&coverage, &frame.coverage)),
        &p.scene.tolerance,
        &Options::default(),
    )
    .expect("same-sized images")
}

#[test]
fn the_context_is_desktop_opengl() {
    let info = renderer().info();
    assert!(info.contains("OpenGL"), "{info}");
    assert!(!info.contains("OpenGL ES"), "{info}");
}

#[test]
fn chromatic_as_written_matches_the_cpu_in_both_cube_map_modes() {
    let glsl = renderer();
    for seamless in [true, false] {
        let report = compare(&glsl, &scene("chromatic", 64, seamless));
        let coverage = report.coverage.as_ref().expect("coverage compared");
        println!("chromatic 64², seamless {seamless}: {report}");
        assert_eq!(coverage.mismatches, 0, "seamless {seamless}: {report}");
        assert!(report.passed(), "seamless {seamless}: {report}");
    }
}

#[test]
fn fresnel_as_written_matches_the_cpu() {
    let glsl = renderer();
    let report = compare(&glsl, &scene("fresnel", 64, false));
    assert_eq!(report.coverage.as_ref().map(|c| c.mismatches), Some(0), "{report}");
    assert!(report.passed(), "{report}");
}

/// In llvmpipe's own arithmetic (its interpolation and, seamless, its float texture path), the
/// slides' shaders as written agree to two steps, the silhouettes included: with prism's own
/// interpolation the Fresnel torus's silhouette was over a hundred steps apart.
#[test]
fn the_slides_shaders_match_in_the_drivers_arithmetic() {
    let glsl = renderer();
    for name in ["chromatic", "fresnel"] {
        let mut p = scene(name, 512, true);
        p.filter_model = prism::texture::FilterModel::MesaFloat;
        for o in &mut p.objects {
            o.state.interpolation = Interpolation::Llvmpipe {
                first_vertex_convention: false,
            };
            if let Some(b) = &mut o.state.blend {
                b.arithmetic = prism::state::BlendArithmetic::Unorm8;
            }
        }
        if let Some(sky) = &mut p.sky {
            sky.state.interpolation = p.objects[0].state.interpolation;
            sky.state.fill_rule = MEASURED_FILL_RULE;
        }
        let report = compare(&glsl, &p);
        println!("{name} 512², llvmpipe's arithmetic: {report}");
        assert_eq!(report.coverage.as_ref().map(|c| c.mismatches), Some(0), "{report}");
        assert!(report.channels.max() <= 2, "{name}: {report}");
    }
}

/// How far, in texels of a `size`² face, the lookup along `dir` lands from its face's nearest
/// edge (GL's face selection, §8.13).
fn texels_from_an_edge(dir: Vec3, size: u32) -> f32 {
    let a = dir.abs();
    let (ma, sc, tc) = if a.x >= a.y && a.x >= a.z {
        (a.x, dir.z, dir.y)
    } else if a.y >= a.z {
        (a.y, dir.x, dir.z)
    } else {
        (a.z, dir.x, dir.y)
    };
    let (s, t) = ((sc / ma + 1.0) / 2.0, (tc / ma + 1.0) / 2.0);
    s.min(1.0 - s).min(t).min(1.0 - t) * size as f32
}

#[test]
fn seamless_filtering_changes_the_sky_at_face_edges_only() {
    let glsl = renderer();
    // The sky alone, wide enough (110°) to show the edges of five faces.
    let mut p = scene("chromatic", 128, true);
    let mut camera = p.scene.camera;
    camera.fovy = 110.0;
    p.set_camera(camera).expect("a valid camera");
    p.objects.clear();
    let frame = |seamless| {
        let mut p = p.clone();
        p.seamless = seamless;
        glsl.render(&p).unwrap_or_else(|e| panic!("{e}")).image
    };
    let (on, off) = (frame(true), frame(false));
    let sky = p.sky.expect("the scene has a sky");
    let size = p.environment.size();
    let mut differ = 0;
    for (k, (a, b)) in on.data.chunks_exact(4).zip(off.data.chunks_exact(4)).enumerate() {
        // Mesa filters 8-bit cube maps in 8.8 fixed point without seamless filtering and in
        // f32 with it: one step apart anywhere. More than that is a neighbouring face's texel.
        let step = a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
        if step <= 1 {
            continue;
        }
        differ += 1;
        let (x, y) = ((k as u32 % p.width) as f32 + 0.5, (k as u32 / p.width) as f32 + 0.5);
        let ndc = glam::Vec2::new(2.0 * x / p.width as f32 - 1.0, 1.0 - 2.0 * y / p.height as f32);
        let d = texels_from_an_edge(sky.ray(ndc), size);
        // Only a lookup within half a texel of an edge reads the neighbouring face.
        assert!(d <= 0.5 + 1e-3, "pixel {k}: {d} texels from the edge, {a:?} vs {b:?}");
    }
    assert!(
        differ > 0,
        "TEXTURE_CUBE_MAP_SEAMLESS changed no pixel by more than a step"
    );
    println!("{differ} sky pixels differ by more than a step between the modes, all at face edges");
}

#[test]
fn a_shader_without_slide_glsl_is_refused_by_name() {
    let glsl = renderer();
    let mut p = scene("chromatic", 16, true);
    p.objects[0].per_fragment = true;
    match glsl.render(&p) {
        Err(GlslError::Unsupported(m)) => assert!(m.contains("glass sphere"), "{m}"),
        other => panic!("expected a refusal, got {other:?}"),
    }
}

/// A 64² scene whose one object is a grid of quads with edges exactly through pixel centres
/// (identity matrices: the positions are NDC), no sky, no culling, no depth test.
fn centre_grid(rule: FillRule) -> PreparedScene {
    const GRID: u32 = 64;
    let ndc = |px: f64| (2.0 * px / f64::from(GRID) - 1.0) as f32;
    let lines: Vec<f32> = (0..8).map(|k| ndc(4.5 + 8.0 * f64::from(k))).collect();
    let mut vertices = Vec::new();
    for y in &lines {
        for x in &lines {
            vertices.push(Vertex {
                position: Vec3::new(*x, *y, 0.0),
                normal: Vec3::Z,
            });
        }
    }
    let mut indices = Vec::new();
    for j in 0..7u32 {
        for i in 0..7u32 {
            let (a, b, c, d) = (j * 8 + i, j * 8 + i + 1, (j + 1) * 8 + i + 1, (j + 1) * 8 + i);
            indices.extend([a, b, c, a, c, d]);
        }
    }
    let mut p = scene("chromatic", GRID, true);
    p.sky = None;
    let o = &mut p.objects[0];
    o.mesh = Arc::new(Mesh { vertices, indices });
    o.transforms = Transforms::default();
    o.state = State {
        fill_rule: rule,
        depth: DepthState::DISABLED,
        ..o.state
    };
    p
}

/// Which edge rule GL uses drawing into a framebuffer object is measured, not assumed: on the
/// grid, the measured rule gives no coverage mismatch and the other one does.
#[test]
fn the_fill_rule_of_gl_into_a_framebuffer_object_is_established_by_comparison() {
    let glsl = renderer();
    let gl_coverage = glsl
        .render(&centre_grid(MEASURED_FILL_RULE))
        .unwrap_or_else(|e| panic!("{e}"))
        .coverage;
    let mismatches = |rule| {
        let (_, cpu) = cpu(&centre_grid(rule));
        cpu.ids.iter().zip(&gl_coverage.ids).filter(|(a, b)| a != b).count()
    };
    let (gl, vulkan) = (mismatches(FillRule::Gl), mismatches(FillRule::Vulkan));
    println!("coverage mismatches with the GL rule {gl}, with the Vulkan rule {vulkan}");
    assert_eq!(MEASURED_FILL_RULE, FillRule::Gl);
    assert_eq!(gl, 0, "with the GL rule");
    assert!(vulkan > 0, "the Vulkan rule must differ on edges through pixel centres");
}
