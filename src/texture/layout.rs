//! An environment from one image file: a cross of six faces, or an equirectangular panorama
//! resampled to six faces (the application side of GL 4.6 §8.13: what becomes the six faces of
//! [`CubeMap`], in GL's face table orientation).
//!
//! Inputs: an image file (any format `image` decodes: PNG, JPEG, Radiance `.hdr`, OpenEXR) and a
//! [`Layout`], given or detected from the aspect ratio. Output: a [`CubeMap`] whose faces read as
//! GL's face table says (`select.rs`), row 0 at `t = 0`.
//!
//! ## The crosses (the layout cmft, Unity and Blender read and write)
//!
//! The cube unfolded around +Z, seen from inside; each cell is one square face of `n` texels.
//!
//! ```text
//! horizontal cross, 4n × 3n        vertical cross, 3n × 4n
//!       +----+                           +----+
//!       | +Y |                           | +Y |
//! +----+----+----+----+             +----+----+----+
//! | -X | +Z | +X | -Z |             | -X | +Z | +X |
//! +----+----+----+----+             +----+----+----+
//!       | -Y |                           | -Y |
//!       +----+                           +----+
//!                                        | -Z |  (turned 180°)
//!                                        +----+
//! ```
//!
//! Every cell but the vertical cross's −Z is the GL face image as it is: its column runs along `s`
//! and its row along `t` (so in the cell `+X` runs from `+z` on the left to `−z` on the right,
//! `+Z` from `−x` to `+x`, `+Y` from `−z` at the top to `+z` at the bottom, `−Y` from `+z` to `−z`,
//! and the middle row's top edge is `+y`). Neighbouring cells share their edge, as on the cube.
//! The vertical cross's −Z cell hangs below −Y, so it shares −Y's bottom edge (`y = −1, z = −1`):
//! there it is the GL face turned 180°, texel `(i, j)` of the face at `(n−1−i, n−1−j)` of the cell.
//! The empty cells are ignored. Cells are copied bit for bit (after conversion to RGBA8).
//!
//! ## The equirectangular panorama
//!
//! Image coordinates `u, v` in `[0, 1]` (left to right, top row first) are longitude and
//! latitude of the direction `d`: `u = ½ + atan2(dx, dz)/2π`, `v = ½ − atan2(dy, √(dx² + dz²))/π`.
//! So the centre column looks along +Z, `u = ¾` along +X, `u = ¼` along −X, the left and right
//! edges along −Z, the top row is +Y and the bottom row −Y; the equator reads −X +Z +X −Z from left
//! to right, like the middle row of the horizontal cross (cmft's `latLongFromVec`).
//!
//! Each face texel `(i, j)` of face size `n` takes its centre's direction from GL's face table,
//! `s = (i + ½)/n`, `t = (j + ½)/n` ([`face_direction`]), in `f64`, and filters the panorama
//! bilinearly around it: `x = u·W − ½`, `y = v·H − ½`, columns wrapping around in longitude, rows
//! clamped at the poles. No mipmapping: a face smaller than `W/4` aliases fine detail.
//!
//! ## Storage, and what it costs
//!
//! [`CubeMap`] stores RGBA8 (unorm, no sRGB decode). Float images (`.hdr`, `.exr`) are converted
//! without tone mapping: each value is clamped to `[0, 1]` and rounded, `round(v·255)` (the
//! `image` crate's conversion); a panorama is filtered in `f32` first, on the unclamped values.
//! Images with no alpha get alpha 1. Limits: [`MAX_IMAGE_SIDE`] texels a side and
//! [`MAX_IMAGE_PIXELS`] in all for the decoded image (1 GiB as RGBA `f32`), and
//! [`MAX_RESAMPLED_SIZE`] for a resampled face (6·4096² texels are 2 GiB in [`CubeMap`]). A cube
//! map takes at most [`MAX_CUBE_MAP_BYTES`], so a face file may be [`MAX_FACE_SIZE`] texels a
//! side: its header is read, and a larger one refused, before it is decoded.

use std::io;
use std::path::{Path, PathBuf};

use glam::{DVec3, Vec4};
use image::{DynamicImage, ImageDecoder, Rgba32FImage, RgbaImage};
use rayon::prelude::*;

use super::error::ImageFault;
use super::{CubeMap, CubeMapError, Face, face_direction};

/// The largest width or height of an environment image, in texels.
pub const MAX_IMAGE_SIDE: u32 = 16384;

/// The most texels an environment image may have (`2^26`, e.g. 8192×8192 or a 2048-face cross).
pub const MAX_IMAGE_PIXELS: u64 = 1 << 26;

/// The largest face size an equirectangular panorama is resampled to.
pub const MAX_RESAMPLED_SIZE: u32 = 4096;

/// The largest face size [`equirect_face_size`] picks by itself.
pub const DEFAULT_RESAMPLED_CAP: u32 = 2048;

/// The bytes one texel of a [`CubeMap`] takes: RGBA8 for upload and an RGBA `f32` for sampling.
pub const CUBE_MAP_TEXEL_BYTES: u64 = 4 + 16;

/// The most memory a cube map may take: 2 GiB, faces of up to [`MAX_FACE_SIZE`] texels. GL's
/// [`MAX_SIZE`](super::MAX_SIZE) of 16384 would be 32 GB.
pub const MAX_CUBE_MAP_BYTES: u64 = 2 << 30;

/// The largest face size within [`MAX_CUBE_MAP_BYTES`]: 4230.
pub const MAX_FACE_SIZE: u32 = (MAX_CUBE_MAP_BYTES / (6 * CUBE_MAP_TEXEL_BYTES)).isqrt() as u32;

/// The bytes a cube map with faces of `size` texels takes: `6·size²·20` (`u64::MAX` past it).
pub const fn cube_map_bytes(size: u32) -> u64 {
    ((size as u64) * (size as u64)).saturating_mul(6 * CUBE_MAP_TEXEL_BYTES)
}

/// An image file's width and height from its header, without decoding it; `None` when the file
/// cannot be opened or its header read (the decoder then says why).
pub fn image_dimensions(path: &Path) -> Option<(u32, u32)> {
    let mut reader = image::ImageReader::open(path).ok()?.with_guessed_format().ok()?;
    // Only the header is read: the decoder's memory limit, which would refuse a huge image's
    // header before saying its size, is not needed.
    reader.no_limits();
    reader.into_dimensions().ok()
}

/// Refuses a face file whose header gives a side past [`MAX_FACE_SIZE`], before it is decoded.
pub(super) fn check_face_file(path: &Path) -> Result<(), CubeMapError> {
    match image_dimensions(path) {
        Some((width, height)) if width.max(height) > MAX_FACE_SIZE => Err(CubeMapError::FaceTooLarge {
            path: path.to_path_buf(),
            width,
            height,
        }),
        _ => Ok(()),
    }
}

/// How six cube faces are laid out in one image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Layout {
    /// 4×3 faces: `+Y` above `+Z`, the row `−X +Z +X −Z`, `−Y` below `+Z` (`"cross-horizontal"`).
    CrossHorizontal,
    /// 3×4 faces: `+Y`, the row `−X +Z +X`, `−Y`, then `−Z` turned 180° (`"cross-vertical"`).
    CrossVertical,
    /// A 2:1 latitude–longitude panorama, resampled to six faces (`"equirect"`).
    Equirect,
}

impl Layout {
    /// All layouts.
    pub const ALL: [Layout; 3] = [Layout::CrossHorizontal, Layout::CrossVertical, Layout::Equirect];

    /// The layout's name in scene files: `cross-horizontal`, `cross-vertical`, `equirect`.
    pub const fn name(self) -> &'static str {
        match self {
            Layout::CrossHorizontal => "cross-horizontal",
            Layout::CrossVertical => "cross-vertical",
            Layout::Equirect => "equirect",
        }
    }

    /// The layout called `name` (see [`Layout::name`]).
    pub fn from_name(name: &str) -> Option<Layout> {
        Layout::ALL.into_iter().find(|l| l.name() == name)
    }

    /// The layout of an image of this size by its exact aspect ratio: 4:3, 3:4 or 2:1.
    pub fn detect(width: u32, height: u32) -> Option<Layout> {
        let (w, h) = (u64::from(width), u64::from(height));
        match () {
            _ if w == 0 || h == 0 => None,
            _ if 3 * w == 4 * h => Some(Layout::CrossHorizontal),
            _ if 4 * w == 3 * h => Some(Layout::CrossVertical),
            _ if w == 2 * h => Some(Layout::Equirect),
            _ => None,
        }
    }

    /// The size in faces `(columns, rows)` of a cross; `None` for the panorama.
    pub const fn cells(self) -> Option<(u32, u32)> {
        match self {
            Layout::CrossHorizontal => Some((4, 3)),
            Layout::CrossVertical => Some((3, 4)),
            Layout::Equirect => None,
        }
    }

    /// Where `face` sits in a cross: `(column, row)` in faces, and whether it is turned 180°;
    /// `None` for the panorama.
    pub const fn cell(self, face: Face) -> Option<(u32, u32, bool)> {
        let (column, row) = match face {
            Face::PosY => (1, 0),
            Face::NegX => (0, 1),
            Face::PosZ => (1, 1),
            Face::PosX => (2, 1),
            Face::NegY => (1, 2),
            Face::NegZ => match self {
                Layout::CrossHorizontal => (3, 1),
                _ => (1, 3),
            },
        };
        match self {
            Layout::CrossHorizontal => Some((column, row, false)),
            Layout::CrossVertical => Some((column, row, matches!(face, Face::NegZ))),
            Layout::Equirect => None,
        }
    }
}

/// The face size a panorama `width` texels wide is resampled to by default: the power of two
/// nearest to `width/4` (the panorama's texels per 90° at the equator), in `1..=2048`.
pub fn equirect_face_size(width: u32) -> u32 {
    let quarter = (width / 4).max(1);
    let up = quarter.next_power_of_two();
    let nearest = if up - quarter > quarter - up / 2 { up / 2 } else { up };
    nearest.clamp(1, DEFAULT_RESAMPLED_CAP)
}

impl CubeMap {
    /// Loads an environment from one image file: a cross or a panorama ([`Layout`]; `None`
    /// detects it from the aspect ratio). `size` is the face size a panorama is resampled to
    /// (`None`: [`equirect_face_size`]); it is an error for a cross, whose faces have their size.
    pub fn from_image(
        path: impl AsRef<Path>,
        layout: Option<Layout>,
        size: Option<u32>,
    ) -> Result<CubeMap, CubeMapError> {
        let path = path.as_ref();
        let fault = |fault| CubeMapError::Image {
            path: path.to_path_buf(),
            fault,
        };
        let image = decode(path).map_err(fault)?;
        let (width, height) = (image.width(), image.height());
        let layout = match layout.or_else(|| Layout::detect(width, height)) {
            Some(layout) => layout,
            None => return Err(fault(ImageFault::UnknownLayout { width, height })),
        };
        match (layout, size) {
            (Layout::Equirect, size) => {
                let size = size.unwrap_or_else(|| equirect_face_size(width));
                check_resampled_size(size).map_err(fault)?;
                Ok(resample(&image.into_rgba32f(), size))
            }
            (_, Some(size)) => Err(fault(ImageFault::SizeForCross { layout, size })),
            (_, None) => cut_cross(&image.into_rgba8(), layout).map_err(fault),
        }
    }

    /// The cube map of a cross image ([`Layout::CrossHorizontal`] or [`Layout::CrossVertical`]).
    pub fn from_cross(image: &RgbaImage, layout: Layout) -> Result<CubeMap, CubeMapError> {
        cut_cross(image, layout).map_err(|fault| CubeMapError::Image {
            path: PathBuf::from("image data"),
            fault,
        })
    }

    /// The cube map of an equirectangular panorama, resampled to faces of `size` texels
    /// (`1..=`[`MAX_RESAMPLED_SIZE`]); values are clamped to `[0, 1]` after filtering.
    pub fn from_equirect(panorama: &Rgba32FImage, size: u32) -> Result<CubeMap, CubeMapError> {
        let fault = |fault| CubeMapError::Image {
            path: PathBuf::from("image data"),
            fault,
        };
        if panorama.width() == 0 || panorama.height() == 0 {
            return Err(fault(ImageFault::Empty));
        }
        check_resampled_size(size).map_err(fault)?;
        Ok(resample(panorama, size))
    }
}

/// Opens and decodes an image, refusing one past the limits before it is decoded.
fn decode(path: &Path) -> Result<DynamicImage, ImageFault> {
    let io_fault = |source: io::Error| match source.kind() {
        io::ErrorKind::NotFound => ImageFault::Missing,
        _ => ImageFault::Io(source),
    };
    let mut reader = image::ImageReader::open(path)
        .map_err(io_fault)?
        .with_guessed_format()
        .map_err(io_fault)?;
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(MAX_IMAGE_PIXELS * 16);
    reader.limits(limits);
    let decoder = reader.into_decoder().map_err(ImageFault::Decode)?;
    let (width, height) = decoder.dimensions();
    if width == 0 || height == 0 {
        return Err(ImageFault::Empty);
    }
    if width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE || u64::from(width) * u64::from(height) > MAX_IMAGE_PIXELS {
        return Err(ImageFault::TooLarge { width, height });
    }
    DynamicImage::from_decoder(decoder).map_err(ImageFault::Decode)
}

/// A resampled face size must be in `1..=MAX_RESAMPLED_SIZE`.
fn check_resampled_size(size: u32) -> Result<(), ImageFault> {
    if (1..=MAX_RESAMPLED_SIZE).contains(&size) {
        Ok(())
    } else {
        Err(ImageFault::ResampledSize { size })
    }
}

/// Copies the six cells of a cross into faces, turning the ones the layout turns.
fn cut_cross(image: &RgbaImage, layout: Layout) -> Result<CubeMap, ImageFault> {
    let (width, height) = image.dimensions();
    let not_square = ImageFault::CrossNotSquare { layout, width, height };
    let (columns, rows) = layout.cells().ok_or(ImageFault::NotACross)?;
    let n = width / columns;
    if n == 0 || width != n * columns || height != n * rows {
        return Err(not_square);
    }
    if n > super::MAX_SIZE {
        return Err(ImageFault::TooLarge { width, height });
    }
    let (n_us, stride) = (n as usize, width as usize * 4);
    let src = image.as_raw();
    let mut rgba8 = Vec::with_capacity(6 * n_us * n_us * 4);
    for face in Face::ALL {
        let (column, row, turned) = layout.cell(face).ok_or(ImageFault::NotACross)?;
        let (x0, y0) = (column as usize * n_us, row as usize * n_us);
        for j in 0..n_us {
            if turned {
                // Texel (i, j) of the face is texel (n-1-i, n-1-j) of the cell.
                let start = (y0 + n_us - 1 - j) * stride + x0 * 4;
                let cell_row = &src[start..start + n_us * 4];
                rgba8.extend(cell_row.chunks_exact(4).rev().flatten());
            } else {
                let start = (y0 + j) * stride + x0 * 4;
                rgba8.extend_from_slice(&src[start..start + n_us * 4]);
            }
        }
    }
    Ok(CubeMap::build(n, rgba8))
}

/// Resamples a panorama to six faces of `size` (in range), one face row per task.
fn resample(panorama: &Rgba32FImage, size: u32) -> CubeMap {
    let n = size as usize;
    let mut rgba8 = vec![0u8; 6 * n * n * 4];
    rgba8.par_chunks_mut(n * 4).enumerate().for_each(|(row, out)| {
        let (face, j) = (Face::ALL[row / n], row % n);
        let axes = FaceAxes::of(face);
        let t = (j as f64 + 0.5) / n as f64;
        for (i, texel) in out.chunks_exact_mut(4).enumerate() {
            let s = (i as f64 + 0.5) / n as f64;
            let value = sample_equirect(panorama, axes.direction(s, t));
            texel.copy_from_slice(&value.to_array().map(unorm8));
        }
    });
    CubeMap::build(size, rgba8)
}

/// A face's centre direction and its `s` and `t` axes, in `f64`, read off [`face_direction`].
struct FaceAxes {
    centre: DVec3,
    s_axis: DVec3,
    t_axis: DVec3,
}

impl FaceAxes {
    fn of(face: Face) -> FaceAxes {
        // face_direction is N + sc·S + tc·T with entries 0 and ±1: these differences are exact.
        let centre = face_direction(face, 0.5, 0.5).as_dvec3();
        FaceAxes {
            centre,
            s_axis: face_direction(face, 1.0, 0.5).as_dvec3() - centre,
            t_axis: face_direction(face, 0.5, 1.0).as_dvec3() - centre,
        }
    }

    /// The direction through `(s, t)`: `N + (2s − 1)·S + (2t − 1)·T`.
    fn direction(&self, s: f64, t: f64) -> DVec3 {
        self.centre + (2.0 * s - 1.0) * self.s_axis + (2.0 * t - 1.0) * self.t_axis
    }
}

/// The panorama's bilinear value in direction `d` (not zero): longitude wraps, latitude clamps.
fn sample_equirect(panorama: &Rgba32FImage, d: DVec3) -> Vec4 {
    use std::f64::consts::{PI, TAU};
    let (w, h) = (panorama.width() as i64, panorama.height() as i64);
    let u = 0.5 + d.x.atan2(d.z) / TAU;
    let v = 0.5 - d.y.atan2(d.x.hypot(d.z)) / PI;
    let (x, y) = (u * w as f64 - 0.5, v * h as f64 - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (a, b) = ((x - x0) as f32, (y - y0) as f32);
    let column = |k: i64| (x0 as i64 + k).rem_euclid(w) as u32;
    let row = |k: i64| (y0 as i64 + k).clamp(0, h - 1) as u32;
    let texel = |c: u32, r: u32| Vec4::from_array(panorama.get_pixel(c, r).0);
    let top = texel(column(0), row(0)).lerp(texel(column(1), row(0)), a);
    let bottom = texel(column(0), row(1)).lerp(texel(column(1), row(1)), a);
    top.lerp(bottom, b)
}

/// `round(clamp(v, 0, 1)·255)`, the `image` crate's float-to-8-bit rule (NaN becomes 255).
#[inline]
fn unorm8(v: f32) -> u8 {
    let clamped = if v < 1.0 { v.max(0.0) } else { 1.0 };
    (clamped * 255.0).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detects_layouts_by_exact_aspect() {
        assert_eq!(Layout::detect(1024, 768), Some(Layout::CrossHorizontal));
        assert_eq!(Layout::detect(768, 1024), Some(Layout::CrossVertical));
        assert_eq!(Layout::detect(2048, 1024), Some(Layout::Equirect));
        for (w, h) in [(1000, 700), (1024, 767), (0, 0), (5, 0), (1, 1)] {
            assert_eq!(Layout::detect(w, h), None, "{w}x{h}");
        }
        for l in Layout::ALL {
            assert_eq!(Layout::from_name(l.name()), Some(l));
        }
    }

    #[test]
    fn default_face_size_is_the_nearest_power_of_two_to_a_quarter() {
        let cases = [
            (1, 1),
            (8, 2),
            (1000, 256),
            (4096, 1024),
            (6000, 1024),
            (7000, 2048),
            (1 << 16, 2048),
        ];
        for (width, size) in cases {
            assert_eq!(equirect_face_size(width), size, "width {width}");
        }
    }

    #[test]
    fn crosses_place_each_face_once() {
        for layout in [Layout::CrossHorizontal, Layout::CrossVertical] {
            let (columns, rows) = layout.cells().unwrap();
            let mut cells: Vec<(u32, u32)> = Face::ALL
                .iter()
                .map(|&f| layout.cell(f).map(|(c, r, _)| (c, r)).unwrap())
                .collect();
            assert!(cells.iter().all(|&(c, r)| c < columns && r < rows));
            cells.sort();
            cells.dedup();
            assert_eq!(cells.len(), 6, "{layout:?}");
        }
        assert_eq!(Layout::Equirect.cell(Face::PosX), None);
    }

    #[test]
    fn unorm8_clamps_and_rounds() {
        let cases = [
            (-1.0, 0),
            (0.0, 0),
            (0.6 / 255.0, 1),
            (0.5, 128),
            (1.0, 255),
            (7.5, 255),
            (f32::NAN, 255),
        ];
        for (v, b) in cases {
            assert_eq!(unorm8(v), b, "{v}");
        }
    }
}
