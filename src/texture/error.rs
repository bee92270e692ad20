//! Why a cube map could not be built, loaded or written: each error names the file and the fault.

use std::fmt;
use std::io;
use std::path::PathBuf;

use super::Face;
use super::layout::{
    Layout, MAX_CUBE_MAP_BYTES, MAX_FACE_SIZE, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE, MAX_RESAMPLED_SIZE, cube_map_bytes,
};

/// A decoder's or the system's message on one line: some end theirs with a newline.
fn one_line(source: &dyn fmt::Display) -> String {
    source.to_string().split_whitespace().collect::<Vec<_>>().join(" ")
}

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
    /// A face file larger than [`MAX_FACE_SIZE`] a side: six of it would take more than
    /// [`MAX_CUBE_MAP_BYTES`]. Found from its header, before it is decoded.
    FaceTooLarge {
        /// The file.
        path: PathBuf,
        /// Its width in texels.
        width: u32,
        /// Its height in texels.
        height: u32,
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
    /// A one-image environment (a cross or a panorama) could not be loaded.
    Image {
        /// The file (or `"image data"`).
        path: PathBuf,
        /// What is wrong with it.
        fault: ImageFault,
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
                write!(f, "cannot read cube map face {}: {}", path.display(), one_line(source))
            }
            Decode { path, source } => {
                write!(
                    f,
                    "cannot decode cube map face {}: {}",
                    path.display(),
                    one_line(source)
                )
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
            FaceTooLarge { path, width, height } => {
                let side = (*width).max(*height);
                write!(
                    f,
                    "cube map face {} is {width}x{height}: six faces of {side} texels take {} bytes; a \
                     cube map takes at most {MAX_CUBE_MAP_BYTES} (2 GiB, faces up to {MAX_FACE_SIZE})",
                    path.display(),
                    cube_map_bytes(side)
                )
            }
            DataLength { face, expected, actual } => write!(
                f,
                "cube map face {} has {actual} bytes of RGBA8 data, expected {expected}",
                face.name()
            ),
            ReadDir { dir, source } => {
                write!(
                    f,
                    "cannot list cube map directory {}: {}",
                    dir.display(),
                    one_line(source)
                )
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
                write!(f, "cannot write cube map face {}: {}", path.display(), one_line(source))
            }
            Image { path, fault } => write!(f, "environment image {}: {fault}", path.display()),
        }
    }
}

impl std::error::Error for CubeMapError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            CubeMapError::Io { source, .. } | CubeMapError::ReadDir { source, .. } => Some(source),
            CubeMapError::Decode { source, .. } | CubeMapError::Encode { source, .. } => Some(source),
            CubeMapError::Image {
                fault: ImageFault::Io(source),
                ..
            } => Some(source),
            CubeMapError::Image {
                fault: ImageFault::Decode(source),
                ..
            } => Some(source),
            _ => None,
        }
    }
}

/// What is wrong with a one-image environment ([`CubeMapError::Image`] names the file).
#[derive(Debug)]
#[non_exhaustive]
pub enum ImageFault {
    /// The file does not exist.
    Missing,
    /// The file exists but could not be read.
    Io(io::Error),
    /// The file could be read but not decoded as an image.
    Decode(image::ImageError),
    /// The image has no texels.
    Empty,
    /// The image is wider or taller than [`MAX_IMAGE_SIDE`] or has more than [`MAX_IMAGE_PIXELS`]
    /// texels, or a cross's faces would be larger than [`MAX_SIZE`](super::MAX_SIZE).
    TooLarge {
        /// Its width in texels.
        width: u32,
        /// Its height in texels.
        height: u32,
    },
    /// No layout was given and the aspect ratio is none of 4:3, 3:4, 2:1.
    UnknownLayout {
        /// Its width in texels.
        width: u32,
        /// Its height in texels.
        height: u32,
    },
    /// The image does not divide into the cross's square faces.
    CrossNotSquare {
        /// The cross.
        layout: Layout,
        /// Its width in texels.
        width: u32,
        /// Its height in texels.
        height: u32,
    },
    /// A cross was asked of a layout that is not one.
    NotACross,
    /// A resampled face size of 0 or above [`MAX_RESAMPLED_SIZE`].
    ResampledSize {
        /// The size asked for.
        size: u32,
    },
    /// A face size was given for a cross, whose faces have their own size.
    SizeForCross {
        /// The cross.
        layout: Layout,
        /// The size given.
        size: u32,
    },
}

impl fmt::Display for ImageFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use ImageFault::*;
        match self {
            Missing => write!(f, "does not exist"),
            Io(source) => write!(f, "cannot read: {}", one_line(source)),
            Decode(source) => write!(f, "cannot decode: {}", one_line(source)),
            Empty => write!(f, "has no texels"),
            TooLarge { width, height } => write!(
                f,
                "{width}x{height} is too large: the limit is {MAX_IMAGE_SIDE} texels a side, \
                 {MAX_IMAGE_PIXELS} texels in all, and faces of {}",
                super::MAX_SIZE
            ),
            UnknownLayout { width, height } => write!(
                f,
                "{width}x{height} is not 4:3 (cross-horizontal), 3:4 (cross-vertical) or 2:1 (equirect); \
                 name the layout to read it anyway"
            ),
            CrossNotSquare { layout, width, height } => {
                let (columns, rows) = layout.cells().unwrap_or((1, 1));
                write!(
                    f,
                    "{width}x{height} does not divide into {columns}x{rows} square faces ({}): \
                     width/{columns} must equal height/{rows}",
                    layout.name()
                )
            }
            NotACross => write!(f, "the layout is not a cross"),
            ResampledSize { size } => {
                write!(f, "face size {size} is not in 1..={MAX_RESAMPLED_SIZE}")
            }
            SizeForCross { layout, size } => write!(
                f,
                "a face size ({size}) applies to an equirect panorama only; this is a {} image",
                layout.name()
            ),
        }
    }
}
