use glam::{DVec4, Vec4};

use super::*;
use crate::clip::{ClipVertex, ClipVolume};
use crate::setup::WindowTransform;

fn driver() -> DriverSetup {
    let t = WindowTransform {
        half_size: (64.0, 32.0),
        centre: (64.0, 32.0),
        depth_scale: 1.0,
        depth_offset: 0.0,
    };
    DriverSetup::new(&t, 64, 1, true)
}

/// The varyings are the clip position itself, so a new vertex's must equal its position.
fn vertex(clip: Vec4) -> MesaVertex<Vec4> {
    MesaVertex {
        clip,
        window: driver().window(clip),
        varyings: clip,
    }
}

fn masks(tri: &[MesaVertex<Vec4>; 3], depth: ClipDepth) -> [u8; 3] {
    tri.each_ref().map(|v| clipmask(v.clip, depth))
}

fn clip(tri: [MesaVertex<Vec4>; 3], depth: ClipDepth) -> (ClipResult, Vec<MesaVertex<Vec4>>) {
    let (mut out, mut scratch) = (Vec::new(), Vec::new());
    let r = clip_triangle(tri, masks(&tri, depth), (depth, &driver()), &mut out, &mut scratch);
    (r, out)
}

/// A random generator of values over many scales, with ties, zeros and signs.
struct Values(u64);

impl Values {
    fn bits(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn unit(&mut self) -> f32 {
        (self.bits() >> 40) as f32 / (1u64 << 24) as f32
    }

    fn point(&mut self, w: f32) -> Vec4 {
        let mut c = || match self.bits() % 8 {
            0 => w,
            1 => -w,
            2 => 0.0,
            3 => -0.0,
            _ => (self.unit() * 2.0 - 1.0) * 3.0 * w,
        };
        Vec4::new(c(), c(), c(), w)
    }
}

/// The vertex shader's test and the clipper's distances agree on every plane: bit `i` is set
/// exactly where `dot4(p, plane i) < 0`, ties, zeros of both signs and every scale included.
#[test]
fn clipmask_bits_are_the_negative_distances() {
    let mut r = Values(0x9e37_79b9_7f4a_7c15);
    for _ in 0..200_000 {
        let scale = 2f32.powi((r.bits() % 60) as i32 - 30);
        let w = scale * (0.1 + r.unit());
        let p = r.point(w);
        for depth in [ClipDepth::NegativeOneToOne, ClipDepth::ZeroToOne] {
            let m = clipmask(p, depth);
            for i in 0..6 {
                let outside = distance(p, plane(i, depth)) < 0.0;
                assert_eq!(m >> i & 1 == 1, outside, "{p:?} plane {i} {depth:?}");
            }
        }
    }
}

/// The area of a polygon of clip positions, in normalized device coordinates, in f64.
fn ndc_area(points: impl Iterator<Item = DVec4>) -> f64 {
    let p: Vec<(f64, f64)> = points.map(|p| (p.x / p.w, p.y / p.w)).collect();
    let n = p.len();
    (0..n)
        .map(|i| p[i].0 * p[(i + 1) % n].1 - p[(i + 1) % n].0 * p[i].1)
        .sum::<f64>()
        .abs()
        / 2.0
}

/// Against prism's own clipper in f64 with its guard band on the viewport (the same volume,
/// cut in another order and precision): the same region, every new vertex on the volume's
/// boundary, every corner inside kept bit for bit and in order, and varyings interpolated
/// exactly as the position.
#[test]
fn the_pieces_are_the_triangle_inside_the_view_volume() {
    let depth = ClipDepth::ZeroToOne;
    let reference = ClipVolume {
        depth,
        guard_x: 1.0,
        guard_y: 1.0,
    };
    let mut r = Values(0x2545_f491_4f6c_dd1d);
    let (mut cut, mut reference_area) = (0, 0.0);
    for _ in 0..20_000 {
        let tri = [0, 1, 2].map(|_| {
            let w = 0.5 + r.unit() * 1.5;
            let mut p = r.point(w);
            p.z = r.unit() * 1.2 * w - 0.1 * w;
            vertex(p)
        });
        let (result, poly) = clip(tri, depth);
        let v = tri.map(|v| ClipVertex {
            clip: v.clip.as_dvec4(),
            varyings: 0.0f32,
        });
        let codes = v.map(|v| reference.outcode(v.clip));
        let (mut exact, mut scratch) = (Vec::new(), Vec::new());
        let expected = crate::clip::clip_triangle(&reference, [&v[0], &v[1], &v[2]], codes, &mut exact, &mut scratch);
        let area = |poly: &[MesaVertex<Vec4>]| ndc_area(poly.iter().map(|v| v.clip.as_dvec4()));
        match result {
            ClipResult::Inside | ClipResult::Outside => assert_eq!(result, expected, "{tri:?}"),
            ClipResult::Clipped => {
                cut += 1;
                let want = match expected {
                    ClipResult::Clipped => ndc_area(exact.iter().map(|v| v.clip)),
                    ClipResult::Inside => ndc_area(v.iter().map(|v| v.clip)),
                    ClipResult::Outside => 0.0,
                };
                reference_area += want;
                assert!(
                    (area(&poly) - want).abs() <= 1e-4,
                    "{tri:?}: {} against {want}",
                    area(&poly)
                );
                for p in &poly {
                    assert_eq!(
                        p.varyings.to_array().map(f32::to_bits),
                        p.clip.to_array().map(f32::to_bits)
                    );
                    let tolerance = 1e-5 * p.clip.abs().max_element().max(1.0);
                    for i in 0..6 {
                        assert!(
                            distance(p.clip, plane(i, depth)) >= -tolerance,
                            "{tri:?}: {p:?} plane {i}"
                        );
                    }
                }
                // A corner on a plane comes out twice (again as the new vertex of the edge
                // coming in, at t = 1): the driver's zero-area piece.
                let mut kept: Vec<_> = poly.iter().filter(|p| tri.contains(p)).collect();
                kept.dedup();
                if kept.len() > 1 && kept.first() == kept.last() {
                    kept.pop();
                }
                let inside: Vec<_> = tri.iter().filter(|t| clipmask(t.clip, depth) == 0).collect();
                assert_eq!(kept.len(), inside.len(), "{tri:?}");
                let start = inside.iter().position(|t| *t == kept.first().copied().unwrap_or(t));
                for (k, p) in kept.iter().enumerate() {
                    assert_eq!(Some(*p), inside.get((k + start.unwrap_or(0)) % inside.len()).copied());
                }
            }
        }
    }
    assert!(
        cut > 10_000 && reference_area > 100.0,
        "{cut} cut, area {reference_area}"
    );
}

/// Two triangles sharing an edge that crosses one plane get the same new vertex on it, bit for
/// bit, whichever way round each has the edge: the pieces stay watertight. (Where earlier
/// planes have cut the edge already, the driver's pieces need not meet exactly, nor do these.)
#[test]
fn an_edge_two_triangles_share_is_cut_at_one_point() {
    let mut r = Values(0x1234_5678_9abc_def1);
    let depth = ClipDepth::NegativeOneToOne;
    let mut shared = 0;
    for _ in 0..60_000 {
        let [p, q, a, b] = [0, 1, 2, 3].map(|_| {
            let w = 0.5 + r.unit();
            vertex(r.point(w))
        });
        let planes = [p, q, a, b].iter().fold(0, |m, v| m | clipmask(v.clip, depth));
        // One plane, and no corner exactly on it (whose duplicates would sit on the edge).
        let i = planes.trailing_zeros() as usize;
        if planes.count_ones() != 1 || [p, q].iter().any(|v| distance(v.clip, plane(i, depth)) == 0.0) {
            continue;
        }
        let (_, one) = clip([p, q, a], depth);
        let (_, two) = clip([q, p, b], depth);
        let new = |poly: &[MesaVertex<Vec4>]| -> Vec<Vec4> {
            poly.iter()
                .filter(|v| ![p, q, a, b].contains(v))
                .map(|v| v.clip)
                .collect()
        };
        let (one, two) = (new(&one), new(&two));
        // The new vertices of the shared edge are those on the segment p–q.
        let on_edge = |c: &Vec4| {
            let (d, e) = ((*c - p.clip).as_dvec4(), (q.clip - p.clip).as_dvec4());
            let t = d.dot(e) / e.dot(e);
            (d - e * t).length() < 1e-5 * (1.0 + e.length())
        };
        for c in one.iter().filter(|c| on_edge(c)) {
            if clipmask(p.clip, depth) | clipmask(q.clip, depth) == 0 {
                continue;
            }
            if two.iter().any(&on_edge) {
                shared += 1;
                assert!(two.contains(c), "{p:?} {q:?}: {c:?} not in {two:?}");
            }
        }
    }
    assert!(shared > 1500, "{shared}");
}

#[test]
fn outside_one_plane_is_nothing_and_a_non_finite_distance_discards() {
    let depth = ClipDepth::NegativeOneToOne;
    let right = [[2.0, 0.0], [3.0, 0.5], [2.5, -0.5]].map(|[x, y]| vertex(Vec4::new(x, y, 0.0, 1.0)));
    assert_eq!(clip(right, depth).0, ClipResult::Outside);
    // w − x overflows to −∞ at the first corner: the driver drops the triangle.
    let huge = [
        Vec4::new(3e38, 0.0, 0.0, -3e38),
        Vec4::new(0.0, 0.0, 0.0, 1.0),
        Vec4::new(0.0, 0.5, 0.0, 1.0),
    ]
    .map(vertex);
    let (result, poly) = clip(huge, depth);
    assert_eq!((result, poly.len()), (ClipResult::Clipped, 0));
}
