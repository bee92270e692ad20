//! Multisampling (GL 4.6 §14.3.1): per-sample coverage against independent references (exact
//! f64 point-in-triangle tests, and the single-sample rasterizer on the triangle moved by the
//! sample's offset), watertight fans, depth per sample, one shading per pixel, and the resolve.

use crate::common::{Rng, ndc};
use glam::{DVec2, Vec4};
use prism::multisample::{positions, resolve_unorm8};
use prism::state::{BlendState, DepthState, FillRule, State};
use prism::{ColorFormat, Draw, Framebuffer, Pipeline};

const W: u32 = 64;
const H: u32 = 48;

/// Draws `clip` with additive blending into a float framebuffer of `samples` samples: each
/// sample's red counts the triangles covering it. Returns the framebuffer and the report.
fn count_samples(samples: usize, clip: &[Vec4], indices: &[u32], rule: FillRule) -> (Framebuffer, prism::DrawReport) {
    let mut fb = Framebuffer::new(W, H, ColorFormat::Rgba32Float)
        .unwrap()
        .with_samples(samples)
        .unwrap();
    let state = State {
        blend: Some(BlendState::ADDITIVE),
        depth: DepthState::DISABLED,
        fill_rule: rule,
        ..State::default()
    };
    let draw = Draw::dynamic(clip, indices, &|&p: &Vec4| (p, ()), &|_, _: &()| {
        Vec4::new(1.0, 0.0, 0.0, 0.0)
    });
    let report = Pipeline::new().draw(&mut fb, &state, &draw).unwrap();
    (fb, report)
}

/// Sample `s`'s position of window pixel `(x, y)`, in pixels.
fn sample_point(x: u32, y: u32, p: [u8; 2]) -> DVec2 {
    DVec2::new(
        f64::from(x) + f64::from(p[0]) / 16.0,
        f64::from(y) + f64::from(p[1]) / 16.0,
    )
}

/// Window positions (pixels) as clip-space vertices of the `W`×`H` viewport, `w = 1`.
fn clip(points: impl IntoIterator<Item = DVec2>) -> Vec<Vec4> {
    points
        .into_iter()
        .map(|p| {
            let (x, y) = ndc(p.x, p.y, W, H);
            Vec4::new(x, y, 0.0, 1.0)
        })
        .collect()
}

/// Strictly inside the counter-clockwise triangle `t`, and the smallest distance to its edges.
fn inside(t: [DVec2; 3], p: DVec2) -> (bool, f64) {
    let d = signed(t, p);
    (
        d.iter().all(|&d| d > 0.0),
        d.iter().fold(f64::INFINITY, |m, d| m.min(d.abs())),
    )
}

/// The signed distances of `p` to the edge lines of the counter-clockwise triangle `t`.
fn signed(t: [DVec2; 3], p: DVec2) -> [f64; 3] {
    std::array::from_fn(|k| {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        (b - a).perp_dot(p - a) / (b - a).length()
    })
}

#[test]
fn each_sample_is_covered_where_its_position_is_inside() {
    let mut rng = Rng(11);
    let mut checked = 0;
    for _ in 0..200 {
        let t: [DVec2; 3] = std::array::from_fn(|_| DVec2::new(rng.range(-8.0, 72.0), rng.range(-8.0, 56.0)));
        let area = (t[1] - t[0]).perp_dot(t[2] - t[0]);
        if area.abs() < 1.0 {
            continue;
        }
        let t = if area > 0.0 { t } else { [t[0], t[2], t[1]] };
        // The positions prism snaps to (1/256 pixel), so the f64 test sees the same triangle.
        let t = t.map(|p| (p * 256.0).round() / 256.0);
        let clip = clip(t);
        for samples in [4, 8] {
            let (fb, _) = count_samples(samples, &clip, &[0, 1, 2], FillRule::Vulkan);
            for y in 0..H {
                for x in 0..W {
                    for (s, &p) in positions(samples).unwrap().iter().enumerate() {
                        let (expected, dist) = inside(t, sample_point(x, y, p));
                        if dist < 1e-6 {
                            continue; // on an edge: the fill rule's, tested below
                        }
                        let got = fb.sample_color_at(x, y, s).x;
                        assert_eq!(
                            got,
                            f32::from(u8::from(expected)),
                            "({x}, {y}) sample {s} of {samples}: {t:?}"
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked > 1_000_000, "{checked}");
}

#[test]
fn fans_through_sample_positions_cover_every_inner_sample_exactly_once() {
    for rule in [FillRule::Vulkan, FillRule::Gl] {
        let mut rng = Rng(5);
        for fan in 0..40 {
            let samples = if fan % 2 == 0 { 4 } else { 8 };
            let pattern = positions(samples).unwrap();
            // The centre and the outer points on sample positions, so spokes run through samples.
            let on_sample = |p: DVec2, rng: &mut Rng| {
                let q = pattern[(rng.next_u64() % samples as u64) as usize];
                sample_point(p.x.floor() as u32, p.y.floor() as u32, q)
            };
            let centre = on_sample(DVec2::new(rng.range(24.0, 40.0), rng.range(18.0, 30.0)), &mut rng);
            let n = 5 + (rng.next_u64() % 20) as usize;
            let r = rng.range(8.0, 16.0);
            let outer: Vec<DVec2> = (0..n)
                .map(|i| {
                    let a = (i as f64 + 0.4 * rng.f64()) / n as f64 * std::f64::consts::TAU;
                    on_sample(centre + r * DVec2::new(a.cos(), a.sin()), &mut rng)
                })
                .collect();
            if (0..n).any(|i| (outer[i] - centre).perp_dot(outer[(i + 1) % n] - centre) <= 0.0) {
                continue;
            }
            let clip = clip(std::iter::once(centre).chain(outer.iter().copied()));
            let m = n as u32;
            let indices: Vec<u32> = (0..m).flat_map(|i| [0, 1 + i, 1 + (i + 1) % m]).collect();
            let (fb, _) = count_samples(samples, &clip, &indices, rule);
            for y in 0..H {
                for x in 0..W {
                    for (s, &p) in pattern.iter().enumerate() {
                        let q = sample_point(x, y, p);
                        // Signed distances to each triangle's edge lines (positive inside).
                        let tris = (0..n).map(|i| [centre, outer[i], outer[(i + 1) % n]]);
                        let closed = tris
                            .clone()
                            .filter(|&t| signed(t, q).iter().all(|&d| d > -1e-9))
                            .count();
                        let strictly = tris.filter(|&t| signed(t, q).iter().all(|&d| d > 1e-9)).count();
                        let on_outline = (0..n).any(|i| {
                            let (a, b) = (outer[i], outer[(i + 1) % n]);
                            ((b - a).perp_dot(q - a) / (b - a).length()).abs() < 1e-9
                        });
                        let got = fb.sample_color_at(x, y, s).x;
                        if strictly == 1 || (closed > 0 && !on_outline) {
                            // Inside, or on a spoke or the centre inside: exactly one triangle owns it.
                            assert_eq!(got, 1.0, "{rule:?} fan {fan}: ({x}, {y}) sample {s}");
                        } else if closed == 0 {
                            assert_eq!(got, 0.0, "{rule:?} fan {fan}: outside at ({x}, {y}) sample {s}");
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn sample_coverage_is_the_single_sample_coverage_of_the_moved_triangle() {
    // Sample s of pixel (x, y) is at (x + sx, y + sy); the pixel centre of the triangle moved by
    // (½ - sx, ½ - sy) is at the same place relative to it. Positions in 1/256 and offsets in
    // 1/16 pixel are exact in the window transform, so the two must agree everywhere.
    let mut rng = Rng(3);
    for _ in 0..60 {
        let t: Vec<DVec2> = (0..3)
            .map(|_| DVec2::new(rng.range(0.0, 64.0), rng.range(0.0, 48.0)))
            .map(|p| (p * 256.0).round() / 256.0)
            .collect();
        let clip_of = |d: DVec2| clip(t.iter().map(|&p| p + d));
        let (ms, _) = count_samples(8, &clip_of(DVec2::ZERO), &[0, 1, 2], FillRule::Gl);
        for (s, &p) in positions(8).unwrap().iter().enumerate() {
            let d = DVec2::new(0.5 - f64::from(p[0]) / 16.0, 0.5 - f64::from(p[1]) / 16.0);
            let (single, _) = count_samples(1, &clip_of(d), &[0, 1, 2], FillRule::Gl);
            for y in 0..H {
                for x in 0..W {
                    assert_eq!(
                        ms.sample_color_at(x, y, s).x,
                        single.color_at(x, y).x,
                        "({x}, {y}) sample {s}: {t:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_fragment_is_shaded_once_per_pixel_and_resolved() {
    // One triangle in constant colour: a shading per pixel with any sample covered; inside, the
    // resolve is the colour; at the edges, the colour weighted by the covered share.
    let t = [DVec2::new(3.3, 2.1), DVec2::new(60.7, 9.9), DVec2::new(20.2, 45.6)].map(|p| (p * 256.0).round() / 256.0);
    let clip = clip(t);
    let colour = Vec4::new(1.0, 0.5, 0.2, 1.0);
    for samples in [4, 8] {
        let mut fb = Framebuffer::new(W, H, ColorFormat::Rgba8Unorm)
            .unwrap()
            .with_samples(samples)
            .unwrap();
        fb.clear_color(Vec4::new(0.0, 0.0, 0.0, 1.0));
        let fragment = |_: &prism::fragment::FragmentIn, _: &()| colour;
        let draw = Draw::dynamic(&clip, &[0, 1, 2], &|&p: &Vec4| (p, ()), &fragment);
        let report = Pipeline::new().draw(&mut fb, &State::default(), &draw).unwrap();
        let pattern = positions(samples).unwrap();
        let (mut touched, mut partial) = (0, 0);
        let image = fb.to_rgba8();
        for y in 0..H {
            for x in 0..W {
                let inside: Vec<bool> = pattern.iter().map(|&p| inside(t, sample_point(x, y, p)).0).collect();
                let n = inside.iter().filter(|&&b| b).count();
                touched += usize::from(n > 0);
                let stored: Vec<[u8; 4]> = (0..samples)
                    .map(|s| prism::framebuffer::pack_unorm8(fb.sample_color_at(x, y, s)))
                    .collect();
                let row = (H - 1 - y) as usize;
                let px = &image[(row * W as usize + x as usize) * 4..][..4];
                assert_eq!(px, resolve_unorm8(stored.iter().copied()), "({x}, {y})");
                if n == samples {
                    assert_eq!(px, [255, 128, 51, 255]);
                } else if n > 0 {
                    partial += 1;
                    let expect = (255.0 * n as f64 / samples as f64).round() as u8;
                    assert!(px[0].abs_diff(expect) <= 1, "({x}, {y}): {px:?}, {n} of {samples}");
                }
            }
        }
        assert_eq!(report.stats.fragments_shaded, touched as u64);
        assert_eq!(report.stats.fragments_covered, touched as u64);
        assert!(partial > 50, "{partial} edge pixels");
    }
}

#[test]
fn depth_is_tested_per_sample() {
    // Two quads whose depths cross along a slanted line: each sample keeps the one nearer at its
    // own position, so the crossing is resolved at sample, not pixel, resolution.
    let quad = |z_left: f32, z_right: f32| -> Vec<Vec4> {
        [
            (-1.0, -1.0, z_left),
            (1.0, -1.0, z_right),
            (1.0, 1.0, z_right),
            (-1.0, 1.0, z_left),
        ]
        .map(|(x, y, z)| Vec4::new(x, y, z, 1.0))
        .to_vec()
    };
    let (a, b) = (quad(-0.5, 0.5), quad(0.37, -0.41));
    let mut fb = Framebuffer::new(W, H, ColorFormat::Rgba8Unorm)
        .unwrap()
        .with_coverage()
        .with_samples(4)
        .unwrap();
    fb.clear_depth(1.0);
    let pipeline = Pipeline::new();
    for (k, v) in [(0, &a), (1, &b)] {
        let state = State {
            depth: DepthState::LESS_WRITE,
            object_id: k,
            ..State::default()
        };
        let draw = Draw::dynamic(v, &[0, 1, 2, 0, 2, 3], &|&p: &Vec4| (p, ()), &|_, _: &()| Vec4::ONE);
        pipeline.draw(&mut fb, &state, &draw).unwrap();
    }
    let coverage = fb.sample_coverage_top_down().unwrap();
    let mut mixed = 0;
    for row in 0..H {
        for x in 0..W {
            let y = H - 1 - row;
            let ids: Vec<u32> = (0..4).map(|s| coverage[((row * W + x) * 4) as usize + s]).collect();
            for (s, &p) in positions(4).unwrap().iter().enumerate() {
                let u = (f64::from(x) + f64::from(p[0]) / 16.0) / f64::from(W); // 0..1 across
                let (za, zb) = (-0.5 + u, 0.37 - 0.78 * u);
                if (za - zb).abs() < 1e-4 {
                    continue;
                }
                let nearer = if zb < za { 2 } else { 1 };
                assert_eq!(ids[s], nearer, "({x}, {y}) sample {s}");
            }
            mixed += usize::from(ids.iter().any(|&i| i != ids[0]));
        }
    }
    assert!(mixed >= H as usize, "{mixed} pixels with both quads");
}

/// `n` random clip-space vertices at `w = 1`: `x, y` within `±reach`, `z` within ±0.9.
fn random_clip(mut rng: Rng, n: usize, reach: f64) -> Vec<Vec4> {
    (0..n)
        .map(|_| {
            let (x, y) = (rng.range(-reach, reach), rng.range(-reach, reach));
            Vec4::new(x as f32, y as f32, rng.range(-0.9, 0.9) as f32, 1.0)
        })
        .collect()
}

#[test]
fn multisampled_images_are_the_same_on_any_thread_count() {
    let clip = random_clip(Rng(9), 300, 1.2);
    let indices: Vec<u32> = (0..300).collect();
    let draw = |threads: usize| {
        let mut fb = Framebuffer::new(W, H, ColorFormat::Rgba8Unorm)
            .unwrap()
            .with_coverage()
            .with_samples(8)
            .unwrap();
        let state = State {
            depth: DepthState::LESS_WRITE,
            ..State::default()
        };
        let d = Draw::dynamic(&clip, &indices, &|&p: &Vec4| (p, p), &|_, p: &Vec4| *p * 0.5 + 0.5);
        Pipeline::with_threads(threads)
            .unwrap()
            .draw(&mut fb, &state, &d)
            .unwrap();
        (fb.to_rgba8(), fb.sample_coverage_top_down())
    };
    assert_eq!(draw(1), draw(2));
}

#[test]
fn centroid_interpolates_at_the_first_covered_sample_of_a_partly_covered_pixel() {
    // A varying equal to window x: at the centre it reads x + 0.5; with `centroid`, in a pixel
    // not fully covered, it reads the first covered sample's x (exactly: positions are
    // sixteenths and the plane is exact for x).
    let t = [DVec2::new(2.0, 2.0), DVec2::new(60.0, 5.0), DVec2::new(9.0, 44.0)];
    let clip = clip(t);
    let pattern = positions(4).unwrap();
    for centroid in [false, true] {
        let mut fb = Framebuffer::new(W, H, ColorFormat::Rgba32Float)
            .unwrap()
            .with_samples(4)
            .unwrap();
        let state = State {
            centroid,
            ..State::default()
        };
        let vertex = |p: &Vec4| (*p, (p.x + 1.0) * W as f32 / 2.0);
        let draw = Draw::dynamic(&clip, &[0, 1, 2], &vertex, &|_, x: &f32| Vec4::new(*x, 0.0, 0.0, 1.0));
        Pipeline::new().draw(&mut fb, &state, &draw).unwrap();
        let mut moved = 0;
        for y in 0..H {
            for x in 0..W {
                let inside: Vec<(bool, f64)> = pattern.iter().map(|&p| inside(t, sample_point(x, y, p))).collect();
                if inside.iter().any(|s| s.1 < 1e-3) {
                    continue; // a sample on an edge: the fill rule's
                }
                let Some(first) = inside.iter().position(|s| s.0) else {
                    continue;
                };
                let partial = inside.iter().any(|s| !s.0);
                let expected = if centroid && partial {
                    moved += 1;
                    f64::from(x) + f64::from(pattern[first][0]) / 16.0
                } else {
                    f64::from(x) + 0.5
                };
                let got = fb.sample_color_at(x, y, first).x;
                assert!(
                    (f64::from(got) - expected).abs() < 1e-4,
                    "centroid {centroid}: ({x}, {y}) {got} against {expected}"
                );
            }
        }
        assert_eq!(moved > 20, centroid, "{moved} pixels interpolated off the centre");
    }
}

/// A trace of a multisampled pixel says what each fragment did to each sample: its covered,
/// depth-passed and written samples nest, and each sample's coverage record is that of the last
/// fragment that wrote it (none where no fragment did). Single-sampled traces have no masks.
/// With depth writes and with no depth test (where a quad of a program that cannot discard
/// finishes with its stores alone, unless it is traced).
#[test]
fn traces_say_what_happened_to_each_sample() {
    for depth in [DepthState::LESS_WRITE, DepthState::DISABLED] {
        traces_say_what_happened_to_each_sample_with(depth);
    }
}

/// [`traces_say_what_happened_to_each_sample`] under `depth`.
fn traces_say_what_happened_to_each_sample_with(depth: DepthState) {
    let clip = random_clip(Rng(31), 120, 1.1);
    let indices: Vec<u32> = (0..clip.len() as u32).collect();
    let state = State {
        depth,
        cull: prism::state::CullMode::None,
        ..State::default()
    };
    let fs = |_: &prism::FragmentIn, _: &()| Vec4::ONE;
    let pixels: Vec<(u32, u32)> = (0..40).map(|k| ((k * 23 + 5) % W, (k * 17 + 3) % H)).collect();
    for samples in [1, 4, 8] {
        let mut partial = 0;
        for (quads, &(x, y)) in [false, true].iter().flat_map(|q| pixels.iter().map(move |p| (*q, p))) {
            let mut fb = Framebuffer::new(W, H, ColorFormat::Rgba8Unorm)
                .unwrap()
                .with_coverage()
                .with_samples(samples)
                .unwrap();
            fb.clear_depth(1.0);
            let pipeline = Pipeline::new();
            let trace = if quads {
                let quad = |f: &[prism::FragmentIn; 4], v: [&(); 4]| [0, 1, 2, 3].map(|l| fs(&f[l], v[l]));
                let draw = Draw::with_quads(&clip, &indices, |&p: &Vec4| (p, ()), quad);
                pipeline.draw_traced(&mut fb, &state, &draw, (x, y)).unwrap().1
            } else {
                let draw = Draw::dynamic(&clip, &indices, &|&p: &Vec4| (p, ()), &fs);
                pipeline.draw_traced(&mut fb, &state, &draw, (x, y)).unwrap().1
            };
            if samples == 1 {
                assert!(trace.fragments.iter().all(|f| f.samples.is_none()));
                continue;
            }
            for f in &trace.fragments {
                let m = f.samples.expect("a multisampled fragment has its masks");
                assert_eq!(m.count, samples as u32);
                assert!(m.covered != 0, "({x}, {y}): a fragment covers a sample");
                assert_eq!(m.passed & !m.covered, 0, "({x}, {y}) {m:?}");
                assert_eq!(m.written & !m.passed, 0, "({x}, {y}) {m:?}");
                assert_eq!(f.written.is_some(), m.written != 0, "({x}, {y}) {m:?}");
                partial += usize::from(m.covered != (1 << samples) - 1);
            }
            for s in 0..samples {
                let last = trace
                    .fragments
                    .iter()
                    .rev()
                    .find(|f| f.samples.unwrap().written & (1 << s) != 0);
                let record = fb.sample_coverage_record_at(x, y, s).unwrap();
                let expected = last.map_or(0, |f| f.primitive);
                assert_eq!(
                    (record.object != 0, record.primitive),
                    (last.is_some(), expected),
                    "({x}, {y}) sample {s} of {samples}, quads {quads}: {:?}",
                    trace
                        .fragments
                        .iter()
                        .map(|f| (f.primitive, f.samples))
                        .collect::<Vec<_>>()
                );
            }
        }
        assert!(
            samples == 1 || partial > 5,
            "{samples} samples: only {partial} partly covered fragments"
        );
    }
}
