//! The scene file as written: TOML tables deserialized by serde, every unknown key an error.
//!
//! These types mirror the file one to one; `prism-scene`'s `Scene::from_toml` checks them and
//! turns them into a scene. Values that are checked after parsing (names, paths, sizes) are kept
//! [`Spanned`], so their errors point at the line that holds them.
//!
//! A crate of its own so that the deserializers serde derives, which run once a file, are
//! compiled at a low optimisation level and beside the pipeline rather than after it (the
//! top `Cargo.toml`).

use std::path::PathBuf;

use serde::Deserialize;
pub use toml::Spanned;

use prism_oracle::Tolerance;

/// The whole file, parsed from its text: toml's error (with its span) on bad input.
pub fn parse(text: &str) -> Result<SceneFile, toml::de::Error> {
    toml::from_str(text)
}

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub name: Option<String>,
    pub description: Option<String>,
    /// `[width, height]` in pixels.
    pub size: Option<Spanned<[u32; 2]>>,
    #[serde(default)]
    pub camera: CameraFile,
    #[serde(default)]
    pub environment: EnvironmentFile,
    #[serde(default)]
    pub background: BackgroundFile,
    #[serde(default)]
    pub pipeline: PipelineFile,
    /// `Ga`, GL's `GL_LIGHT_MODEL_AMBIENT`.
    pub global_ambient: Option<[f32; 3]>,
    #[serde(default)]
    pub lights: Vec<LightFile>,
    #[serde(default)]
    pub objects: Vec<ObjectFile>,
    /// The CPU-vs-GPU tolerance (`[[tolerance]]` entries, see [`prism_oracle::tolerance`]).
    pub tolerance: Option<Tolerance>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraFile {
    pub eye: Option<[f32; 3]>,
    pub target: Option<[f32; 3]>,
    pub up: Option<[f32; 3]>,
    /// Vertical field of view in degrees.
    pub fovy: Option<Spanned<f32>>,
    pub near: Option<Spanned<f32>>,
    pub far: Option<Spanned<f32>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentFile {
    /// A folder with `px nx py ny pz nz` images, relative to the scene file.
    pub dir: Option<Spanned<PathBuf>>,
    /// Six face files in GL order (+X −X +Y −Y +Z −Z), relative to the scene file.
    pub faces: Option<Spanned<Vec<PathBuf>>>,
    /// One image, a cross or an equirectangular panorama, relative to the scene file.
    pub image: Option<Spanned<PathBuf>>,
    /// The image's layout: `cross-horizontal`, `cross-vertical` or `equirect` (default: from its
    /// aspect ratio).
    pub layout: Option<Spanned<String>>,
    /// Face size of the procedural default environment, or of the faces an equirect `image` is
    /// resampled to.
    pub size: Option<Spanned<u32>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BackgroundFile {
    /// The clear colour, RGBA.
    pub clear: Option<[f32; 4]>,
    /// Draw the environment behind everything, as seen along each pixel's eye-space ray.
    pub sky: Option<bool>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PipelineFile {
    pub fill_rule: Option<Spanned<String>>,
    pub seamless: Option<bool>,
    pub filter: Option<Spanned<String>>,
    pub filter_model: Option<Spanned<String>>,
    pub cull: Option<Spanned<String>>,
    pub depth_test: Option<bool>,
    pub blend: Option<Spanned<String>>,
    pub blend_arithmetic: Option<Spanned<String>>,
    pub interpolation: Option<Spanned<String>>,
    pub threads: Option<Spanned<usize>>,
    pub samples: Option<Spanned<usize>>,
    pub centroid: Option<bool>,
    pub mipmaps: Option<Spanned<bool>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightFile {
    /// `point`, `directional` or `spot`.
    pub kind: Spanned<String>,
    /// World position (point, spot).
    pub position: Option<[f32; 3]>,
    /// World direction the light travels (directional, spot).
    pub direction: Option<[f32; 3]>,
    /// `Id` and `Is`.
    pub color: Option<[f32; 3]>,
    /// `Ia`.
    pub ambient: Option<[f32; 3]>,
    /// Spot cone half-angle in degrees.
    pub cutoff: Option<Spanned<f32>>,
    /// Spot exponent.
    pub exponent: Option<f32>,
    /// `[kc, kl, kq]`.
    pub attenuation: Option<[f32; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectFile {
    pub name: Option<String>,
    /// Spanned as a whole: spans do not survive inside an internally tagged enum.
    pub mesh: Spanned<MeshFile>,
    #[serde(default)]
    pub transform: TransformFile,
    /// `fresnel`, `chromatic`, `phong-refract` or `plain`.
    pub shader: Option<Spanned<String>>,
    pub per_fragment: Option<bool>,
    /// A material of the index table, by name.
    pub material: Option<Spanned<String>>,
    /// An explicit index of refraction (instead of `material`).
    pub index: Option<Spanned<f32>>,
    /// The medium around the object (a material name; air by default).
    pub outside: Option<Spanned<String>>,
    pub eta: Option<f32>,
    pub eta_rgb: Option<[f32; 3]>,
    pub fresnel_power: Option<f32>,
    /// The plain shader's colour, RGBA.
    pub color: Option<[f32; 4]>,
    /// Multiplies the shader's alpha; below 1 the object is drawn blended, after the opaque ones.
    pub opacity: Option<Spanned<f32>>,
    /// Overrides the pipeline's `cull` for this object.
    pub cull: Option<Spanned<String>>,
    pub phong: Option<PhongFile>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum MeshFile {
    Obj {
        path: PathBuf,
    },
    UvSphere {
        radius: Option<f32>,
        stacks: Option<u32>,
        slices: Option<u32>,
    },
    Icosphere {
        radius: Option<f32>,
        level: Option<u32>,
    },
    Torus {
        major: Option<f32>,
        minor: Option<f32>,
        rings: Option<u32>,
        sides: Option<u32>,
    },
    Cube {
        half_size: Option<f32>,
    },
    Plane {
        half_size: Option<f32>,
        divisions: Option<u32>,
    },
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformFile {
    pub translate: Option<[f32; 3]>,
    /// Degrees about x, then y, then z.
    pub rotate: Option<[f32; 3]>,
    pub scale: Option<Scale>,
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(untagged)]
pub enum Scale {
    Uniform(f32),
    Axes([f32; 3]),
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhongFile {
    pub emission: Option<[f32; 3]>,
    pub ambient: Option<[f32; 3]>,
    pub diffuse: Option<[f32; 3]>,
    pub specular: Option<[f32; 3]>,
    pub shininess: Option<f32>,
    pub transmission: Option<[f32; 3]>,
    pub transmission_exponent: Option<f32>,
}
