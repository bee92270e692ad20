//! # What a scene may ask for
//!
//! Every number a scene file (or the command line) gives is bounded, so that no input makes
//! prism allocate without end, run without end, or panic. Limits on the file's own values are
//! checked as it is read and name the line that asks (`scene.toml:12:8: objects[3].mesh: …`).
//! Those that need another file read first (an OBJ's counts, a face image's size) and the memory
//! estimate are checked by [`crate::render::prepare`] before anything is loaded, and point at
//! the same lines through each value's [`Site`](crate::Site); the framebuffer's share of the estimate is
//! checked again before each frame is allocated, with its colour format.
//!
//! | what | limit |
//! |---|---|
//! | the scene file | [`MAX_SCENE_BYTES`] (1 MiB) |
//! | objects, lights | [`MAX_OBJECTS`] (1024), [`MAX_LIGHTS`] (64; the light model uses 8) |
//! | `size`, each side | [`MAX_SIDE`] (16384) |
//! | `pipeline.threads` | [`MAX_THREADS`] (1024) |
//! | a mesh's triangles (procedural or OBJ) | [`MAX_MESH_TRIANGLES`] (2^22) |
//! | an OBJ file | [`MAX_OBJ_BYTES`] (256 MiB), [`MAX_MESH_VERTICES`] `v`, `vt`, `vn` lines |
//! | a cube map | [`MAX_CUBE_MAP_BYTES`] (2 GiB): faces of [`MAX_FACE_SIZE`] (4230) texels |
//! | everything together | [`MEMORY_BUDGET`] (8 GiB), estimated by [`estimate`] |

use std::io::Read;
use std::path::{Path, PathBuf};

use prism::framebuffer::ColorFormat;
use prism::mesh::{Mesh, MeshSize};
use prism::raster::TILE;
use prism::texture::environment::SIZE_RANGE;
use prism::texture::layout::{cube_map_bytes, equirect_face_size, image_dimensions};
use prism::texture::{CubeMapError, Face, Layout};

pub use prism::framebuffer::MAX_SIDE;
pub use prism::mesh::{MAX_MESH_TRIANGLES, MAX_MESH_VERTICES, MAX_OBJ_BYTES};
pub use prism::texture::layout::{MAX_CUBE_MAP_BYTES, MAX_FACE_SIZE};

use crate::render::RenderError;
use crate::{EnvironmentSource, MeshSource, Scene, SceneError};

/// The largest scene file read: 1 MiB (a thousand objects take about 300 KiB).
pub const MAX_SCENE_BYTES: u64 = 1 << 20;

/// The most objects a scene may have.
pub const MAX_OBJECTS: usize = 1024;

/// The most lights a scene may list. The light model sums the first
/// [`prism_shaders::phong_refract::MAX_LIGHTS`] (8, GL's `GL_MAX_LIGHTS`); more are warned about.
pub const MAX_LIGHTS: usize = 64;

/// The most worker threads a scene (or `--threads`) may ask for.
pub const MAX_THREADS: usize = 1024;

/// The memory a scene may need in all, as [`estimate`] counts it: 8 GiB.
pub const MEMORY_BUDGET: u64 = 8 << 30;

/// Bytes a mesh vertex takes in the pipeline's per-draw buffers (clip position, varyings, window
/// position), generously: the largest shader passes 13 floats.
const WORKING_BYTES_PER_VERTEX: u64 = 128;

/// Bytes a triangle takes in the per-draw buffers (its setup, with a plane per varying, and its
/// bins), generously.
const WORKING_BYTES_PER_TRIANGLE: u64 = 512;

/// Reads a scene file, refusing one past [`MAX_SCENE_BYTES`] before reading it (and never reading
/// more than one byte past it).
pub(crate) fn read_scene_file(path: &Path) -> Result<String, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read: {e}"))?;
    let meta = file.metadata().map_err(|e| format!("cannot read: {e}"))?;
    if !meta.is_file() {
        return Err("cannot read: not a regular file".into());
    }
    check_scene_bytes(meta.len())?;
    let mut text = String::new();
    file.take(MAX_SCENE_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| format!("cannot read: {e}"))?;
    check_scene_bytes(text.len() as u64)?;
    Ok(text)
}

/// A scene file of `bytes` must be at most [`MAX_SCENE_BYTES`].
pub(crate) fn check_scene_bytes(bytes: u64) -> Result<(), String> {
    if bytes > MAX_SCENE_BYTES {
        return Err(format!(
            "{bytes} bytes; a scene file has at most {MAX_SCENE_BYTES} (1 MiB)"
        ));
    }
    Ok(())
}

/// What a scene needs in memory, by part, in bytes ([`estimate`]).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MemoryEstimate {
    /// The environment cube map, with the image it is decoded from.
    pub environment: u64,
    /// Each object's mesh, in file order, with what reading its OBJ file takes.
    pub meshes: Vec<u64>,
    /// The pipeline's per-draw buffers, sized for the largest mesh (reused from draw to draw).
    pub working: u64,
}

impl MemoryEstimate {
    /// Everything but the framebuffer.
    pub fn assets(&self) -> u64 {
        self.environment
            .saturating_add(self.meshes.iter().fold(0, |a, &m| a.saturating_add(m)))
            .saturating_add(self.working)
    }

    /// Checks the estimate with a framebuffer of `framebuffer` bytes against [`MEMORY_BUDGET`];
    /// the error points at the largest part's site.
    pub fn check(&self, scene: &Scene, framebuffer: u64) -> Result<(), SceneError> {
        let total = self.assets().saturating_add(framebuffer);
        if total <= MEMORY_BUDGET {
            return Ok(());
        }
        let meshes = self.meshes.iter().fold(0u64, |a, &m| a.saturating_add(m));
        // The first of the largest.
        let largest_mesh = (0..self.meshes.len()).rev().max_by_key(|&i| self.meshes[i]);
        let mesh_site = largest_mesh.map(|i| &scene.objects[i].site);
        let parts = [
            (framebuffer, Some(&scene.sites.size)),
            (self.environment, Some(&scene.sites.environment)),
            (meshes.saturating_add(self.working), mesh_site),
        ];
        let site = parts
            .iter()
            .filter_map(|&(bytes, site)| site.map(|s| (bytes, s)))
            .max_by_key(|&(bytes, _)| bytes)
            .map_or(&scene.sites.size, |(_, s)| s);
        Err(site.error(format!(
            "the scene needs about {} (framebuffer {}, environment {}, meshes {}, pipeline buffers {}); \
             the memory budget is {}",
            gib(total),
            gib(framebuffer),
            gib(self.environment),
            gib(meshes),
            gib(self.working),
            gib(MEMORY_BUDGET)
        )))
    }
}

/// Bytes as GiB, one decimal.
fn gib(bytes: u64) -> String {
    format!("{:.1} GiB", bytes as f64 / (1u64 << 30) as f64)
}

/// The bytes a `width`×`height` framebuffer takes: colour (4 or 16 bytes), depth (4) and, when
/// asked for, coverage (4) a pixel, in whole 128-pixel tiles, plus the image read back from it
/// (as RGBA8 for PNG, or RGBA32F for EXR).
pub fn framebuffer_bytes(width: u32, height: u32, format: ColorFormat, coverage: bool, samples: usize) -> u64 {
    let tiles = u64::from(width.div_ceil(TILE as u32)) * u64::from(height.div_ceil(TILE as u32));
    let color = match format {
        ColorFormat::Rgba8Unorm => 4,
        ColorFormat::Rgba32Float => 16,
    };
    let per_sample = color + 4 + if coverage { 4 } else { 0 };
    let stored = tiles.saturating_mul((TILE * TILE) as u64 * per_sample * samples as u64);
    stored.saturating_add((u64::from(width) * u64::from(height)).saturating_mul(color))
}

/// The mesh's share of memory and of the per-draw buffers.
fn mesh_bytes(size: MeshSize, transient: u64) -> (u64, u64) {
    let (v, t) = (
        size.vertices.min(u64::MAX as u128) as u64,
        size.triangles.min(u64::MAX as u128) as u64,
    );
    let stored = v.saturating_mul(24).saturating_add(t.saturating_mul(12));
    let working = v
        .saturating_mul(WORKING_BYTES_PER_VERTEX)
        .saturating_add(t.saturating_mul(WORKING_BYTES_PER_TRIANGLE));
    (stored.saturating_add(transient), working)
}

/// What the scene's meshes and environment will take in memory, from the files' headers and
/// counts, before any is loaded; checks the limits that need those files (an OBJ's counts, a
/// face's size) on the way, each error at the value's [`Site`](crate::Site).
pub fn estimate(scene: &Scene) -> Result<MemoryEstimate, RenderError> {
    let mut meshes = Vec::with_capacity(scene.objects.len());
    let mut working = 0;
    for o in &scene.objects {
        let (size, transient) = match &o.mesh {
            MeshSource::Obj(path) => {
                let counts = Mesh::obj_counts(path).map_err(|error| RenderError::Mesh {
                    object: o.name.clone(),
                    error,
                })?;
                counts
                    .check()
                    .map_err(|m| RenderError::Limit(o.site.error(format!("{}: {m}", path.display()))))?;
                // The text, and tobj's lists of positions, texture coordinates and normals.
                let lists = 12 * (counts.positions + counts.normals) + 8 * counts.texcoords + 12 * counts.triangles;
                (counts.size(), counts.bytes + lists)
            }
            MeshSource::UvSphere { stacks, slices, .. } => (Mesh::uv_sphere_size(*stacks, *slices), 0),
            MeshSource::Icosphere { level, .. } => (Mesh::icosphere_size(*level), 0),
            MeshSource::Torus { rings, sides, .. } => (Mesh::torus_size(*rings, *sides), 0),
            MeshSource::Cube { .. } => (Mesh::cube_size(), 0),
            MeshSource::Plane { divisions, .. } => (Mesh::plane_size(*divisions), 0),
        };
        if size.triangles > u128::from(MAX_MESH_TRIANGLES) {
            let message = format!("{} triangles; a mesh has at most {MAX_MESH_TRIANGLES}", size.triangles);
            return Err(RenderError::Limit(o.site.error(message)));
        }
        let (stored, draw) = mesh_bytes(size, transient);
        meshes.push(stored);
        working = working.max(draw);
    }
    Ok(MemoryEstimate {
        environment: environment_bytes(scene)?,
        meshes,
        working,
    })
}

/// The environment's bytes: the cube map (with its mipmap levels), and the largest image
/// decoded on the way. Files whose
/// header cannot be read count nothing here: loading them reports why.
fn environment_bytes(scene: &Scene) -> Result<u64, RenderError> {
    let site = &scene.sites.environment;
    // With mipmaps, the levels below the base: less than a third more.
    let cube_map_bytes = |side: u32| {
        let base = cube_map_bytes(side);
        base.saturating_add(if scene.settings.mipmaps { base / 3 } else { 0 })
    };
    let faces = |paths: &[PathBuf]| -> Result<u64, RenderError> {
        let mut side = 0;
        for path in paths {
            if let Some((width, height)) = image_dimensions(path) {
                if width.max(height) > MAX_FACE_SIZE {
                    let e = CubeMapError::FaceTooLarge {
                        path: path.clone(),
                        width,
                        height,
                    };
                    return Err(RenderError::Limit(site.error(e.to_string())));
                }
                side = side.max(width.max(height));
            }
        }
        Ok(cube_map_bytes(side).saturating_add(16 * u64::from(side) * u64::from(side)))
    };
    match &scene.environment {
        EnvironmentSource::Procedural { size } => Ok(cube_map_bytes((*size).min(SIZE_RANGE.1))),
        EnvironmentSource::Faces(paths) => faces(&paths[..]),
        EnvironmentSource::Dir(dir) => faces(&face_files(dir)),
        EnvironmentSource::Image { path, layout, size } => {
            let Some((width, height)) = image_dimensions(path) else {
                return Ok(0);
            };
            let face = match layout.or_else(|| Layout::detect(width, height)) {
                Some(Layout::Equirect) => size.unwrap_or_else(|| equirect_face_size(width)),
                Some(cross) => cross.cells().map_or(0, |(columns, _)| width / columns),
                None => 0,
            };
            // Decoded as RGBA32F at most (the decoder refuses images past 2^26 texels).
            let decoded = (u64::from(width) * u64::from(height)).saturating_mul(16);
            Ok(decoded.saturating_add(cube_map_bytes(face)))
        }
    }
}

/// The image files in `dir` named after a face (`px.png`, `nz.jpg`, …).
fn face_files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let stem = p.file_stem().and_then(|s| s.to_str());
            Face::ALL.iter().any(|f| Some(f.name()) == stem)
        })
        .collect()
}

#[cfg(test)]
mod tests;
