//! Why a cube map could not be built, loaded or written: each error names the file and the fault.

use std::fmt;
use std::io;
use std::path::PathBuf;

use super::Face;

/// An error building, loading or writing a [`CubeMap`](super::CubeMap).
#[derive(Debug)]
#[non_exhaustive]
pub enum CubeMapError {
    /// A face file does not exist.
    Missing {
        /// The file that was looked for.
        path: PathBuf,
    },
    /// A face file exists but could not be read.
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: io::Error,
    },
    /// A face file could be read but not decoded as an image.
    Decode {
        /// The file.
        path: PathBuf,
        /// The decoder's reason.
        source: image::ImageError,
    },
    /// A face image is not square.
    NotSquare {
        /// The file.
        path: PathBuf,
        /// Its width in texels.
        width: u32,
        /// Its height in texels.
        height: u32,
    },
    /// A face image has no texels.
    ZeroSize {
        /// The file.
        path: PathBuf,
    },
    /// A face is square but not the size of the first face.
    SizeMismatch {
        /// The file.
        path: PathBuf,
        /// Its size (width = height).
        size: u32,
        /// The first face's file.
        first: PathBuf,
        /// The first face's size.
        first_size: u32,
    },
    /// A face size of 0 or above [`MAX_SIZE`](super::MAX_SIZE).
    InvalidSize {
        /// Where the size came from (a file, or `"face data"`).
        origin: PathBuf,
        /// The size.
        size: u32,
    },
    /// Raw face data whose length is not `size·size·4` bytes.
    DataLength {
        /// The face.
        face: Face,
        /// `size·size·4`.
        expected: usize,
        /// The length given.
        actual: usize,
    },
    /// A directory could not be listed.
    ReadDir {
        /// The directory.
        dir: PathBuf,
        /// The operating system's reason.
        source: io::Error,
    },
    /// A directory holds no image file named after a face (`px.png`, `nz.jpg`, ...).
    FaceNotFound {
        /// The directory.
        dir: PathBuf,
        /// The face with no file.
        face: Face,
    },
    /// A directory holds several image files for one face (`px.png` and `px.jpg`).
    AmbiguousFace {
        /// The directory.
        dir: PathBuf,
        /// The face.
        face: Face,
        /// The files that all claim it.
        candidates: Vec<PathBuf>,
    },
    /// A face image could not be written.
    Encode {
        /// The file.
        path: PathBuf,
        /// The encoder's reason.
        source: image::ImageError,
    },
}

impl fmt::Display for CubeMapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use CubeMapError::*;
        match self {
            Missing { path } => write!(f, "cube map face {} does not exist", path.display()),
            Io { path, source } => {
                write!(f, "cannot read cube map face {}: {source}", path.display())
            }
            Decode { path, source } => {
                write!(f, "cannot decode cube map face {}: {source}", path.display())
            }
            NotSquare { path, width, height } => write!(
                f,
                "cube map face {} is {width}x{height}; faces must be square",
                path.display()
            ),
            ZeroSize { path } => write!(f, "cube map face {} has no texels", path.display()),
            SizeMismatch {
                path,
                size,
                first,
                first_size,
            } => write!(
                f,
                "cube map face {} is {size}x{size} but {} is {first_size}x{first_size}; all faces \
                 must have one size",
                path.display(),
                first.display()
            ),
            InvalidSize { origin, size } => write!(
                f,
                "cube map face size {size} from {} is not in 1..={}",
                origin.display(),
                super::MAX_SIZE
            ),
            DataLength { face, expected, actual } => write!(
                f,
                "cube map face {} has {actual} bytes of RGBA8 data, expected {expected}",
                face.name()
            ),
            ReadDir { dir, source } => {
                write!(f, "cannot list cube map directory {}: {source}", dir.display())
            }
            FaceNotFound { dir, face } => write!(
                f,
                "cube map directory {} has no image named {}.<ext> for face {face:?}",
                dir.display(),
                face.name()
            ),
            AmbiguousFace { dir, face, candidates } => {
                let names: Vec<String> = candidates.iter().map(|p| p.display().to_string()).collect();
                write!(
                    f,
                    "cube map directory {} has several images for face {}: {}",
                    dir.display(),
                    face.name(),
                    names.join(", ")
                )
            }
            Encode { path, source } => {
                write!(f, "cannot write cube map face {}: {source}", path.display())
            }
        }
    }
}

impl std::error::Error for CubeMapError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            CubeMapError::Io { source, .. } | CubeMapError::ReadDir { source, .. } => Some(source),
            CubeMapError::Decode { source, .. } | CubeMapError::Encode { source, .. } => Some(source),
            _ => None,
        }
    }
}
