//! The images the renderers hand the oracle, and the diff images it writes back.
//!
//! Inputs: an [`Rgba8Image`] (colour) and optionally a [`CoverageImage`] (which object drew
//! each pixel) from each renderer. Outputs: PNG files written atomically by
//! [`write_diff_images`] — the amplified difference, the FLIP heatmap and the coverage
//! difference.

use std::fmt;
use std::fs;
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};

use image::ImageEncoder;
use image::codecs::png::PngEncoder;

use super::flip::magma_rgb8;
use super::metrics::flip_error_map;
use super::{CompareError, check_inputs};

/// A colour image: 8-bit RGBA, rows top first, 4 bytes per pixel, tightly packed.
///
/// Colours are taken as sRGB-encoded (what a `Rgba8UnormSrgb` target or a PNG holds), which is
/// what FLIP expects.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rgba8Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 4` bytes: R, G, B, A per pixel, top row first.
    pub data: Vec<u8>,
}

impl Rgba8Image {
    /// An image with every pixel set to `rgba`.
    pub fn filled(width: u32, height: u32, rgba: [u8; 4]) -> Self {
        let count = width as usize * height as usize;
        Self {
            width,
            height,
            data: rgba.repeat(count),
        }
    }

    /// The pixel at (`x`, `y`), or `None` outside the image (or if `data` is short).
    #[inline]
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        let i = self.index(x, y)? * 4;
        self.data.get(i..i + 4).map(|p| [p[0], p[1], p[2], p[3]])
    }

    /// Sets the pixel at (`x`, `y`); returns `false` (and changes nothing) outside the image.
    #[inline]
    pub fn set_pixel(&mut self, x: u32, y: u32, rgba: [u8; 4]) -> bool {
        let Some(i) = self.index(x, y) else {
            return false;
        };
        match self.data.get_mut(i * 4..i * 4 + 4) {
            Some(p) => {
                p.copy_from_slice(&rgba);
                true
            }
            None => false,
        }
    }

    /// The RGB bytes (alpha dropped), the layout FLIP takes.
    pub fn to_rgb(&self) -> Vec<u8> {
        self.data.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect()
    }

    #[inline]
    fn index(&self, x: u32, y: u32) -> Option<usize> {
        (x < self.width && y < self.height).then(|| y as usize * self.width as usize + x as usize)
    }
}

impl From<image::RgbaImage> for Rgba8Image {
    fn from(img: image::RgbaImage) -> Self {
        let (width, height) = img.dimensions();
        Self {
            width,
            height,
            data: img.into_raw(),
        }
    }
}

/// Which object covers each pixel: `0` = not covered, otherwise object id + 1.
///
/// Rows top first, one `u32` per pixel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CoverageImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` entries, top row first; 0 = not covered, else object id + 1.
    pub ids: Vec<u32>,
    /// The triangle of that object covering each pixel (its index in the draw, GL's
    /// `gl_PrimitiveID`), same layout; empty where the renderer does not report triangles.
    pub primitives: Vec<u32>,
    /// A multisampled image's ids of every sample: per pixel, top row first, its samples in
    /// order (`width * height * n`); `ids` are then sample 0's. Empty for one sample a pixel.
    pub samples: Vec<u32>,
}

impl CoverageImage {
    /// An image where no pixel is covered.
    pub fn empty(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            ids: vec![0; width as usize * height as usize],
            primitives: Vec::new(),
            samples: Vec::new(),
        }
    }

    /// The entry at (`x`, `y`), or `None` outside the image.
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> Option<u32> {
        (x < self.width && y < self.height)
            .then(|| self.ids.get(y as usize * self.width as usize + x as usize).copied())
            .flatten()
    }

    /// Sets the entry at (`x`, `y`); returns `false` (and changes nothing) outside the image.
    #[inline]
    pub fn set(&mut self, x: u32, y: u32, id: u32) -> bool {
        if x >= self.width || y >= self.height {
            return false;
        }
        match self.ids.get_mut(y as usize * self.width as usize + x as usize) {
            Some(v) => {
                *v = id;
                true
            }
            None => false,
        }
    }
}

/// How much [`write_diff_images`] amplifies the absolute difference: a 1/255 step shows as 16,
/// and any difference of 16/255 or more is full intensity.
pub const DIFF_AMPLIFY: u8 = 16;

/// Coverage-difference colours (RGB) used by [`write_diff_images`].
pub mod coverage_colors {
    /// Neither image covers the pixel.
    pub const NEITHER: [u8; 3] = [0, 0, 0];
    /// Both cover it with the same object.
    pub const SAME: [u8; 3] = [128, 128, 128];
    /// Only A covers it.
    pub const ONLY_A: [u8; 3] = [0, 255, 0];
    /// Only B covers it.
    pub const ONLY_B: [u8; 3] = [255, 0, 255];
    /// Both cover it, with different objects.
    pub const DIFFERENT: [u8; 3] = [255, 255, 0];
}

/// The files [`write_diff_images`] wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DiffImages {
    /// `{name}-difference.png`: `|a - b| * DIFF_AMPLIFY` per RGB channel, saturated, opaque.
    /// Alpha differences are not drawn (the report has them).
    pub difference: PathBuf,
    /// `{name}-flip.png`: the FLIP error map through the magma colour map (black = no error).
    pub flip: PathBuf,
    /// `{name}-coverage.png`, when coverage images were given: see [`coverage_colors`].
    pub coverage: Option<PathBuf>,
}

/// Why [`write_diff_images`] failed.
#[derive(Debug)]
pub enum WriteError {
    /// The inputs do not fit together (sizes, data lengths).
    Inputs(CompareError),
    /// `name` is empty or contains a path separator.
    BadName(String),
    /// The directory does not exist or is not a directory.
    NotADirectory(PathBuf),
    /// Writing, encoding or renaming a file failed.
    Io {
        /// The file being written.
        path: PathBuf,
        /// The underlying error.
        source: io::Error,
    },
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Inputs(e) => write!(f, "cannot write diff images: {e}"),
            Self::BadName(n) => write!(f, "bad diff image name {n:?}: must be a plain file stem"),
            Self::NotADirectory(d) => write!(f, "{} is not an existing directory", d.display()),
            Self::Io { path, source } => write!(f, "writing {}: {source}", path.display()),
        }
    }
}

impl std::error::Error for WriteError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Inputs(e) => Some(e),
            Self::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Writes the diff images of `a` (reference) against `b` (test) into the existing directory
/// `dir`, named `{name}-difference.png`, `{name}-flip.png` and, with coverage,
/// `{name}-coverage.png`.
///
/// Each file is written as `{file}.tmp` in `dir` and renamed into place, so a failed run leaves
/// no truncated PNG; the directory is never created.
pub fn write_diff_images(
    dir: &Path,
    name: &str,
    a: &Rgba8Image,
    b: &Rgba8Image,
    coverage: Option<(&CoverageImage, &CoverageImage)>,
) -> Result<DiffImages, WriteError> {
    check_inputs(a, b, coverage).map_err(WriteError::Inputs)?;
    if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." {
        return Err(WriteError::BadName(name.to_owned()));
    }
    if !dir.is_dir() {
        return Err(WriteError::NotADirectory(dir.to_owned()));
    }
    let (w, h) = (a.width, a.height);

    let difference = dir.join(format!("{name}-difference.png"));
    write_png_atomic(&difference, w, h, &difference_rgb(a, b))?;

    let flip = dir.join(format!("{name}-flip.png"));
    let heat = match flip_error_map(a, b) {
        Some(map) => magma_rgb8(&map),
        None => Vec::new(), // zero-sized image
    };
    write_png_atomic(&flip, w, h, &heat)?;

    let coverage = match coverage {
        Some((ca, cb)) => {
            let path = dir.join(format!("{name}-coverage.png"));
            write_png_atomic(&path, w, h, &coverage_rgb(ca, cb))?;
            Some(path)
        }
        None => None,
    };
    Ok(DiffImages {
        difference,
        flip,
        coverage,
    })
}

/// RGB bytes of `|a - b| * DIFF_AMPLIFY`, saturated.
fn difference_rgb(a: &Rgba8Image, b: &Rgba8Image) -> Vec<u8> {
    a.data
        .chunks_exact(4)
        .zip(b.data.chunks_exact(4))
        .flat_map(|(pa, pb)| {
            let d = |c: usize| pa[c].abs_diff(pb[c]).saturating_mul(DIFF_AMPLIFY);
            [d(0), d(1), d(2)]
        })
        .collect()
}

/// RGB bytes of the coverage difference, coloured as in [`coverage_colors`].
fn coverage_rgb(a: &CoverageImage, b: &CoverageImage) -> Vec<u8> {
    use coverage_colors::*;
    a.ids
        .iter()
        .zip(&b.ids)
        .flat_map(|(&ia, &ib)| match (ia, ib) {
            (0, 0) => NEITHER,
            (_, 0) => ONLY_A,
            (0, _) => ONLY_B,
            _ if ia == ib => SAME,
            _ => DIFFERENT,
        })
        .collect()
}

/// Encodes an RGB8 PNG to `path.tmp`, then renames it to `path`; removes the temporary file
/// on any failure.
fn write_png_atomic(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), WriteError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let result = (|| -> io::Result<()> {
        let file = fs::File::create(&tmp)?;
        let mut out = BufWriter::new(file);
        PngEncoder::new(&mut out)
            .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
            .map_err(io::Error::other)?;
        out.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        fs::rename(&tmp, path)
    })();
    result.map_err(|source| {
        let _ = fs::remove_file(&tmp);
        WriteError::Io {
            path: path.to_owned(),
            source,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixel_access_is_total() {
        let mut img = Rgba8Image::filled(2, 2, [1, 2, 3, 4]);
        assert!(img.set_pixel(1, 1, [9, 9, 9, 9]));
        assert!(!img.set_pixel(2, 0, [0; 4]));
        assert_eq!(img.pixel(1, 1), Some([9; 4]));
        assert_eq!(img.pixel(0, 2), None);
        let short = Rgba8Image {
            width: 4,
            height: 4,
            data: vec![0; 3],
        };
        assert_eq!(short.pixel(0, 0), None);
    }

    #[test]
    fn difference_is_amplified_and_saturated() {
        let a = Rgba8Image::filled(1, 1, [10, 10, 10, 255]);
        let b = Rgba8Image::filled(1, 1, [11, 30, 10, 0]);
        assert_eq!(difference_rgb(&a, &b), vec![DIFF_AMPLIFY, 255, 0]);
    }

    #[test]
    fn coverage_colours() {
        let a = CoverageImage {
            width: 5,
            height: 1,
            ids: vec![0, 1, 0, 2, 3],
            primitives: Vec::new(),
            samples: Vec::new(),
        };
        let b = CoverageImage {
            width: 5,
            height: 1,
            ids: vec![0, 0, 1, 2, 4],
            primitives: Vec::new(),
            samples: Vec::new(),
        };
        use coverage_colors::*;
        assert_eq!(
            coverage_rgb(&a, &b),
            [NEITHER, ONLY_A, ONLY_B, SAME, DIFFERENT].concat()
        );
    }
}
