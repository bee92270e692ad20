//! Rasterization and clipping: watertightness under both fill rules, and clipped coverage
//! against a straightforward f64 reference.

use crate::common::{Rng, coverage_counts, ndc};
use glam::{DVec2, DVec4, Vec4};
use prism::state::{ClipDepth, FillRule, State};

const W: u32 = 128;
const H: u32 = 96;

/// Is `p` inside the convex polygon `poly` (counter-clockwise), and how far from its boundary?
fn inside_convex(poly: &[DVec2], p: DVec2) -> (bool, f64) {
    let mut inside = true;
    let mut dist = f64::INFINITY;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let e = b - a;
        let len = e.length();
        if len == 0.0 {
            continue;
        }
        let s = e.perp_dot(p - a) / len;
        inside &= s > 0.0;
        dist = dist.min(s.abs());
    }
    (inside, dist)
}

/// Random fans: N triangles around a centre, outer points on a circle, some vertices on pixel
/// centres so edges run exactly through centres. Every pixel inside is covered exactly once.
#[test]
fn fans_cover_every_inner_pixel_exactly_once() {
    for rule in [FillRule::Vulkan, FillRule::Gl] {
        let mut rng = Rng(7);
        let mut checked = 0u64;
        for fan in 0..60 {
            let n = 4 + (rng.next_u64() % 40) as usize;
            let snap = fan % 2 == 0;
            let pick = |v: f64| if snap { v.floor() + 0.5 } else { v };
            let centre = DVec2::new(pick(rng.range(40.0, 88.0)), pick(rng.range(30.0, 66.0)));
            // Jittered, sorted angles: consecutive gaps stay below half a turn.
            let angles: Vec<f64> = (0..n)
                .map(|i| (i as f64 + 0.5 * rng.f64()) / n as f64 * std::f64::consts::TAU)
                .collect();
            let r = rng.range(10.0, 60.0);
            let mut outer: Vec<DVec2> = angles
                .iter()
                .map(|a| DVec2::new(pick(centre.x + r * a.cos()), pick(centre.y + r * a.sin())))
                .collect();
            outer.dedup();
            let m = outer.len();
            // Snapping to pixel centres can flatten or flip a thin triangle: keep proper fans only.
            if (0..m).any(|i| (outer[i] - centre).perp_dot(outer[(i + 1) % m] - centre) <= 0.0) {
                continue;
            }
            // Random w per vertex: the same window position reached through different clip coordinates.
            let mut clip = Vec::new();
            for p in std::iter::once(centre).chain(outer.iter().copied()) {
                let (x, y) = ndc(p.x, p.y, W, H);
                let w = rng.range(0.5, 4.0) as f32;
                clip.push(Vec4::new(x * w, y * w, 0.0, w));
            }
            let m = outer.len() as u32;
            let indices: Vec<u32> = (0..m).flat_map(|i| [0, 1 + i, 1 + (i + 1) % m]).collect();
            let (counts, report) = coverage_counts(
                W,
                H,
                &clip,
                &indices,
                State {
                    fill_rule: rule,
                    ..State::default()
                },
            );
            // The fan is star-shaped around the centre: a pixel is inside when it is inside one of
            // its triangles; count how many triangles contain it strictly, in f64.
            for y in 0..H {
                for x in 0..W {
                    let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                    let mut strictly = 0;
                    let mut near_edge = false;
                    for i in 0..outer.len() {
                        let tri = [centre, outer[i], outer[(i + 1) % outer.len()]];
                        let (inside, d) = inside_convex(&tri, p);
                        // Snapping moves a vertex by up to 1/512 px: centres that close may go either way.
                        near_edge |= d < if snap { 1e-9 } else { 0.01 };
                        strictly += u32::from(inside);
                    }
                    let got = counts[(y * W + x) as usize];
                    if near_edge {
                        // Exactly on an edge: the fill rule decides, but never twice.
                        assert!(got <= 1, "{rule:?} fan {fan}: pixel {x},{y} covered {got} times");
                    } else {
                        assert_eq!(got, strictly.min(1), "{rule:?} fan {fan}: pixel {x},{y}");
                        checked += 1;
                    }
                }
            }
            assert_eq!(
                report.stats.fragments_covered,
                counts.iter().map(|&c| c as u64).sum::<u64>()
            );
        }
        assert!(checked > 100_000, "too few pixels checked: {checked}");
    }
}

/// Random perturbed grids, boundary on a fixed rectangle: every pixel of the rectangle exactly once,
/// including pixels on the many interior edges that pass exactly through centres.
#[test]
fn grids_cover_every_pixel_exactly_once() {
    for rule in [FillRule::Vulkan, FillRule::Gl] {
        let mut rng = Rng(11);
        for g in 0..40 {
            let (nx, ny) = (2 + (rng.next_u64() % 20) as usize, 2 + (rng.next_u64() % 15) as usize);
            let (x0, y0, x1, y1) = (3.3, 2.7, 124.6, 93.2);
            let snap = g % 2 == 0;
            let mut clip = Vec::new();
            for j in 0..=ny {
                for i in 0..=nx {
                    let mut x = x0 + (x1 - x0) * i as f64 / nx as f64;
                    let mut y = y0 + (y1 - y0) * j as f64 / ny as f64;
                    if i > 0 && i < nx {
                        x += rng.range(-0.3, 0.3) * (x1 - x0) / nx as f64;
                        if snap {
                            x = x.floor() + 0.5;
                        }
                    }
                    if j > 0 && j < ny {
                        y += rng.range(-0.3, 0.3) * (y1 - y0) / ny as f64;
                        if snap {
                            y = y.floor() + 0.5;
                        }
                    }
                    let (x, y) = ndc(x, y, W, H);
                    clip.push(Vec4::new(x, y, 0.0, 1.0));
                }
            }
            let row = nx as u32 + 1;
            let mut indices = Vec::new();
            for j in 0..ny as u32 {
                for i in 0..nx as u32 {
                    let (a, b, c, d) = (j * row + i, j * row + i + 1, (j + 1) * row + i + 1, (j + 1) * row + i);
                    // Alternate the diagonal so both diagonal directions are exercised.
                    if (i + j) % 2 == 0 {
                        indices.extend([a, b, c, a, c, d]);
                    } else {
                        indices.extend([a, b, d, b, c, d]);
                    }
                }
            }
            let (counts, _) = coverage_counts(
                W,
                H,
                &clip,
                &indices,
                State {
                    fill_rule: rule,
                    ..State::default()
                },
            );
            for y in 0..H {
                for x in 0..W {
                    let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
                    let inside = cx > x0 && cx < x1 && cy > y0 && cy < y1;
                    assert_eq!(
                        counts[(y * W + x) as usize],
                        u32::from(inside),
                        "{rule:?} grid {g}: pixel {x},{y}"
                    );
                }
            }
        }
    }
}

/// The two fill rules differ exactly on horizontal edges: a square of two triangles whose top
/// and bottom edges run through pixel centres.
#[test]
fn fill_rules_own_opposite_horizontal_edges() {
    let quad = |y0: f64, y1: f64| {
        [(10.2, y0), (30.7, y0), (30.7, y1), (10.2, y1)].map(|(x, y)| {
            let (x, y) = ndc(x, y, W, H);
            Vec4::new(x, y, 0.0, 1.0)
        })
    };
    let clip = quad(20.5, 40.5);
    let idx = [0, 1, 2, 0, 2, 3];
    let rows = |rule| {
        let (c, _) = coverage_counts(
            W,
            H,
            &clip,
            &idx,
            State {
                fill_rule: rule,
                ..State::default()
            },
        );
        (c[(20 * W + 15) as usize], c[(40 * W + 15) as usize])
    };
    // Vulkan: top edge as displayed (y = 40.5 in GL's y-up window) is drawn, bottom is not.
    assert_eq!(rows(FillRule::Vulkan), (0, 1));
    assert_eq!(rows(FillRule::Gl), (1, 0));
}

/// Clip a polygon against `d(v) ≥ 0` in f64.
fn clip_poly(poly: Vec<DVec4>, d: impl Fn(DVec4) -> f64) -> Vec<DVec4> {
    let mut out = Vec::new();
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let (da, db) = (d(a), d(b));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            out.push(a + (b - a) * (da / (da - db)));
        }
    }
    out
}

/// Triangles crossing the near and far planes and the camera plane (`w ≤ 0`), both depth
/// conventions, against an f64 reference: clip, divide, test pixel centres.
#[test]
fn clipped_coverage_matches_f64_reference() {
    let mut rng = Rng(2024);
    let mut compared = 0u64;
    let mut crossing = 0;
    for case in 0..400 {
        let depth = if case % 2 == 0 {
            ClipDepth::NegativeOneToOne
        } else {
            ClipDepth::ZeroToOne
        };
        let v: [DVec4; 3] = std::array::from_fn(|_| {
            let w = rng.range(-1.5, 3.0);
            DVec4::new(
                rng.range(-2.0, 2.0) * w.abs().max(0.2),
                rng.range(-2.0, 2.0) * w.abs().max(0.2),
                rng.range(-3.0, 3.0),
                w,
            )
        });
        let clip: Vec<Vec4> = v.iter().map(|p| p.as_vec4()).collect();
        let v: Vec<DVec4> = clip.iter().map(|p| p.as_dvec4()).collect();
        let near: Box<dyn Fn(DVec4) -> f64> = match depth {
            ClipDepth::NegativeOneToOne => Box::new(|p: DVec4| p.z + p.w),
            ClipDepth::ZeroToOne => Box::new(|p: DVec4| p.z),
        };
        let mut poly = clip_poly(v.clone(), near);
        poly = clip_poly(poly, |p| p.w - p.z);
        // GL's clip volume only meets w = 0 in a corner, where a vertex of w ≈ ±1e-17 would
        // project to infinity on either side: keep w ≥ W_MIN, prism's defined rule.
        poly = clip_poly(poly, |p| p.w - prism::clip::W_MIN);
        if v.iter().any(|p| p.w <= 0.0 || p.z.abs() > p.w) {
            crossing += 1;
        }
        let win: Vec<DVec2> = poly
            .iter()
            .map(|p| DVec2::new((p.x / p.w + 1.0) * W as f64 / 2.0, (p.y / p.w + 1.0) * H as f64 / 2.0))
            .collect();
        // Orient counter-clockwise for the inside test (no culling in the pipeline).
        let area: f64 = (0..win.len()).map(|i| win[i].perp_dot(win[(i + 1) % win.len()])).sum();
        let win: Vec<DVec2> = if area < 0.0 {
            win.into_iter().rev().collect()
        } else {
            win
        };
        let (counts, _) = coverage_counts(
            W,
            H,
            &clip,
            &[0, 1, 2],
            State {
                clip_depth: depth,
                ..State::default()
            },
        );
        for y in 0..H {
            for x in 0..W {
                let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                let (inside, d) = if win.len() >= 3 && area.abs() > 1e-9 {
                    inside_convex(&win, p)
                } else {
                    (false, f64::INFINITY)
                };
                // Snapping moves vertices by up to 1/512 px; pixels that close to an edge may go either way.
                if d < 0.01 {
                    continue;
                }
                assert_eq!(
                    counts[(y * W + x) as usize],
                    u32::from(inside),
                    "case {case} pixel {x},{y}: {v:?}"
                );
                compared += 1;
            }
        }
    }
    assert!(crossing > 200, "too few triangles crossed a plane: {crossing}");
    assert!(compared > 3_000_000, "compared {compared}");
}

/// A triangle with a vertex behind the camera still draws the part in front, instead of
/// vanishing or wrapping around through infinity.
#[test]
fn triangle_through_the_camera_draws_its_visible_part() {
    // A ground-plane triangle under a camera at the origin looking down -z, one vertex behind it.
    let proj = glam::Mat4::perspective_rh_gl(60f32.to_radians(), W as f32 / H as f32, 0.1, 100.0);
    let world = [
        glam::Vec3::new(-3.0, -1.0, -10.0),
        glam::Vec3::new(3.0, -1.0, -10.0),
        glam::Vec3::new(0.0, -1.0, 5.0),
    ];
    let clip: Vec<Vec4> = world.iter().map(|p| proj * p.extend(1.0)).collect();
    assert!(clip[2].w < 0.0);
    let (counts, report) = coverage_counts(W, H, &clip, &[0, 1, 2], State::default());
    assert_eq!(report.stats.triangles_clipped, 1);
    let covered: u32 = counts.iter().sum();
    // The visible part fills the lower part of the view from the far edge down to the bottom.
    assert!(covered > 1500, "covered {covered}");
    assert!(counts.iter().all(|&c| c <= 1));
    // The bottom row below the camera is covered (the triangle runs under the camera).
    assert_eq!(counts[(W / 2) as usize], 1);
}

/// `Pipeline::bin_counts` is the draw's binning: a tile with a covered pixel lists the triangle,
/// counts add over triangles, the setup counts are the draw's, and nothing is written.
#[test]
fn bin_counts_are_the_draws_binning() {
    use prism::framebuffer::{ColorFormat, Framebuffer};
    use prism::{Draw, Pipeline};
    let (w, h) = (300u32, 260u32);
    let pipeline = Pipeline::new();
    let mut rng = Rng(7);
    let mut all = Vec::new();
    let mut summed = vec![0u32; 9];
    for _ in 0..40 {
        // Clip-space corners, some behind the eye (w < 0) so that clipping cuts them.
        let tri: Vec<Vec4> = (0..3)
            .map(|_| {
                let w = rng.range(-0.3, 2.0) as f32;
                Vec4::new(rng.range(-1.5, 1.5) as f32, rng.range(-1.5, 1.5) as f32, 0.0, w)
            })
            .collect();
        let mut fb = Framebuffer::new(w, h, ColorFormat::Rgba8Unorm).unwrap();
        let draw = Draw::dynamic(&tri, &[0, 1, 2], &|&p: &Vec4| (p, ()), &|_, _: &()| Vec4::ONE);
        let (binned, counts) = pipeline.bin_counts(&fb, &State::default(), &draw).unwrap();
        assert_eq!(counts.len(), 9);
        assert!(
            fb.to_rgba8().iter().all(|&b| b == 0),
            "bin_counts wrote the framebuffer"
        );
        let drawn = pipeline.draw(&mut fb, &State::default(), &draw).unwrap();
        assert_eq!(binned.stats.triangles_clipped, drawn.stats.triangles_clipped);
        assert_eq!(binned.stats.clip_pieces, drawn.stats.clip_pieces);
        assert_eq!(binned.stats.triangles_culled, drawn.stats.triangles_culled);
        for (t, &n) in counts.iter().enumerate() {
            let [x0, y0, x1, y1] = fb.grid().rect(t).map(|v| v as u32);
            let covered = (y0..y1.min(h)).any(|y| (x0..x1.min(w)).any(|x| fb.color_at(x, y).w > 0.0));
            assert!(!covered || n > 0, "tile {t} has pixels of a triangle it does not list");
            summed[t] += n;
        }
        all.extend(tri);
    }
    let indices: Vec<u32> = (0..all.len() as u32).collect();
    let fb = Framebuffer::new(w, h, ColorFormat::Rgba8Unorm).unwrap();
    let draw = Draw::dynamic(&all, &indices, &|&p: &Vec4| (p, ()), &|_, _: &()| Vec4::ONE);
    let (_, counts) = pipeline.bin_counts(&fb, &State::default(), &draw).unwrap();
    assert_eq!(counts, summed);
    assert!(counts.iter().all(|&n| n > 0), "{counts:?}");
}
