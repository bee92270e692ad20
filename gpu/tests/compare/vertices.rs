//! The adapter's vertex stage, captured (`prism compare --vertices`, `--peer-vertices`): its
//! WGSL vertex functions run as a compute shader on lavapipe and on wgpu's GL backend,
//! compared with the CPU's and fed to the CPU's later stages.

use prism_gpu::Backend;
use prism_gpu::compare::{CompareOptions, compare_scene, compare_vertices};
use prism_scene::Scene;
use prism_scene::render::prepare;
use prism_shaders::arithmetic::VertexArithmetic;

use super::{opted_out, renderer, scenes, toml_files};

/// Every draw of every lecture scene is captured in the CPU's shape, and the sky's outputs
/// agree bit for bit (its arithmetic has no rounding to disagree on); in the lavapipe
/// arithmetic every draw's do (`position.z` aside, by design), in prism's fresnel's do not.
/// From the captured
/// outputs the CPU draws the scenes shaded per vertex (chromatic, fresnel, transparency)
/// exactly as lavapipe does, every pixel; the others within a step, coverage everywhere the
/// same. So what is apart in the ordinary comparison, up to 7 steps, is the vertex stage's
/// arithmetic alone.
#[test]
fn with_the_peers_vertex_stage_the_cpu_draws_the_peers_image() {
    if opted_out() {
        return;
    }
    let gpu = renderer(Backend::Vulkan);
    for path in scenes() {
        let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        (scene.width, scene.height) = (256, 256);
        let prepared = prepare(&scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let name = &scene.name;
        let draws = compare_vertices(&prepared, gpu).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!draws.is_empty(), "{name}");
        for d in &draws {
            assert!(d.note.is_none() && !d.components.is_empty(), "{name}: {d}");
            assert!(d.vertices_apart <= d.vertices, "{name}: {d}");
            if d.draw == "sky" {
                assert_eq!(d.vertices_apart, 0, "{name}: {d}");
            }
        }
        // In the arithmetic that models lavapipe, every output of every vertex is lavapipe's.
        let mut modelled = prepared.clone();
        modelled.vertex_arithmetic = VertexArithmetic::Lavapipe;
        for d in compare_vertices(&modelled, gpu).unwrap_or_else(|e| panic!("{name}: {e}")) {
            assert_eq!(d.vertices_apart, 0, "{name}: {d}");
        }
        // In prism's own, the glass scenes' are apart.
        if name == "fresnel" {
            assert!(draws.iter().any(|d| d.vertices_apart > 100), "{name}");
        }
        let options = CompareOptions {
            explain: 0,
            peer_vertices: true,
            vertex_arithmetic: Some(VertexArithmetic::Exact),
            ..CompareOptions::default()
        };
        let c = compare_scene(&prepared, gpu, &scene.tolerance, &options).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.report.coverage.as_ref().unwrap().mismatches, 0, "{name}");
        assert!(c.report.channels.max() <= 1, "{name}: {}", c.report);
        if ["chromatic", "fresnel", "transparency"].contains(&name.as_str()) {
            assert_eq!(c.report.identical_pixels, c.report.pixel_count, "{name}: {}", c.report);
        }
    }
}

/// On wgpu's GL backend (llvmpipe compiling naga's GLSL), in the arithmetic that models it
/// (`llvmpipe-gl`, which `compare` picks there), every output of every vertex of every lecture
/// and stress scene is llvmpipe's (`position.z` aside, by design); in prism's own and in
/// lavapipe's the glass scenes' are not. Each image is then the one the CPU draws from
/// llvmpipe's captured vertex outputs, within a step of llvmpipe's.
#[test]
fn in_the_llvmpipe_gl_arithmetic_the_cpu_computes_gls_vertex_outputs() {
    if opted_out() {
        return;
    }
    let gpu = renderer(Backend::Gl);
    let stress = toml_files(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenes/stress"));
    for path in scenes().into_iter().chain(stress) {
        let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        (scene.width, scene.height) = (256, 256);
        let mut prepared = prepare(&scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let name = scene.name.clone();
        for (arithmetic, apart) in [
            (VertexArithmetic::LlvmpipeGl, false),
            (VertexArithmetic::Exact, true),
            (VertexArithmetic::Lavapipe, true),
        ] {
            prepared.vertex_arithmetic = arithmetic;
            let draws = compare_vertices(&prepared, gpu).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(!draws.is_empty(), "{name}");
            let most = draws.iter().map(|d| d.vertices_apart).max().unwrap_or(0);
            if !apart {
                assert_eq!(most, 0, "{name} in {}: {}", arithmetic.name(), draws[0]);
            } else if name == "fresnel" || name == "chromatic" {
                assert!(most > 100, "{name} in {}: {most} vertices apart", arithmetic.name());
            }
        }
        // The prepared scene's own arithmetic (the last tried) is replaced by the peer's.
        let c = compare_scene(&prepared, gpu, &scene.tolerance, &CompareOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(c.vertex_arithmetic, "llvmpipe-gl", "{name}: compare picks the model");
        assert_eq!(c.report.coverage.as_ref().unwrap().mismatches, 0, "{name}");
        // The image is the one the CPU draws from llvmpipe's own vertex outputs: what is
        // left apart is the later stages' (at this size one pixel of fresnel, a step).
        let options = CompareOptions {
            peer_vertices: true,
            ..CompareOptions::default()
        };
        let from_peer =
            compare_scene(&prepared, gpu, &scene.tolerance, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(
            c.report.identical_pixels, from_peer.report.identical_pixels,
            "{name}: {}",
            c.report
        );
        assert_eq!(c.report.channels.max(), from_peer.report.channels.max(), "{name}");
        assert!(c.report.channels.max() <= 1, "{name}: {}", c.report);
    }
}
