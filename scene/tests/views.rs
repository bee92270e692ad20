//! The debug views against the frame they explain: the same pixels covered, the same depths, the
//! same fragment counts, and the optics where the scenes pin them down.

use glam::Vec4;
use prism::framebuffer::Framebuffer;
use prism_scene::Scene;
use prism_scene::render::{self, PreparedScene, PreparedShader, RenderOptions};
use prism_scene::trace::trace_pixel;
use prism_scene::views::{Lookup, View, ViewImage, render_view};

/// The workspace root, where `assets/` is.
const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn prepared(name: &str, size: u32) -> PreparedScene {
    let path = format!("{ROOT}/assets/scenes/{name}.toml");
    let scene = Scene::load(path.as_ref()).unwrap_or_else(|e| panic!("{e}"));
    let mut p = render::prepare(&scene).unwrap();
    p.set_size(size, size).unwrap();
    p
}

/// The view's value at image pixel `(x, row)` (top row first).
fn at(v: &ViewImage, x: u32, row: u32) -> Vec4 {
    v.values[(row * v.width + x) as usize]
}

/// The frame's depth and coverage at image pixel `(x, row)`.
fn frame_at(fb: &Framebuffer, x: u32, row: u32) -> (f32, Option<u32>) {
    let y = fb.height() - 1 - row;
    (fb.depth_at(x, y), fb.coverage_at(x, y))
}

#[test]
fn depth_view_is_the_frames_depth_buffer_on_the_frames_pixels() {
    for scene in ["chromatic", "tir", "fresnel"] {
        let p = prepared(scene, 64);
        assert!(
            p.objects.iter().all(|o| !o.translucent),
            "{scene} has a translucent object"
        );
        let frame = render::render_prepared(
            &p,
            &RenderOptions {
                coverage: true,
                ..Default::default()
            },
        )
        .unwrap();
        let view = render_view(&p, View::Depth).unwrap();
        let mut covered = 0;
        for row in 0..64 {
            for x in 0..64 {
                let (depth, coverage) = frame_at(&frame.framebuffer, x, row);
                let v = at(&view, x, row);
                assert_eq!(coverage.is_some_and(|c| c > 0), v.w == 1.0, "{scene} ({x}, {row})");
                if v.w == 1.0 {
                    assert_eq!(v.x, depth, "{scene} ({x}, {row})");
                    covered += 1;
                }
            }
        }
        assert!(covered > 100, "{scene}: {covered} pixels covered");
    }
}

/// The tiles view: its covered pixels are the depth view's, every covered pixel's tile lists
/// triangles, each tile's count is one value over the tile with its edges marked, and every
/// triangle the frame rasterized is counted in some tile.
#[test]
fn tiles_view_counts_the_binned_triangles_of_each_tile() {
    let p = prepared("materials", 300);
    let depth = render_view(&p, View::Depth).unwrap();
    let tiles = render_view(&p, View::Tiles).unwrap();
    let mut per_tile = std::collections::HashMap::new();
    for row in 0..300 {
        for x in 0..300 {
            let (d, t) = (at(&depth, x, row), at(&tiles, x, row));
            assert_eq!(t.w, 1.0);
            assert_eq!(t.y == 1.0, d.w == 1.0, "({x}, {row})");
            assert!(
                d.w != 1.0 || t.x >= 1.0,
                "({x}, {row}) is covered in a tile without triangles"
            );
            let window_row = 299 - row;
            let tile = (x / 128, window_row / 128);
            assert_eq!(t.z == 1.0, x % 128 == 0 || window_row % 128 == 0);
            assert_eq!(*per_tile.entry(tile).or_insert(t.x), t.x, "tile {tile:?} has one count");
        }
    }
    assert_eq!(per_tile.len(), 9);
    // Every triangle the frame rasterized was binned to one tile at least.
    let frame = render::render_prepared(&p, &RenderOptions::default()).unwrap();
    let rasterized: u64 = frame
        .draws
        .iter()
        .filter(|d| d.name != "sky")
        .map(|d| d.report.stats.triangles_rasterized)
        .sum();
    let binned: f64 = per_tile.values().map(|&n| f64::from(n)).sum();
    assert!(
        rasterized > 100 && binned >= rasterized as f64,
        "{binned} binned, {rasterized} rasterized"
    );
}

#[test]
fn overdraw_counts_every_fragment_the_frame_rasterized() {
    for scene in ["transparency", "chromatic", "materials"] {
        let p = prepared(scene, 64);
        let frame = render::render_prepared(&p, &RenderOptions::default()).unwrap();
        let objects: u64 = frame
            .draws
            .iter()
            .filter(|d| d.name != "sky")
            .map(|d| d.report.stats.fragments_covered)
            .sum();
        let view = render_view(&p, View::Overdraw).unwrap();
        let counted: f64 = view.values.iter().map(|v| f64::from(v.x)).sum();
        assert_eq!(counted, objects as f64, "{scene}");
        if scene == "transparency" {
            assert!(view.values.iter().any(|v| v.x >= 2.0), "overlapping objects overdraw");
        }
    }
}

#[test]
fn facing_and_triangles_name_what_was_drawn() {
    let p = prepared("chromatic", 64);
    let facing = render_view(&p, View::Facing).unwrap();
    // A closed sphere, back faces culled: every visible pixel is front facing.
    assert!(facing.values.iter().filter(|v| v.w == 1.0).all(|v| v.x == 1.0));
    let triangles = render_view(&p, View::Triangles).unwrap();
    let count = (p.objects[0].mesh.indices.len() / 3) as f32;
    let mut ids: Vec<u32> = triangles
        .values
        .iter()
        .filter(|v| v.w == 1.0)
        .map(|v| v.x as u32)
        .collect();
    assert!(ids.iter().all(|&k| (k as f32) < count));
    assert!(
        triangles
            .values
            .iter()
            .filter(|v| v.w == 1.0)
            .all(|v| v.x.fract() == 0.0)
    );
    ids.sort_unstable();
    ids.dedup();
    let frame = render::render_prepared(&p, &RenderOptions::default()).unwrap();
    let rasterized = frame
        .draws
        .iter()
        .find(|d| d.name != "sky")
        .unwrap()
        .report
        .stats
        .triangles_rasterized;
    assert!(
        ids.len() > 100 && ids.len() as u64 <= rasterized,
        "{} of {rasterized}",
        ids.len()
    );
}

#[test]
fn ratio_and_tir_follow_the_shaders_optics() {
    // Entering glass (eta < 1): refraction always exists, and Ratio is at least F0. It passes 1
    // only at the silhouette, where the interpolated normal turns away from the eye.
    let p = prepared("fresnel", 64);
    let PreparedShader::Fresnel(s) = &p.objects[0].shader else {
        panic!("the fresnel scene's first object is drawn with fresnel")
    };
    let f0 = ((1.0 - s.eta) / (1.0 + s.eta)).powi(2);
    let ratio = render_view(&p, View::Ratio).unwrap();
    let tir = render_view(&p, View::Tir).unwrap();
    let (mut front, mut above_one) = (0, 0);
    for (r, t) in ratio.values.iter().zip(&tir.values) {
        if r.w == 1.0 {
            assert!(r.x >= f0 - 1e-6, "Ratio {} below F0 {f0}", r.x);
            assert_eq!(t.x, 0.0);
            front += 1;
            above_one += usize::from(r.x > 1.0);
        }
    }
    assert!(front > 100 && above_one * 20 < front, "{above_one} of {front} above 1");
    // Seen from under water (eta > 1), part of the surface reflects totally.
    let p = prepared("tir", 64);
    let tir = render_view(&p, View::Tir).unwrap();
    let total = tir.values.iter().filter(|v| v.w == 1.0 && v.x == 1.0).count();
    let refracting = tir.values.iter().filter(|v| v.w == 1.0 && v.x == 0.0).count();
    assert!(total > 100 && refracting > 100, "{total} TIR, {refracting} refracting");
    // Where TIR, the faces view follows the reflected ray, and Schlick's weight is the ratio's.
    let weights = render_view(&p, View::Weights).unwrap();
    let ratio = render_view(&p, View::Ratio).unwrap();
    for (w, r) in weights.values.iter().zip(&ratio.values) {
        assert_eq!(w.x, r.x.clamp(0.0, 1.0));
    }
    let faces = render_view(&p, View::Faces(None)).unwrap();
    assert!(
        faces
            .values
            .iter()
            .filter(|v| v.w == 1.0)
            .all(|v| v.x < 6.0 && (0.0..=1.0).contains(&v.y))
    );
}

#[test]
fn shaders_without_a_ratio_say_so() {
    let p = prepared("phong-refract", 32);
    let ratio = render_view(&p, View::Ratio).unwrap();
    let covered: Vec<_> = ratio.values.iter().filter(|v| v.w > 0.0).collect();
    assert!(!covered.is_empty());
    assert!(covered.iter().all(|v| v.w == 0.5), "phong-refract has no Fresnel ratio");
}

#[test]
fn vertex_error_is_zero_where_both_variants_agree() {
    // Per fragment against itself: an object already shaded per fragment has no error; per
    // vertex, the interpolated colour differs somewhere from the per-fragment one.
    let mut p = prepared("phong-refract", 48);
    let errors = |p: &PreparedScene| {
        let v = render_view(p, View::VertexError).unwrap();
        v.values
            .iter()
            .filter(|v| v.w == 1.0)
            .map(|v| v.x)
            .fold(0.0f32, f32::max)
    };
    let per_vertex = errors(&p);
    assert!(
        per_vertex > 0.01,
        "per-vertex shading differs from per-fragment ({per_vertex})"
    );
    for o in &mut p.objects {
        o.per_fragment = true;
    }
    // The view compares the shader's two variants, whatever the object's own setting.
    assert_eq!(errors(&p), per_vertex);
}

#[test]
fn faces_views_are_the_lookups_the_shaders_make() {
    // Each faces view against the trace's record of the same lookup, in the shader's order: per
    // vertex (chromatic, fresnel) and per fragment with total internal reflection (tir).
    use Lookup::*;
    const FACES: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];
    for (scene, order, absent) in [
        ("chromatic", &[RefractR, RefractG, RefractB, Reflect][..], Refract),
        ("fresnel", &[Refract, Reflect][..], RefractG),
        ("tir", &[Refract, Reflect][..], RefractR),
    ] {
        let p = prepared(scene, 40);
        let views: Vec<ViewImage> = order
            .iter()
            .map(|&l| render_view(&p, View::Faces(Some(l))).unwrap())
            .collect();
        let (mut checked, mut zero) = (0, 0);
        for row in (0..40).step_by(3) {
            for x in (0..40).step_by(3) {
                let (_, fragments) = trace_pixel(&p, &RenderOptions::default(), (x, 39 - row)).unwrap();
                let Some(f) = fragments
                    .iter()
                    .rev()
                    .find(|f| f.draw != "sky" && f.depth_test != "failed")
                else {
                    assert!(
                        views.iter().all(|v| at(v, x, row).w == 0.0),
                        "{scene} ({x}, {row}): not covered"
                    );
                    continue;
                };
                assert_eq!(f.lookups.len(), order.len(), "{scene}: {f:?}");
                for ((v, lookup), name) in views.iter().zip(&f.lookups).zip(order) {
                    let got = at(v, x, row);
                    // A zero direction selects no face; the sampler's zero rule then reads a texel
                    // of its own choosing, which the trace records.
                    let dir = glam::Vec3::from_array(lookup.direction);
                    match &lookup.texel {
                        Some(hit) if dir != glam::Vec3::ZERO => assert_eq!(
                            (FACES.get(got.x as usize).copied().unwrap_or("none"), got.y, got.z),
                            (hit.face, hit.st[0], hit.st[1]),
                            "{scene} {name:?} ({x}, {row}) {lookup:?}"
                        ),
                        _ => {
                            assert_eq!(got, Vec4::new(6.0, 0.0, 0.0, 1.0), "{scene} {name:?} ({x}, {row})");
                            zero += 1;
                        }
                    }
                }
                checked += 1;
            }
        }
        assert!(checked > 30, "{scene}: {checked} pixels checked");
        assert_eq!(zero > 0, scene == "tir", "{scene}: {zero} zero directions");
        // `faces` is the refraction, the reflection where the refraction is zero.
        let faces = render_view(&p, View::Faces(None)).unwrap();
        let refract = &views[order.iter().position(|&l| l == Refract || l == RefractG).unwrap()];
        let reflect = views.last().unwrap();
        for k in 0..faces.values.len() {
            let expected = if refract.values[k].x == 6.0 {
                reflect.values[k]
            } else {
                refract.values[k]
            };
            assert_eq!(faces.values[k], expected, "{scene} pixel {k}");
        }
        // A lookup the shader does not make: "shader without it" on every covered pixel.
        let none = render_view(&p, View::Faces(Some(absent))).unwrap();
        assert!(none.values.iter().all(|v| v.w == 0.0 || v.w == 0.5));
        assert!(none.values.iter().any(|v| v.w == 0.5));
    }
}

#[test]
fn clipped_triangles_are_the_ones_the_clipping_stage_cuts() {
    let mut p = prepared("near-plane", 64);
    p.set_size(64, 48).unwrap();
    let frame = render::render_prepared(&p, &RenderOptions::default()).unwrap();
    for (o, d) in p.objects.iter().zip(frame.draws.iter().filter(|d| d.name != "sky")) {
        let flagged = prism_scene::views::clipped_triangles(o, p.width, p.height);
        assert_eq!(flagged, d.report.stats.triangles_clipped, "{}", o.name);
    }
    let total: u64 = frame.draws.iter().map(|d| d.report.stats.triangles_clipped).sum();
    assert!(total > 0, "the near-plane scene clips");
    let view = render_view(&p, View::Clipped).unwrap();
    assert!(view.values.iter().any(|v| v.w == 1.0 && v.x == 1.0));
}
