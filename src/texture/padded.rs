//! Cube faces stored with a one-texel border, so that a bilinear 2×2 footprint is always four
//! reads at fixed offsets, with no test at a face's edge (what SwiftShader's
//! `Blitter::updateBorders` does).
//!
//! Each face of `n × n` texels becomes `(n + 2) × (n + 2)`: texel `(i, j)` for `i, j` in
//! `-1..=n`. The border holds exactly what the edge-aware sampler (`sampler.rs`) would fetch
//! there:
//! - seamless: the neighbouring face's texel ([`CubeMap::seamless_index`]), and at each corner the
//!   average of the three texels of the corner's quad that exist, summed in the same order;
//! - clamped (`CLAMP_TO_EDGE` per face): the nearest texel of the face itself.
//!
//! So a lookup through the padded faces gives the same bits as one through the unpadded ones.
//! Each copy is built on first use and kept: a scene that never samples seamlessly never pays
//! for the seamless copy.
//!
//! A copy also keeps each channel as a plane of its own ([`PaddedFaces::plane`], built on
//! first use, as Mesa's and SwiftShader's samplers keep planar formats): a lookup of one
//! channel then reads its footprint as two pairs of neighbouring floats, a quarter of the bytes.

use std::sync::OnceLock;

use glam::Vec4;

use super::Face;
use super::cubemap::CubeMap;
use super::sampler::corner_average;

/// Six faces with borders, in GL order.
#[derive(Clone)]
pub(crate) struct PaddedFaces {
    /// Texels per padded row: the face size plus two.
    pub stride: usize,
    /// `6 · stride²` texels; padded texel `(i, j)` of face `f` is at
    /// `(f·stride + j + 1)·stride + i + 1`.
    pub texels: Vec<Vec4>,
    /// Channel `c` of `texels`, in the same order, once a lookup has asked for it.
    planes: [OnceLock<Vec<f32>>; 4],
}

impl PaddedFaces {
    /// The padded copy of `map`'s faces, with seamless or clamped borders.
    pub fn build(map: &CubeMap, seamless: bool) -> PaddedFaces {
        let n = map.size() as i32;
        let stride = n as usize + 2;
        let mut texels = Vec::with_capacity(6 * stride * stride);
        for face in Face::ALL {
            for j in -1..=n {
                if (0..n).contains(&j) {
                    // A row of the face: its texels as they are, one border texel each side.
                    texels.push(border_texel(map, face, -1, j, seamless));
                    texels.extend_from_slice(map.texel_run(map.index(face, 0, j), n as usize));
                    texels.push(border_texel(map, face, n, j, seamless));
                } else {
                    texels.extend((-1..=n).map(|i| border_texel(map, face, i, j, seamless)));
                }
            }
        }
        PaddedFaces {
            stride,
            texels,
            planes: Default::default(),
        }
    }

    /// Channel `c` (0..4) of every padded texel, at the texel's index: padded texel `k`'s
    /// channel `c` is `plane(c)[k]`. Built on the first call for `c`.
    pub fn plane(&self, c: usize) -> &[f32] {
        self.planes[c].get_or_init(|| self.texels.iter().map(|t| t[c]).collect())
    }
}

/// Texel `(i, j)` of `face`, `i, j` in `-1..=size`, as the edge-aware sampler reads it.
fn border_texel(map: &CubeMap, face: Face, i: i32, j: i32, seamless: bool) -> Vec4 {
    let n = map.size() as i32;
    let inside = |k: i32| (0..n).contains(&k);
    if !seamless {
        return *map.texel_at(map.index(face, i.clamp(0, n - 1), j.clamp(0, n - 1)));
    }
    if inside(i) || inside(j) {
        return map.seamless_index(face, i, j).map_or(Vec4::ZERO, |k| *map.texel_at(k));
    }
    // A corner: only the quad with its origin at (i0, j0) below reads it.
    let (i0, j0) = (if i < 0 { -1 } else { n - 1 }, if j < 0 { -1 } else { n - 1 });
    let quad = [(i0, j0), (i0 + 1, j0), (i0, j0 + 1), (i0 + 1, j0 + 1)]
        .map(|(i, j)| map.seamless_index(face, i, j).map(|k| *map.texel_at(k)));
    corner_average(&quad)
}

#[cfg(test)]
mod tests {
    /// Each channel plane holds, at every padded texel's index, that texel's channel (borders
    /// and corners included), for both border kinds' copies, and is built once.
    #[test]
    fn a_plane_is_its_channel_of_every_padded_texel() {
        // The procedural environment: its channels differ from texel to texel and from each
        // other, so a plane of the wrong channel shows.
        let map = crate::texture::environment::default_environment(16);
        let size = map.size() as usize;
        for seamless in [false, true] {
            let padded = map.padded(seamless);
            assert_eq!(padded.texels.len(), 6 * (size + 2) * (size + 2));
            for c in 0..4 {
                let plane = padded.plane(c);
                assert_eq!(plane.len(), padded.texels.len());
                for (k, t) in padded.texels.iter().enumerate() {
                    assert_eq!(plane[k].to_bits(), t[c].to_bits(), "channel {c} of texel {k}");
                }
                assert!(std::ptr::eq(plane, padded.plane(c)), "built once");
            }
        }
    }
}
