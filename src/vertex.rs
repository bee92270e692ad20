//! Vertex shading (GL 4.6 §11.1): the vertex closure runs once per vertex of the draw.
//!
//! Input: the vertex array (any user type) and the vertex closure.
//! Output: one [`ShadedVertex`] per vertex: the clip-space position (`gl_Position`) and the
//! varyings. Each distinct vertex is shaded exactly once per draw, however many triangles share
//! it (GL's post-transform vertex cache, made total); vertices are shaded in parallel, and the
//! result does not depend on how the work is split.

use crate::interpolate::Varyings;
use glam::Vec4;
use prism_shaders::lanes::from_fn8;

/// A vertex after the vertex shader.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadedVertex<V> {
    /// `gl_Position`: the clip-space position.
    pub clip: Vec4,
    /// The vertex shader's outputs.
    pub varyings: V,
}

/// Vertices per parallel job: large enough that scheduling costs little next to shading.
const CHUNK: usize = 1024;

/// Runs `shader` on every vertex, in parallel, keeping vertex order.
pub fn shade_vertices<A, V, VS>(vertices: &[A], shader: &VS) -> Vec<ShadedVertex<V>>
where
    A: Sync,
    V: Varyings,
    VS: Fn(&A) -> (Vec4, V) + Sync,
{
    let mut out = Vec::new();
    let eight = |a: &[A; 8]| from_fn8(|l| shader(&a[l]));
    shade_vertices_into(vertices, shader, eight, &mut out);
    out
}

/// [`shade_vertices`] into `out` (replacing its contents, reusing its memory), eight vertices
/// at a time through `eight` (which must compute what eight calls of `one` do) and the last
/// one to seven through `one`. (The baseline SSE2 code of the slide shaders' `vertex8` is
/// the faster: compiled with AVX2 its transposes cost more than the wider lanes gain.)
pub fn shade_vertices_into<A, V, VS, VS8>(vertices: &[A], one: VS, eight: VS8, out: &mut Vec<ShadedVertex<V>>)
where
    A: Sync,
    V: Varyings,
    VS: Fn(&A) -> (Vec4, V) + Sync,
    VS8: Fn(&[A; 8]) -> [(Vec4, V); 8] + Sync,
{
    let shade = |out: &mut [ShadedVertex<V>], vertices: &[A]| shade_part(out, vertices, (&one, &eight));
    // Each chunk of vertices shades into its own part of `out`. Only what `out` lacks is
    // filled first, with a placeholder (the varyings whose components are all zero): a buffer
    // kept from the last draw of the same size is overwritten in place (filling all of it was
    // 4 ms a frame of a million triangles).
    let placeholder = ShadedVertex {
        clip: Vec4::ZERO,
        varyings: V::from_components(&vec![0.0; V::COMPONENTS]),
    };
    out.truncate(vertices.len());
    out.resize(vertices.len(), placeholder);
    if vertices.len() <= CHUNK {
        shade(out, vertices);
    } else {
        let chunks: Vec<_> = out.chunks_mut(CHUNK).zip(vertices.chunks(CHUNK)).collect();
        crate::parallel::map_items(chunks, |(out, vertices)| shade(out, vertices));
    }
}

/// `vertices` shaded into `out` in order: the whole groups of eight, then the rest one at a
/// time.
#[inline(always)]
fn shade_part<A, V, VS, VS8>(out: &mut [ShadedVertex<V>], vertices: &[A], (one, eight): (&VS, &VS8))
where
    V: Varyings,
    VS: Fn(&A) -> (Vec4, V),
    VS8: Fn(&[A; 8]) -> [(Vec4, V); 8],
{
    let mut groups = vertices.chunks_exact(8);
    let mut slots = out.chunks_exact_mut(8);
    for (o, a) in (&mut slots).zip(&mut groups) {
        let shaded = eight(a.try_into().expect("a chunk of eight"));
        for (o, (clip, varyings)) in o.iter_mut().zip(shaded) {
            *o = ShadedVertex { clip, varyings };
        }
    }
    for (o, a) in slots.into_remainder().iter_mut().zip(groups.remainder()) {
        let (clip, varyings) = one(a);
        *o = ShadedVertex { clip, varyings };
    }
}

/// Every component of every vertex's varyings moved `ulps` units in the last place, towards +∞
/// for positive `ulps` ([`State::varyings_ulps`](crate::state::State::varyings_ulps)): not a GL
/// step, a probe of how much a pixel depends on the vertex stage's last bit.
pub fn nudge_varyings<V: Varyings>(shaded: &mut [ShadedVertex<V>], ulps: i32) {
    let mut components = vec![0.0; V::COMPONENTS];
    for v in shaded {
        v.varyings.write_components(&mut components);
        for c in &mut components {
            *c = ulps_away(*c, ulps);
        }
        v.varyings = V::from_components(&components);
    }
}

/// `x` moved `ulps` steps along the ordered f32 values: `f32::next_up` (`next_down` for
/// negative counts) applied `|ulps|` times, in constant time. ±0 are one value (either moves to
/// the smallest subnormal of the step's sign), the infinities are the ends, NaN stays NaN.
pub fn ulps_away(x: f32, ulps: i32) -> f32 {
    if x.is_nan() || ulps == 0 {
        return x;
    }
    // The f32 values in order as integers: the magnitude's bits, negated for negative values.
    let infinity = i64::from(f32::INFINITY.to_bits());
    let bits = x.to_bits();
    let magnitude = i64::from(bits & 0x7fff_ffff);
    let key = if bits >> 31 == 0 { magnitude } else { -magnitude };
    let moved = (key + i64::from(ulps)).clamp(-infinity, infinity);
    if moved >= 0 {
        f32::from_bits(moved as u32)
    } else {
        -f32::from_bits((-moved) as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn each_vertex_is_shaded_once_in_order() {
        let calls = AtomicUsize::new(0);
        let verts: Vec<f32> = (0..5000).map(|i| i as f32).collect();
        let out = shade_vertices(&verts, &|&x: &f32| {
            calls.fetch_add(1, Ordering::Relaxed);
            (Vec4::new(x, 0.0, 0.0, 1.0), x * 2.0)
        });
        assert_eq!(calls.load(Ordering::Relaxed), 5000);
        assert!(
            out.iter()
                .enumerate()
                .all(|(i, v)| v.clip.x == i as f32 && v.varyings == 2.0 * i as f32)
        );
    }

    /// Whole groups of eight go to the eight-lane stage and the rest of each part one at a
    /// time, every vertex once and in its place, for draws small and large (a part is
    /// [`CHUNK`] vertices, the last part shorter), into a fresh buffer and a recycled one.
    #[test]
    fn groups_of_eight_and_the_rest_each_in_place() {
        let (ones, eights) = (AtomicUsize::new(0), AtomicUsize::new(0));
        let one = |&x: &f32| {
            ones.fetch_add(1, Ordering::Relaxed);
            (Vec4::new(x, 1.0, 0.0, 1.0), -x)
        };
        let eight = |a: &[f32; 8]| {
            eights.fetch_add(1, Ordering::Relaxed);
            from_fn8(|l| (Vec4::new(a[l], 8.0, 0.0, 1.0), -a[l]))
        };
        let mut out = Vec::new();
        for n in [0, 5, 8, 13, CHUNK, CHUNK + 3, 3 * CHUNK + 21, 7] {
            let verts: Vec<f32> = (0..n).map(|i| i as f32).collect();
            ones.store(0, Ordering::Relaxed);
            eights.store(0, Ordering::Relaxed);
            shade_vertices_into(&verts, one, eight, &mut out);
            assert_eq!(out.len(), n);
            let rest = |part: usize| part % 8;
            let parts: Vec<usize> = verts.chunks(CHUNK).map(<[f32]>::len).collect();
            let singles: usize = parts.iter().map(|&p| rest(p)).sum();
            assert_eq!(ones.load(Ordering::Relaxed), singles, "{n}");
            assert_eq!(eights.load(Ordering::Relaxed), (n - singles) / 8, "{n}");
            for (i, v) in out.iter().enumerate() {
                let in_part = i % CHUNK;
                let part_len = parts[i / CHUNK];
                let by_eight = in_part < part_len - rest(part_len);
                assert_eq!((v.clip.x, v.varyings), (i as f32, -(i as f32)), "{n}: {i}");
                assert_eq!(v.clip.y, if by_eight { 8.0 } else { 1.0 }, "{n}: {i}");
            }
        }
    }

    /// Against `next_up` and `next_down` applied one step at a time, on the values where the
    /// order of the f32s has its seams.
    #[test]
    fn ulps_away_is_next_up_repeated() {
        let mut values = vec![
            0.0,
            -0.0,
            f32::from_bits(1),
            -f32::from_bits(1),
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            f32::from_bits(0x007f_ffff),
            1.0,
            -1.0,
            0.99999994,
            f32::MAX,
            -f32::MAX,
            f32::INFINITY,
            f32::NEG_INFINITY,
            171.37,
            -3.5e-20,
        ];
        let mut seed = 0x9e37_79b9u32;
        for _ in 0..2000 {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            let v = f32::from_bits(seed);
            if !v.is_nan() {
                values.push(v);
            }
        }
        for &x in &values {
            for ulps in -40..=40i32 {
                let step = |v: f32| if ulps > 0 { v.next_up() } else { v.next_down() };
                let expected = (0..ulps.unsigned_abs()).fold(x, |v, _| step(v));
                let got = ulps_away(x, ulps);
                // ±0 are one value here; `next_up(-0.0)` and `next_up(0.0)` agree on everything else.
                let same = got.to_bits() == expected.to_bits() || (got == 0.0 && expected == 0.0);
                assert!(
                    same,
                    "{x:e} ({:#x}) by {ulps}: {got:e} against {expected:e}",
                    x.to_bits()
                );
            }
        }
        assert!(ulps_away(f32::NAN, 5).is_nan());
        assert_eq!(ulps_away(1.0, i32::MAX), f32::INFINITY);
        assert_eq!(ulps_away(-1.0, i32::MIN), f32::NEG_INFINITY);
        assert_eq!(ulps_away(1.0, i32::MIN), -4.0);
        assert_eq!(ulps_away(-0.0, 0).to_bits(), (-0.0f32).to_bits());
    }
}
