//! Vertex shading (GL 4.6 §11.1): the vertex closure runs once per vertex of the draw.
//!
//! Input: the vertex array (any user type) and the vertex closure.
//! Output: one [`ShadedVertex`] per vertex: the clip-space position (`gl_Position`) and the
//! varyings. Each distinct vertex is shaded exactly once per draw, however many triangles share
//! it (GL's post-transform vertex cache, made total); vertices are shaded in parallel, and the
//! result does not depend on how the work is split.

use crate::interpolate::Varyings;
use glam::Vec4;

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
    shade_vertices_into(vertices, shader, &mut out);
    out
}

/// [`shade_vertices`] into `out` (replacing its contents, reusing its memory).
pub fn shade_vertices_into<A, V, VS>(vertices: &[A], shader: &VS, out: &mut Vec<ShadedVertex<V>>)
where
    A: Sync,
    V: Varyings,
    VS: Fn(&A) -> (Vec4, V) + Sync,
{
    let shade = |a: &A| {
        let (clip, varyings) = shader(a);
        ShadedVertex { clip, varyings }
    };
    if vertices.len() <= CHUNK {
        out.clear();
        out.extend(vertices.iter().map(shade));
    } else {
        // Each chunk of vertices shades into its own part of `out`. Only what `out` lacks is
        // filled first, with a placeholder (the varyings whose components are all zero): a
        // buffer kept from the last draw of the same size is overwritten in place (filling all
        // of it was 4 ms a frame of a million triangles).
        let placeholder = ShadedVertex {
            clip: Vec4::ZERO,
            varyings: V::from_components(&vec![0.0; V::COMPONENTS]),
        };
        out.truncate(vertices.len());
        out.resize(vertices.len(), placeholder);
        let chunks: Vec<_> = out.chunks_mut(CHUNK).zip(vertices.chunks(CHUNK)).collect();
        crate::parallel::map_items(chunks, |(out, vertices)| {
            for (o, a) in out.iter_mut().zip(vertices) {
                *o = shade(a);
            }
        });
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
}
