//! The scene model: what a checked scene holds, independent of the file it came from.
//!
//! [`Scene`] is the camera (GL's `lookAt` and `perspective`), the objects (a mesh, a model
//! matrix, a shader name with its [`Optics`]), the lights of the local light model, the
//! environment cube map, the background, the pipeline [`Settings`] and the CPU-vs-GPU
//! tolerance. Every value here has been checked; `crate::convert` builds it from the parsed
//! file and [`crate::render`] draws it. The names the file and the command line share
//! ([`ShaderName::parse`], [`parse_cull`], [`parse_fill_rule`], [`check_size`]) live here too.

use std::path::PathBuf;

use glam::{Mat4, Quat, Vec3, Vec4};

use prism::state::{BlendArithmetic, CullMode, FillRule, Interpolation};
use prism::texture::{Filter, FilterModel, Layout};
use prism_oracle::{Check, Tolerance};

use crate::{Origin, SceneError};

/// The camera, with GL's conventions: `lookAt(eye, target, up)`, `perspective(fovy, aspect,
/// near, far)` with the `-w ≤ z ≤ w` depth range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The eye position (world).
    pub eye: Vec3,
    /// The point looked at (world).
    pub target: Vec3,
    /// The up direction (world).
    pub up: Vec3,
    /// Vertical field of view, degrees.
    pub fovy: f32,
    /// Near plane distance (> 0).
    pub near: f32,
    /// Far plane distance (> near).
    pub far: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            eye: Vec3::new(0.0, 0.0, 4.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fovy: 45.0,
            near: 0.1,
            far: 100.0,
        }
    }
}

impl Camera {
    /// `gluLookAt`: the world-to-eye matrix.
    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.target, self.up)
    }

    /// `gluPerspective`: eye to clip, GL's depth range.
    pub fn projection(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh_gl(self.fovy.to_radians(), aspect, self.near, self.far)
    }

    /// This camera turned by `angle` radians about the `up` axis through the target.
    pub fn orbited(&self, angle: f32) -> Camera {
        let axis = self.up.normalize_or(Vec3::Y);
        Camera {
            eye: self.target + Quat::from_axis_angle(axis, angle) * (self.eye - self.target),
            ..*self
        }
    }

    /// Checks the values `lookAt` and `perspective` need.
    pub fn check(&self) -> Result<(), String> {
        let finite = [self.eye, self.target, self.up].iter().all(|v| v.is_finite());
        if !finite {
            return Err("eye, target and up must be finite".into());
        }
        if (self.eye - self.target).length_squared() == 0.0 {
            return Err(format!("eye and target are the same point {}", self.eye));
        }
        if (self.eye - self.target).cross(self.up).length_squared() < 1e-12 {
            return Err(format!("up {} is parallel to the view direction", self.up));
        }
        if !(self.fovy > 0.0 && self.fovy < 180.0) {
            return Err(format!("fovy {} must be between 0 and 180 degrees", self.fovy));
        }
        if !(self.near > 0.0 && self.near.is_finite()) {
            return Err(format!("near {} must be a positive distance", self.near));
        }
        if !(self.far > self.near && self.far.is_finite()) {
            return Err(format!("far {} must be beyond near {}", self.far, self.near));
        }
        Ok(())
    }
}

/// Where the environment cube map comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum EnvironmentSource {
    /// [`prism::texture::environment::default_environment`], no files.
    Procedural {
        /// Face size in texels.
        size: u32,
    },
    /// A folder with `px nx py ny pz nz` images (any extension).
    Dir(PathBuf),
    /// Six face files in GL order.
    Faces(Box<[PathBuf; 6]>),
    /// One image: a cross or an equirectangular panorama ([`prism::texture::layout`]).
    Image {
        /// The file.
        path: PathBuf,
        /// Its layout; `None` detects it from the aspect ratio.
        layout: Option<Layout>,
        /// The face size a panorama is resampled to; `None` picks it from the width.
        size: Option<u32>,
    },
}

/// What is behind the objects.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Background {
    /// The clear colour.
    pub clear: Vec4,
    /// Whether the environment is drawn as a sky box.
    pub sky: bool,
}

/// Blending of a scene's objects.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BlendMode {
    /// `SRC_ALPHA, ONE_MINUS_SRC_ALPHA` for translucent objects (opacity or alpha below 1), which
    /// are drawn after the opaque ones, back to front, without depth writes; none for the rest.
    #[default]
    Auto,
    /// No blending for any object (translucent objects are still drawn last).
    None,
    /// Additive blending (`ONE, ONE`) for translucent objects.
    Additive,
}

/// The pipeline settings of a scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The edge rule.
    pub fill_rule: FillRule,
    /// `TEXTURE_CUBE_MAP_SEAMLESS`.
    pub seamless: bool,
    /// Cube-map filter.
    pub filter: Filter,
    /// The texture arithmetic (`exact`, `mesa-float`, `fixed8`).
    pub filter_model: FilterModel,
    /// Face culling for objects that do not set their own.
    pub cull: CullMode,
    /// The depth test (`LESS`).
    pub depth_test: bool,
    /// Blending.
    pub blend: BlendMode,
    /// How blends are computed on an RGBA8 framebuffer (`float`, `unorm8`).
    pub blend_arithmetic: BlendArithmetic,
    /// The arithmetic of interpolation (`exact`, `llvmpipe`, `llvmpipe-last-vertex`).
    pub interpolation: Interpolation,
    /// Worker threads; `None` for rayon's default.
    pub threads: Option<usize>,
    /// Samples per pixel: 1, 4 or 8 (GL 4.6 §14.3.1, [`prism::multisample`]).
    pub samples: usize,
    /// The objects' varyings qualified `centroid` ([`prism::State::centroid`]).
    pub centroid: bool,
    /// Mipmapped environment lookups (`LINEAR_MIPMAP_LINEAR`, levels of detail from each 2×2
    /// quad: [`prism::texture::MipSampler`]).
    pub mipmaps: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            fill_rule: FillRule::Vulkan,
            seamless: true,
            filter: Filter::Linear,
            filter_model: FilterModel::Exact,
            cull: CullMode::Back,
            depth_test: true,
            blend: BlendMode::Auto,
            blend_arithmetic: BlendArithmetic::Float,
            interpolation: Interpolation::Exact,
            threads: None,
            samples: 1,
            centroid: false,
            mipmaps: false,
        }
    }
}

/// A mesh: a file or a procedural primitive.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshSource {
    /// A Wavefront OBJ file (smooth normals are computed when it has none).
    Obj(PathBuf),
    /// [`prism::mesh::Mesh::uv_sphere`].
    UvSphere {
        /// Radius.
        radius: f32,
        /// Rings.
        stacks: u32,
        /// Segments.
        slices: u32,
    },
    /// [`prism::mesh::Mesh::icosphere`].
    Icosphere {
        /// Radius.
        radius: f32,
        /// Subdivision level (0..=7).
        level: u32,
    },
    /// [`prism::mesh::Mesh::torus`].
    Torus {
        /// Ring radius.
        major: f32,
        /// Tube radius.
        minor: f32,
        /// Segments around the ring.
        rings: u32,
        /// Segments around the tube.
        sides: u32,
    },
    /// [`prism::mesh::Mesh::cube`].
    Cube {
        /// Half the side.
        half_size: f32,
    },
    /// [`prism::mesh::Mesh::plane`] (facing +y).
    Plane {
        /// Half the side.
        half_size: f32,
        /// Quads per side.
        divisions: u32,
    },
}

/// Which shader an object is drawn with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShaderName {
    /// [`prism_shaders::Fresnel`].
    Fresnel,
    /// [`prism_shaders::Chromatic`].
    Chromatic,
    /// [`prism_shaders::PhongRefract`].
    PhongRefract,
    /// A constant colour under a headlight (see [`crate::render::Plain`]).
    Plain,
}

impl ShaderName {
    /// The names the scene format and `--shader` accept.
    pub const NAMES: &'static str = "fresnel, chromatic, phong-refract, plain";

    /// Parses a shader name.
    pub fn parse(name: &str) -> Result<ShaderName, String> {
        match name {
            "fresnel" => Ok(ShaderName::Fresnel),
            "chromatic" => Ok(ShaderName::Chromatic),
            "phong-refract" | "phong" => Ok(ShaderName::PhongRefract),
            "plain" => Ok(ShaderName::Plain),
            _ => Err(format!("unknown shader {name:?} (known: {})", Self::NAMES)),
        }
    }

    /// The name as the scene format writes it.
    pub fn as_str(self) -> &'static str {
        match self {
            ShaderName::Fresnel => "fresnel",
            ShaderName::Chromatic => "chromatic",
            ShaderName::PhongRefract => "phong-refract",
            ShaderName::Plain => "plain",
        }
    }
}

/// The optical and shading parameters of an object; the concrete shader is built from them
/// (so `--shader` can swap it and keep the material).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Optics {
    /// The object's index of refraction, when a material or index was given.
    pub index: Option<f32>,
    /// The index of the medium around it (air by default).
    pub outside: f32,
    /// An explicit `Eta`.
    pub eta: Option<f32>,
    /// Explicit `EtaR, EtaG, EtaB`.
    pub eta_rgb: Option<[f32; 3]>,
    /// `FresnelPower`.
    pub fresnel_power: Option<f32>,
    /// The plain shader's colour.
    pub color: Vec4,
    /// The local light model's coefficients (`index` is taken from the fields above).
    pub phong: prism_shaders::PhongMaterial,
}

/// Where a value of a scene was given: the file, line and column, and the key
/// (`objects[2].mesh`), or the command line and its option (`--mesh`). The limits that need a
/// file read (an OBJ's triangles, a face's size, the memory estimate) are checked after parsing,
/// and their errors point here.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Site {
    /// The file and position.
    pub origin: Origin,
    /// The key or option.
    pub key: String,
}

impl Site {
    /// A site in `file` at no particular line (a default, or the whole file).
    pub fn file(file: &str, key: &str) -> Site {
        Site {
            origin: Origin {
                file: file.to_string(),
                line: 0,
                column: 0,
            },
            key: key.to_string(),
        }
    }

    /// A command-line option.
    pub fn option(option: &str) -> Site {
        Site::file("command line", option)
    }

    /// The error `message` at this site.
    pub fn error(&self, message: impl Into<String>) -> SceneError {
        SceneError {
            origin: self.origin.clone(),
            key: Some(self.key.clone()),
            message: message.into(),
        }
    }
}

/// Where the scene's size and environment were given (see [`Site`]).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Sites {
    /// `size`.
    pub size: Site,
    /// `[environment]`: the key that names its source (`environment.dir`, …).
    pub environment: Site,
}

/// One object of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// A name for reports.
    pub name: String,
    /// The mesh.
    pub mesh: MeshSource,
    /// Where the mesh was given.
    pub site: Site,
    /// Model to world.
    pub model: Mat4,
    /// The shader.
    pub shader: ShaderName,
    /// Per-fragment (Phong-style) instead of per-vertex (as on the slides).
    pub per_fragment: bool,
    /// Its parameters.
    pub optics: Optics,
    /// Multiplies the fragment's alpha.
    pub opacity: f32,
    /// Overrides the scene's culling.
    pub cull: Option<CullMode>,
}

/// A light of the local light model, in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// At a position, shining everywhere.
    Point {
        /// World position.
        position: Vec3,
    },
    /// Infinitely far, shining along `direction`.
    Directional {
        /// The direction the light travels.
        direction: Vec3,
    },
    /// At a position, shining along `direction` within a cone.
    Spot {
        /// World position.
        position: Vec3,
        /// The cone's axis (the direction the light travels).
        direction: Vec3,
        /// Cone half-angle, degrees (0..=90).
        cutoff: f32,
        /// Fall-off exponent.
        exponent: f32,
    },
}

/// A light: where, and its intensities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSpec {
    /// Kind and placement.
    pub kind: LightKind,
    /// `Id` and `Is`.
    pub color: Vec3,
    /// `Ia`.
    pub ambient: Vec3,
    /// `[kc, kl, kq]`.
    pub attenuation: [f32; 3],
}

/// A checked scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Its name.
    pub name: String,
    /// A line about it.
    pub description: String,
    /// Where it was read from (file or built-in name).
    pub file: String,
    /// Output width in pixels.
    pub width: u32,
    /// Output height in pixels.
    pub height: u32,
    /// The camera.
    pub camera: Camera,
    /// The objects, in file order.
    pub objects: Vec<Object>,
    /// The lights (at most 8 count in the light model, as GL's `GL_MAX_LIGHTS`).
    pub lights: Vec<LightSpec>,
    /// `Ga`.
    pub global_ambient: Vec3,
    /// The cube map.
    pub environment: EnvironmentSource,
    /// What is behind the objects.
    pub background: Background,
    /// Pipeline settings.
    pub settings: Settings,
    /// The CPU-vs-GPU tolerance.
    pub tolerance: Tolerance,
    /// Where the size and the environment were given.
    pub sites: Sites,
}

/// The default CPU-vs-GPU tolerance: wgpu's skybox example uses `Mean(0.015)` of FLIP.
pub fn default_tolerance() -> Tolerance {
    Tolerance::new(vec![Check::FlipMean(0.015)])
}

impl Scene {
    /// The aspect ratio `width / height`.
    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }
}

/// Checks `size` against the framebuffer limit.
pub fn check_size(width: u32, height: u32) -> Result<(), String> {
    let max = prism::framebuffer::MAX_SIDE;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(format!(
            "size {width}x{height} is not allowed: each side must be 1 to {max} pixels"
        ));
    }
    Ok(())
}

/// Parses a cull mode name.
pub fn parse_cull(s: &str) -> Result<CullMode, String> {
    match s {
        "back" => Ok(CullMode::Back),
        "front" => Ok(CullMode::Front),
        "none" => Ok(CullMode::None),
        _ => Err(format!("unknown cull mode {s:?} (known: back, front, none)")),
    }
}

/// Parses an interpolation model's name ([`Interpolation`]).
pub fn parse_interpolation(s: &str) -> Result<Interpolation, String> {
    Interpolation::parse(s)
        .ok_or_else(|| format!("unknown interpolation {s:?} (known: exact, llvmpipe, llvmpipe-last-vertex)"))
}

/// Parses a blend arithmetic's name ([`BlendArithmetic`]).
pub fn parse_blend_arithmetic(s: &str) -> Result<BlendArithmetic, String> {
    BlendArithmetic::parse(s).ok_or_else(|| format!("unknown blend arithmetic {s:?} (known: float, unorm8)"))
}

/// Parses a texture arithmetic model's name ([`FilterModel`]).
pub fn parse_filter_model(s: &str) -> Result<FilterModel, String> {
    FilterModel::parse(s).ok_or_else(|| format!("unknown filter model {s:?} (known: exact, mesa-float, fixed8)"))
}

/// Parses a fill rule name.
pub fn parse_fill_rule(s: &str) -> Result<FillRule, String> {
    match s {
        "gl" => Ok(FillRule::Gl),
        "vulkan" => Ok(FillRule::Vulkan),
        _ => Err(format!("unknown fill rule {s:?} (known: gl, vulkan)")),
    }
}
