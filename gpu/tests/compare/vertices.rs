//! The adapter's vertex stage, captured (`prism compare --vertices`, `--peer-vertices`): its
//! WGSL vertex functions run as a compute shader on lavapipe, compared with the CPU's and fed
//! to the CPU's later stages.

use prism_gpu::Backend;
use prism_gpu::compare::{CompareOptions, compare_scene, compare_vertices};
use prism_scene::Scene;
use prism_scene::render::prepare;
use prism_shaders::arithmetic::VertexArithmetic;

use super::{opted_out, renderer, scenes};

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
