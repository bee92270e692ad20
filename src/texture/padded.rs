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
//!
//! And it can keep its texels as the RGBA8 bytes they came from ([`PaddedFaces::packed`], one
//! `u32` a texel: a quarter of the floats, and one array for the four channels instead of a
//! plane each), which the AVX2 kernel turns back into the very floats the texels hold
//! (`unorm8`). Where the floats miss the caches more than the decoding costs, lookups read
//! them ([`TexelStore`]: whole texels where the lookups scatter over the map, everything on
//! large maps).

use std::sync::OnceLock;

use glam::Vec4;

use super::Face;
use super::cubemap::CubeMap;
use super::sampler::corner_average;

/// Six faces with borders, in GL order, each copy built on its first use: the float texels,
/// their channel planes, the RGBA8 bytes.
#[derive(Clone)]
pub(crate) struct PaddedFaces {
    /// Texels per padded row: the face size plus two.
    pub stride: usize,
    /// Whether the borders are seamless.
    seamless: bool,
    /// `6 · stride²` texels; padded texel `(i, j)` of face `f` is at
    /// `(f·stride + j + 1)·stride + i + 1`.
    texels: OnceLock<Vec<Vec4>>,
    /// Channel `c` of `texels`, in the same order.
    planes: [OnceLock<Vec<f32>>; 4],
    /// The texels' RGBA8 bytes, in the same order.
    packed: OnceLock<Vec<u32>>,
}

/// Which copy of a map's texels the AVX2 kernel's bilinear lookups read: the same bits from
/// either (the tests compare both with the scalar sampler), a different speed, which depends on
/// how the lookups move over the map. A single-channel lookup's footprint is two pairs of
/// floats from the channel's plane, as many bytes as its RGBA8 texels, so the bytes save it no
/// memory traffic, only cache space across the three planes, and their decoding costs. A whole
/// texel's footprint is four times smaller as bytes, which pays where the footprints miss the
/// caches as floats.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TexelStore {
    /// For lookups whose directions jump across the map from pixel to pixel (a curved
    /// surface's reflection and refraction): whole texels from the bytes at every size, single
    /// channels from the bytes from [`BYTES_FROM_SIZE`] and from the planes below it. The
    /// default.
    #[default]
    Scattered,
    /// For lookups whose neighbouring pixels read neighbouring texels (the sky box, about a
    /// texel a pixel or less): the floats below [`BYTES_FROM_SIZE`], whose footprints stay in
    /// the caches there, and everything from the bytes from it, where the float copy would
    /// cost more memory and build time than its lookups save in a render of a few frames
    /// (docs/performance.md).
    Coherent,
    /// The floats, and a channel lookup the channel's plane.
    Floats,
    /// The RGBA8 bytes, decoded in the kernel.
    Bytes,
}

/// The face size from which [`TexelStore::Scattered`] reads single channels and
/// [`TexelStore::Coherent`] everything from the bytes. Measured on an AMD EPYC Zen 3 (512 KB of
/// L2 a core, 32 MB of L3 for both cores), `PRISM_TEXELS` alternated, tiles, one thread, the
/// least of six to eight runs: on the chromatic sphere with `[environment] size`, every lookup
/// from the bytes against the floats 4.7 % slower with 256² faces (6.3 MB of floats), 2 % faster
/// with 384², 6 % with 512², 17 % with 1024² and 15 % with 2048²; its channel lookups alone
/// from the bytes 7 % slower with 256² faces.
pub const BYTES_FROM_SIZE: u32 = 512;

impl TexelStore {
    /// The store `PRISM_TEXELS` names (`floats` or `bytes`), else [`TexelStore::Scattered`].
    pub fn from_env() -> TexelStore {
        match std::env::var("PRISM_TEXELS").as_deref() {
            Ok("floats") => TexelStore::Floats,
            Ok("bytes") => TexelStore::Bytes,
            _ => TexelStore::Scattered,
        }
    }

    /// The store for coherent lookups where this is the default: [`TexelStore::Coherent`]
    /// for [`TexelStore::Scattered`], an override as it is.
    pub fn coherent(self) -> TexelStore {
        match self {
            TexelStore::Scattered => TexelStore::Coherent,
            other => other,
        }
    }

    /// Whether whole-texel lookups of a map of `size`² faces read its bytes.
    pub fn whole_bytes(self, size: u32) -> bool {
        match self {
            TexelStore::Scattered | TexelStore::Bytes => true,
            TexelStore::Coherent => size >= BYTES_FROM_SIZE,
            TexelStore::Floats => false,
        }
    }

    /// Whether single-channel lookups of a map of `size`² faces read its bytes.
    pub fn channel_bytes(self, size: u32) -> bool {
        match self {
            TexelStore::Scattered | TexelStore::Coherent => size >= BYTES_FROM_SIZE,
            TexelStore::Floats => false,
            TexelStore::Bytes => true,
        }
    }
}

/// The unorm float of byte `b` (given as a float), `b / 255` correctly rounded, as
/// `CubeMap::build` stores it, with two products and a sum instead of a division: `b · HI` is
/// exact (`HI` = 257·2⁻¹⁶ has nine significant bits), and the one rounding of the sum with
/// `b · LO` lands where the division's does for all 256 bytes (tested). The AVX2 kernel does
/// these three operations in eight lanes; this scalar form is what the tests check.
#[cfg(test)]
pub(crate) fn unorm8(b: f32) -> f32 {
    b * UNORM8_HI + b * UNORM8_LO
}

/// 257·2⁻¹⁶, the leading bits of 1/255.
pub(crate) const UNORM8_HI: f32 = f32::from_bits(0x3b80_8000);
/// 1/255 − [`UNORM8_HI`], rounded to a float.
pub(crate) const UNORM8_LO: f32 = f32::from_bits(0x3380_8081);

/// Where a padded texel comes from.
enum Source {
    /// The map's texel at this flat index.
    Texel(usize),
    /// No texel: transparent black.
    Zero,
    /// A seamless corner: the average of these texels of its quad (those that exist).
    Corner([Option<usize>; 4]),
}

impl PaddedFaces {
    /// The padded copies of the faces of a map of `size`, with seamless or clamped borders;
    /// none built yet. Each method takes `map`, the map they are of, to build its copy from on
    /// its first call.
    pub fn new(size: u32, seamless: bool) -> PaddedFaces {
        PaddedFaces {
            stride: size as usize + 2,
            seamless,
            texels: OnceLock::new(),
            planes: Default::default(),
            packed: OnceLock::new(),
        }
    }

    /// Every padded texel as floats.
    pub fn texels(&self, map: &CubeMap) -> &[Vec4] {
        debug_assert_eq!(map.size() as usize + 2, self.stride, "the map this copy is of");
        self.texels.get_or_init(|| {
            layout(map, self.seamless, |source| match source {
                Source::Texel(k) => *map.texel_at(k),
                Source::Zero => Vec4::ZERO,
                Source::Corner(quad) => corner_average(&quad.map(|k| k.map(|k| *map.texel_at(k)))),
            })
        })
    }

    /// Channel `c` (0..4) of every padded texel, at the texel's index: padded texel `k`'s
    /// channel `c` is `plane(map, c)[k]`.
    pub fn plane(&self, map: &CubeMap, c: usize) -> &[f32] {
        self.planes[c].get_or_init(|| self.texels(map).iter().map(|t| t[c]).collect())
    }

    /// Every padded texel as its four RGBA8 bytes in one `u32` (red in the low byte), at the
    /// texel's index: their `unorm8` floats are the texel's, except at the four corners of
    /// each face of a seamless copy. Those hold averages, which are no byte's float, and are
    /// zero here, so a lookup whose bilinear footprint covers one (its first texel `(i0, j0)`
    /// with both at −1 or `n − 1`) must not read them.
    pub fn packed(&self, map: &CubeMap) -> &[u32] {
        debug_assert_eq!(map.size() as usize + 2, self.stride, "the map this copy is of");
        self.packed.get_or_init(|| {
            layout(map, self.seamless, |source| match source {
                Source::Texel(k) => u32::from_le_bytes(map.rgba8_at(k)),
                Source::Zero | Source::Corner(_) => 0,
            })
        })
    }
}

/// The padded texels of `map`'s faces in order, each `texel(where it comes from)`.
fn layout<T>(map: &CubeMap, seamless: bool, texel: impl Fn(Source) -> T) -> Vec<T> {
    let n = map.size() as i32;
    let stride = n as usize + 2;
    let mut texels = Vec::with_capacity(6 * stride * stride);
    for face in Face::ALL {
        for j in -1..=n {
            if (0..n).contains(&j) {
                // A row of the face: its texels as they are, one border texel each side.
                let start = map.index(face, 0, j);
                texels.push(texel(border(map, face, -1, j, seamless)));
                texels.extend((start..start + n as usize).map(|k| texel(Source::Texel(k))));
                texels.push(texel(border(map, face, n, j, seamless)));
            } else {
                texels.extend((-1..=n).map(|i| texel(border(map, face, i, j, seamless))));
            }
        }
    }
    texels
}

/// Where texel `(i, j)` of `face`, `i, j` in `-1..=size`, comes from, as the edge-aware
/// sampler reads it.
fn border(map: &CubeMap, face: Face, i: i32, j: i32, seamless: bool) -> Source {
    let n = map.size() as i32;
    let inside = |k: i32| (0..n).contains(&k);
    if !seamless {
        return Source::Texel(map.index(face, i.clamp(0, n - 1), j.clamp(0, n - 1)));
    }
    if inside(i) || inside(j) {
        return map.seamless_index(face, i, j).map_or(Source::Zero, Source::Texel);
    }
    // A corner: only the quad with its origin at (i0, j0) below reads it.
    let (i0, j0) = (if i < 0 { -1 } else { n - 1 }, if j < 0 { -1 } else { n - 1 });
    let quad = [(i0, j0), (i0 + 1, j0), (i0, j0 + 1), (i0 + 1, j0 + 1)];
    Source::Corner(quad.map(|(i, j)| map.seamless_index(face, i, j)))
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
            let texels = padded.texels(&map);
            assert_eq!(texels.len(), 6 * (size + 2) * (size + 2));
            assert!(std::ptr::eq(texels, padded.texels(&map)), "built once");
            for c in 0..4 {
                let plane = padded.plane(&map, c);
                assert_eq!(plane.len(), texels.len());
                for (k, t) in texels.iter().enumerate() {
                    assert_eq!(plane[k].to_bits(), t[c].to_bits(), "channel {c} of texel {k}");
                }
                assert!(std::ptr::eq(plane, padded.plane(&map, c)), "built once");
            }
        }
    }

    /// The products and sum give the division `CubeMap::build` does, for every byte.
    #[test]
    fn unorm8_is_the_correctly_rounded_quotient_for_every_byte() {
        for b in 0..=255u8 {
            let want = b as f32 / 255.0;
            assert_eq!(super::unorm8(f32::from(b)).to_bits(), want.to_bits(), "byte {b}");
            // An independent reference: the quotient in f64, rounded once to f32.
            assert_eq!(want.to_bits(), ((f64::from(b) / 255.0) as f32).to_bits(), "byte {b}");
        }
        assert_eq!(super::UNORM8_HI, 257.0 / 65536.0);
        assert_eq!(
            f64::from(super::UNORM8_LO),
            (1.0 / 255.0 - 257.0 / 65536.0) as f32 as f64
        );
    }

    /// The packed copy holds every padded texel's own bytes (borders included), decoding to
    /// its float, and zero at a seamless copy's corners and only there; it is built once.
    #[test]
    fn packed_texels_decode_to_the_float_texels() {
        for size in [1, 2, 5, 16] {
            // Bytes of every value, 0 and 255 included, differing from texel to texel and face
            // to face.
            let face = |f: u32| -> Vec<u8> { (0..size * size * 4).map(|k| (k * 97 + 13 + f * 41) as u8).collect() };
            let faces: Vec<Vec<u8>> = (0..6).map(face).collect();
            let map = super::CubeMap::from_rgba8(size, std::array::from_fn(|f| &faces[f][..])).unwrap();
            let (stride, n) = (size as usize + 2, size as i32);
            for seamless in [false, true] {
                let padded = map.padded(seamless);
                let packed = padded.packed(&map);
                assert_eq!(packed.len(), padded.texels(&map).len());
                for (k, (&p, t)) in packed.iter().zip(padded.texels(&map)).enumerate() {
                    let local = k % (stride * stride);
                    let (i, j) = ((local % stride) as i32 - 1, (local / stride) as i32 - 1);
                    if seamless && [-1, n].contains(&i) && [-1, n].contains(&j) {
                        assert_eq!(p, 0, "corner {i},{j} of size {size}");
                    } else {
                        let decoded = p.to_le_bytes().map(|b| super::unorm8(f32::from(b)).to_bits());
                        assert_eq!(decoded, t.to_array().map(f32::to_bits), "{i},{j} of size {size}");
                    }
                }
                assert!(std::ptr::eq(packed, padded.packed(&map)), "built once");
            }
        }
    }

    #[test]
    fn the_stores_read_bytes_where_measured() {
        use super::{BYTES_FROM_SIZE, TexelStore};
        use crate::texture::MAX_SIZE;
        // At the smallest size, just below and at the threshold, and the largest.
        let sizes = [1, BYTES_FROM_SIZE - 1, BYTES_FROM_SIZE, MAX_SIZE];
        for (store, whole, channel) in [
            (TexelStore::Scattered, [true; 4], [false, false, true, true]),
            (
                TexelStore::Coherent,
                [false, false, true, true],
                [false, false, true, true],
            ),
            (TexelStore::Floats, [false; 4], [false; 4]),
            (TexelStore::Bytes, [true; 4], [true; 4]),
        ] {
            assert_eq!(sizes.map(|n| store.whole_bytes(n)), whole, "{store:?}");
            assert_eq!(sizes.map(|n| store.channel_bytes(n)), channel, "{store:?}");
        }
        assert_eq!(TexelStore::default().coherent(), TexelStore::Coherent);
        assert_eq!(TexelStore::Floats.coherent(), TexelStore::Floats);
        assert_eq!(TexelStore::Bytes.coherent(), TexelStore::Bytes);
    }
}
