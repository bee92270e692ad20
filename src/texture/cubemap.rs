//! Cube map storage (GL 4.6 §8.5, §8.13): six square RGBA8 faces, and loading them from files.
//!
//! Texels are kept twice: as the RGBA8 bytes (for upload to the GPU peer's `Rgba8Unorm` cube
//! texture) and as `f32` values `byte / 255` (unorm conversion, no sRGB decode) for sampling.
//! Each face is stored top row first: row 0 is at `t = 0`.

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use glam::Vec4;

use super::Face;
use super::error::CubeMapError;
use super::padded::PaddedFaces;
use super::seam::{EdgeLink, derive_links};

/// The largest face size accepted (GL's `MAX_CUBE_MAP_TEXTURE_SIZE` on common hardware).
pub const MAX_SIZE: u32 = 16384;

/// A cube map texture: six square RGBA8 faces of one size, in GL order (+X, −X, +Y, −Y, +Z, −Z).
#[derive(Clone)]
pub struct CubeMap {
    /// Face width = height, in texels (1..=`MAX_SIZE`).
    size: u32,
    /// The six faces' RGBA8 bytes, one after the other, rows top first.
    rgba8: Vec<u8>,
    /// The same texels as unorm floats, same layout.
    texels: Vec<Vec4>,
    /// Seamless filtering: where the texels past each face edge come from, `[face][edge]`.
    links: [[EdgeLink; 4]; 6],
    /// The faces with borders for the four-lane sampler, `[clamped, seamless]`, built on first use.
    padded: [OnceLock<PaddedFaces>; 2],
}

impl fmt::Debug for CubeMap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CubeMap")
            .field("size", &self.size)
            .finish_non_exhaustive()
    }
}

impl CubeMap {
    /// A cube map from six faces of RGBA8 bytes (`size·size·4` each, rows top first, GL order).
    pub fn from_rgba8(size: u32, faces: [&[u8]; 6]) -> Result<CubeMap, CubeMapError> {
        if size == 0 || size > MAX_SIZE {
            return Err(CubeMapError::InvalidSize {
                origin: PathBuf::from("face data"),
                size,
            });
        }
        let expected = face_bytes(size);
        let mut rgba8 = Vec::with_capacity(expected * 6);
        for (face, data) in Face::ALL.into_iter().zip(faces) {
            if data.len() != expected {
                return Err(CubeMapError::DataLength {
                    face,
                    expected,
                    actual: data.len(),
                });
            }
            rgba8.extend_from_slice(data);
        }
        Ok(CubeMap::build(size, rgba8))
    }

    /// Builds the map from already validated bytes (`6·size·size·4` of them; a size in range).
    pub(crate) fn build(size: u32, mut rgba8: Vec<u8>) -> CubeMap {
        rgba8.resize(face_bytes(size) * 6, 0);
        let texels = rgba8
            .chunks_exact(4)
            .map(|p| Vec4::new(p[0] as f32, p[1] as f32, p[2] as f32, p[3] as f32) / 255.0)
            .collect();
        CubeMap {
            size,
            rgba8,
            texels,
            links: derive_links(),
            padded: Default::default(),
        }
    }

    /// Loads six face images in GL order (+X, −X, +Y, −Y, +Z, −Z), any format `image` decodes;
    /// each is converted to RGBA8.
    pub fn from_files<P: AsRef<Path>>(paths: [P; 6]) -> Result<CubeMap, CubeMapError> {
        let mut rgba8 = Vec::new();
        let mut first: Option<(PathBuf, u32)> = None;
        for path in &paths {
            let path = path.as_ref();
            let image = load_face(path)?;
            let size = image.width();
            match &first {
                Some((first, first_size)) if *first_size != size => {
                    return Err(CubeMapError::SizeMismatch {
                        path: path.to_path_buf(),
                        size,
                        first: first.clone(),
                        first_size: *first_size,
                    });
                }
                Some(_) => {}
                None => first = Some((path.to_path_buf(), size)),
            }
            rgba8.extend_from_slice(image.as_raw());
        }
        let size = first.map_or(0, |(_, size)| size);
        Ok(CubeMap::build(size, rgba8))
    }

    /// Loads the faces `px nx py ny pz nz` from `dir`, each with any image extension
    /// (`px.png`, `nz.jpg`, ...).
    pub fn from_dir(dir: impl AsRef<Path>) -> Result<CubeMap, CubeMapError> {
        let dir = dir.as_ref();
        let read_dir = |source| CubeMapError::ReadDir {
            dir: dir.to_path_buf(),
            source,
        };
        let mut found: [Vec<PathBuf>; 6] = Default::default();
        for entry in std::fs::read_dir(dir).map_err(read_dir)? {
            let path = entry.map_err(read_dir)?.path();
            let is_image = path
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| image::ImageFormat::from_extension(e).is_some());
            let stem = path.file_stem().and_then(|s| s.to_str());
            let face = Face::ALL.into_iter().find(|f| Some(f.name()) == stem);
            if let (Some(face), true) = (face, is_image) {
                found[face.index()].push(path);
            }
        }
        let mut paths: [PathBuf; 6] = Default::default();
        for (face, mut candidates) in Face::ALL.into_iter().zip(found) {
            candidates.sort();
            paths[face.index()] = match candidates.len() {
                0 => {
                    return Err(CubeMapError::FaceNotFound {
                        dir: dir.to_path_buf(),
                        face,
                    });
                }
                1 => candidates.remove(0),
                _ => {
                    return Err(CubeMapError::AmbiguousFace {
                        dir: dir.to_path_buf(),
                        face,
                        candidates,
                    });
                }
            };
        }
        CubeMap::from_files(paths)
    }

    /// Face width = height, in texels.
    #[inline]
    pub fn size(&self) -> u32 {
        self.size
    }

    /// One face's RGBA8 bytes, rows top first (`size·size·4` bytes), as uploaded to the GPU.
    #[inline]
    pub fn face_rgba8(&self, face: Face) -> &[u8] {
        let n = face_bytes(self.size);
        &self.rgba8[face.index() * n..(face.index() + 1) * n]
    }

    /// All six faces' RGBA8 bytes in GL order: the layers of a WebGPU cube texture.
    #[inline]
    pub fn rgba8(&self) -> &[u8] {
        &self.rgba8
    }

    /// Texel `(i, j)` (column, row from the top) of `face` as unorm floats; `None` outside.
    pub fn texel(&self, face: Face, i: u32, j: u32) -> Option<Vec4> {
        (i < self.size && j < self.size).then(|| *self.texel_at(self.index(face, i as i32, j as i32)))
    }

    /// Texel `(i, j)` of `face` as its RGBA8 bytes; `None` outside.
    pub fn texel_rgba8(&self, face: Face, i: u32, j: u32) -> Option<[u8; 4]> {
        (i < self.size && j < self.size).then(|| self.rgba8_at(self.index(face, i as i32, j as i32)))
    }

    /// The flat index of texel `(i, j)` of `face`; `i, j` must be in `0..size`.
    #[inline]
    pub(crate) fn index(&self, face: Face, i: i32, j: i32) -> usize {
        let n = self.size as usize;
        (face.index() * n + j as usize) * n + i as usize
    }

    /// Texels `start .. start + len` (an empty slice past the end: never reached).
    #[inline]
    pub(crate) fn texel_run(&self, start: usize, len: usize) -> &[Vec4] {
        self.texels.get(start..start + len).unwrap_or(&[])
    }

    /// The bytes of the texel at flat index `index` (from [`CubeMap::index`]); transparent
    /// black past the end (never reached).
    #[inline]
    pub(crate) fn rgba8_at(&self, index: usize) -> [u8; 4] {
        match self.rgba8.get(index * 4..index * 4 + 4) {
            Some(&[r, g, b, a]) => [r, g, b, a],
            _ => [0; 4],
        }
    }

    /// The texel at a flat index (transparent black past the end: never reached).
    #[inline]
    pub(crate) fn texel_at(&self, index: usize) -> &Vec4 {
        self.texels.get(index).unwrap_or(&Vec4::ZERO)
    }

    /// The faces with seamless or clamped borders (see `padded.rs`), built on first use.
    #[inline]
    pub(crate) fn padded(&self, seamless: bool) -> &PaddedFaces {
        self.padded[usize::from(seamless)].get_or_init(|| PaddedFaces::new(self.size, seamless))
    }

    /// The seamless link of `edge` (`Edge as usize`) of `face`.
    #[inline]
    pub(crate) fn link(&self, face: Face, edge: usize) -> &EdgeLink {
        &self.links[face.index()][edge & 3]
    }
}

/// Bytes in one RGBA8 face of `size`.
#[inline]
fn face_bytes(size: u32) -> usize {
    size as usize * size as usize * 4
}

/// Reads and decodes one face file, checking that it is square and of a valid size.
fn load_face(path: &Path) -> Result<image::RgbaImage, CubeMapError> {
    super::layout::check_face_file(path)?;
    let io_error = |source: io::Error| match source.kind() {
        io::ErrorKind::NotFound => CubeMapError::Missing {
            path: path.to_path_buf(),
        },
        _ => CubeMapError::Io {
            path: path.to_path_buf(),
            source,
        },
    };
    let reader = image::ImageReader::open(path).map_err(io_error)?;
    let reader = reader.with_guessed_format().map_err(io_error)?;
    let image = reader
        .decode()
        .map_err(|source| CubeMapError::Decode {
            path: path.to_path_buf(),
            source,
        })?
        .into_rgba8();
    let (width, height) = image.dimensions();
    if width == 0 || height == 0 {
        return Err(CubeMapError::ZeroSize {
            path: path.to_path_buf(),
        });
    }
    if width != height {
        return Err(CubeMapError::NotSquare {
            path: path.to_path_buf(),
            width,
            height,
        });
    }
    if width > MAX_SIZE {
        return Err(CubeMapError::InvalidSize {
            origin: path.to_path_buf(),
            size: width,
        });
    }
    Ok(image)
}
