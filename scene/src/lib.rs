//! # Scenes: what to draw, as a TOML file
//!
//! A scene names the output size, the camera (GL's `lookAt` and `perspective`), the objects
//! (a mesh, a transform, a shader with its parameters), the lights, the environment cube map,
//! the background and the pipeline settings, and the CPU-vs-GPU tolerance. [`Scene::load`] reads
//! one; [`crate::render`] draws it. Not a GL stage: the application side of the API.
//!
//! ```toml
//! name = "chromatic"
//! size = [512, 512]
//!
//! [camera]
//! eye = [0, 0, 4]
//! target = [0, 0, 0]
//! fovy = 40            # degrees; also up, near, far
//!
//! [background]
//! sky = true           # the environment along each pixel's eye-space ray; or clear = [r, g, b, a]
//!
//! [[objects]]
//! mesh = { kind = "icosphere", radius = 1.0, level = 4 }
//! shader = "chromatic"  # fresnel | chromatic | phong-refract | plain
//! material = "crown glass"
//!
//! [[tolerance]]
//! kind = "flip-mean"
//! value = 0.015
//! ```
//!
//! The full format is in `README.md` ("Scene files"). Every error names the file, the line and
//! column, and the key; unknown keys are errors.

mod file;
pub mod render;

use std::fmt;
use std::path::{Path, PathBuf};

use glam::{EulerRot, Mat4, Quat, Vec3, Vec4};
use prism_shaders::Material;
use prism_shaders::materials::AIR;
use toml::Spanned;

use prism::state::{CullMode, FillRule};
use prism::texture::layout::MAX_RESAMPLED_SIZE;
use prism::texture::{Filter, Layout};
use prism_oracle::{Check, Tolerance};

use file::{MeshFile, ObjectFile, SceneFile};

/// The default scene, compiled into the binary: `prism render` with no scene draws it.
pub const DEFAULT_SCENE: &str = include_str!("../../assets/scenes/chromatic.toml");
/// The name [`DEFAULT_SCENE`] reports as its file.
pub const DEFAULT_SCENE_NAME: &str = "chromatic.toml (built in)";

/// Where a value in a scene came from: a file (or a built-in name) and a line and column.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Origin {
    /// The file, or a name such as `chromatic.toml (built in)`.
    pub file: String,
    /// 1-based line, 0 when unknown.
    pub line: usize,
    /// 1-based column, 0 when unknown.
    pub column: usize,
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (0, _) => write!(f, "{}", self.file),
            (l, c) => write!(f, "{}:{l}:{c}", self.file),
        }
    }
}

/// A scene that could not be read: where, which key, and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// The file and position.
    pub origin: Origin,
    /// The key, as a path (`objects[0].material`), when known.
    pub key: Option<String>,
    /// The fault.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.key {
            Some(k) => write!(f, "{}: {k}: {}", self.origin, self.message),
            None => write!(f, "{}: {}", self.origin, self.message),
        }
    }
}

impl std::error::Error for SceneError {}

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
    /// Face culling for objects that do not set their own.
    pub cull: CullMode,
    /// The depth test (`LESS`).
    pub depth_test: bool,
    /// Blending.
    pub blend: BlendMode,
    /// Worker threads; `None` for rayon's default.
    pub threads: Option<usize>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            fill_rule: FillRule::Vulkan,
            seamless: true,
            filter: Filter::Linear,
            cull: CullMode::Back,
            depth_test: true,
            blend: BlendMode::Auto,
            threads: None,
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

/// One object of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// A name for reports.
    pub name: String,
    /// The mesh.
    pub mesh: MeshSource,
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
}

/// The default CPU-vs-GPU tolerance: wgpu's skybox example uses `Mean(0.015)` of FLIP.
pub fn default_tolerance() -> Tolerance {
    Tolerance::new(vec![Check::FlipMean(0.015)])
}

/// Line and column (1-based) of byte `offset` in `text`.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Validation context: the text (for spans), the file name and the folder paths are relative to.
struct Ctx<'a> {
    text: &'a str,
    file: &'a str,
    base: &'a Path,
}

impl Ctx<'_> {
    fn origin(&self, span: std::ops::Range<usize>) -> Origin {
        let (line, column) = line_column(self.text, span.start);
        Origin {
            file: self.file.to_string(),
            line,
            column,
        }
    }

    fn err<T>(
        &self,
        span: std::ops::Range<usize>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Result<T, SceneError> {
        Err(SceneError {
            origin: self.origin(span),
            key: Some(key.into()),
            message: message.into(),
        })
    }

    fn path(&self, p: &Path) -> PathBuf {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.base.join(p)
        }
    }
}

impl Scene {
    /// Reads and checks a scene file; relative paths in it are relative to its folder.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SceneError {
            origin: Origin {
                file: file.clone(),
                line: 0,
                column: 0,
            },
            key: None,
            message: format!("cannot read: {e}"),
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        Scene::from_toml(&text, &file, base)
    }

    /// The built-in default scene ([`DEFAULT_SCENE`]); its relative paths, if any, would be
    /// relative to the current folder, and it uses none.
    pub fn builtin() -> Scene {
        Scene::from_toml(DEFAULT_SCENE, DEFAULT_SCENE_NAME, Path::new(".")).expect("the built-in scene is valid")
    }

    /// Parses and checks scene text; `file` names it in errors, `base` resolves relative paths.
    pub fn from_toml(text: &str, file: &str, base: &Path) -> Result<Scene, SceneError> {
        let raw: SceneFile = toml::from_str(text).map_err(|e| {
            let (line, column) = e.span().map_or((0, 0), |s| line_column(text, s.start));
            SceneError {
                origin: Origin {
                    file: file.to_string(),
                    line,
                    column,
                },
                key: None,
                message: e.message().trim().replace('\n', " "),
            }
        })?;
        let ctx = Ctx { text, file, base };
        convert(&ctx, raw)
    }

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

/// Parses a fill rule name.
pub fn parse_fill_rule(s: &str) -> Result<FillRule, String> {
    match s {
        "gl" => Ok(FillRule::Gl),
        "vulkan" => Ok(FillRule::Vulkan),
        _ => Err(format!("unknown fill rule {s:?} (known: gl, vulkan)")),
    }
}

fn spanned_parse<T>(
    ctx: &Ctx,
    v: &Option<Spanned<String>>,
    key: &str,
    parse: impl Fn(&str) -> Result<T, String>,
) -> Result<Option<T>, SceneError> {
    match v {
        None => Ok(None),
        Some(s) => parse(s.get_ref()).map(Some).or_else(|m| ctx.err(s.span(), key, m)),
    }
}

/// `[environment] image = ...` with its `layout` and `size`.
fn environment_image(
    ctx: &Ctx,
    image: &Spanned<PathBuf>,
    e: &file::EnvironmentFile,
) -> Result<EnvironmentSource, SceneError> {
    let known = Layout::ALL.map(Layout::name).join(", ");
    let layout = spanned_parse(ctx, &e.layout, "environment.layout", |s| {
        Layout::from_name(s).ok_or_else(|| format!("unknown layout {s:?} (known: {known})"))
    })?;
    let size = match &e.size {
        Some(s) if layout.is_some_and(|l| l != Layout::Equirect) => {
            return ctx.err(
                s.span(),
                "environment.size",
                "a cross's faces have their own size; `size` is for `equirect`",
            );
        }
        Some(s) if !(1..=MAX_RESAMPLED_SIZE).contains(s.get_ref()) => {
            let message = format!("{} is outside 1..={MAX_RESAMPLED_SIZE}", s.get_ref());
            return ctx.err(s.span(), "environment.size", message);
        }
        s => s.as_ref().map(|s| *s.get_ref()),
    };
    Ok(EnvironmentSource::Image {
        path: ctx.path(image.get_ref()),
        layout,
        size,
    })
}

fn convert(ctx: &Ctx, raw: SceneFile) -> Result<Scene, SceneError> {
    let (width, height) = match &raw.size {
        None => (512, 512),
        Some(s) => {
            let [w, h] = *s.get_ref();
            check_size(w, h).or_else(|m| ctx.err(s.span(), "size", m))?;
            (w, h)
        }
    };

    let d = Camera::default();
    let c = &raw.camera;
    let camera = Camera {
        eye: c.eye.map_or(d.eye, Vec3::from),
        target: c.target.map_or(d.target, Vec3::from),
        up: c.up.map_or(d.up, Vec3::from),
        fovy: c.fovy.as_ref().map_or(d.fovy, |v| *v.get_ref()),
        near: c.near.as_ref().map_or(d.near, |v| *v.get_ref()),
        far: c.far.as_ref().map_or(d.far, |v| *v.get_ref()),
    };
    if let Err(m) = camera.check() {
        let span = [&c.fovy, &c.near, &c.far]
            .into_iter()
            .flatten()
            .next()
            .map_or(0..0, |s| s.span());
        return ctx.err(span, "camera", m);
    }

    let e = &raw.environment;
    let given = [
        e.dir.as_ref().map(Spanned::span),
        e.faces.as_ref().map(Spanned::span),
        e.image.as_ref().map(Spanned::span),
    ];
    if let Some(span) = given.into_iter().flatten().nth(1) {
        return ctx.err(span, "environment", "give one of `dir`, `faces` or `image`");
    }
    if let (Some(layout), None) = (&e.layout, &e.image) {
        return ctx.err(layout.span(), "environment.layout", "applies to `image` only");
    }
    let environment = match (&e.dir, &e.faces, &e.image) {
        (_, _, Some(image)) => environment_image(ctx, image, e)?,
        (Some(dir), _, _) => EnvironmentSource::Dir(ctx.path(dir.get_ref())),
        (None, Some(faces), _) => {
            let list = faces.get_ref();
            if list.len() != 6 {
                return ctx.err(
                    faces.span(),
                    "environment.faces",
                    format!("needs 6 files (+X -X +Y -Y +Z -Z), found {}", list.len()),
                );
            }
            EnvironmentSource::Faces(Box::new(std::array::from_fn(|i| ctx.path(&list[i]))))
        }
        (None, None, None) => {
            let size = match &e.size {
                None => prism::texture::environment::DEFAULT_SIZE,
                Some(s) => {
                    let (lo, hi) = prism::texture::environment::SIZE_RANGE;
                    if !(lo..=hi).contains(s.get_ref()) {
                        return ctx.err(
                            s.span(),
                            "environment.size",
                            format!("{} is outside {lo}..={hi}", s.get_ref()),
                        );
                    }
                    *s.get_ref()
                }
            };
            EnvironmentSource::Procedural { size }
        }
    };

    let background = Background {
        clear: raw.background.clear.map_or(Vec4::new(0.0, 0.0, 0.0, 1.0), Vec4::from),
        sky: raw.background.sky.unwrap_or(false),
    };

    let p = &raw.pipeline;
    let mut settings = Settings::default();
    if let Some(f) = spanned_parse(ctx, &p.fill_rule, "pipeline.fill_rule", parse_fill_rule)? {
        settings.fill_rule = f;
    }
    if let Some(f) = spanned_parse(ctx, &p.filter, "pipeline.filter", |s| match s {
        "linear" => Ok(Filter::Linear),
        "nearest" => Ok(Filter::Nearest),
        _ => Err(format!("unknown filter {s:?} (known: linear, nearest)")),
    })? {
        settings.filter = f;
    }
    if let Some(c) = spanned_parse(ctx, &p.cull, "pipeline.cull", parse_cull)? {
        settings.cull = c;
    }
    if let Some(b) = spanned_parse(ctx, &p.blend, "pipeline.blend", |s| match s {
        "auto" | "alpha" => Ok(BlendMode::Auto),
        "none" => Ok(BlendMode::None),
        "additive" => Ok(BlendMode::Additive),
        _ => Err(format!("unknown blend mode {s:?} (known: auto, alpha, additive, none)")),
    })? {
        settings.blend = b;
    }
    settings.seamless = p.seamless.unwrap_or(settings.seamless);
    settings.depth_test = p.depth_test.unwrap_or(settings.depth_test);
    settings.threads = p.threads.filter(|&t| t > 0);

    let lights = raw
        .lights
        .iter()
        .enumerate()
        .map(|(i, l)| convert_light(ctx, i, l))
        .collect::<Result<Vec<_>, _>>()?;
    let objects = raw
        .objects
        .into_iter()
        .enumerate()
        .map(|(i, o)| convert_object(ctx, i, o))
        .collect::<Result<Vec<_>, _>>()?;
    if objects.is_empty() {
        return Err(SceneError {
            origin: Origin {
                file: ctx.file.to_string(),
                line: 0,
                column: 0,
            },
            key: Some("objects".into()),
            message: "the scene has no objects ([[objects]])".into(),
        });
    }

    Ok(Scene {
        name: raw.name.unwrap_or_else(|| {
            Path::new(ctx.file)
                .file_stem()
                .map_or("scene".into(), |s| s.to_string_lossy().into_owned())
        }),
        description: raw.description.unwrap_or_default(),
        file: ctx.file.to_string(),
        width,
        height,
        camera,
        objects,
        lights,
        global_ambient: raw.global_ambient.map_or(Vec3::splat(0.2), Vec3::from),
        environment,
        background,
        settings,
        tolerance: raw.tolerance.unwrap_or_else(default_tolerance),
    })
}

fn convert_light(ctx: &Ctx, i: usize, l: &file::LightFile) -> Result<LightSpec, SceneError> {
    let key = format!("lights[{i}]");
    let need = |v: Option<[f32; 3]>, what: &str| -> Result<Vec3, SceneError> {
        match v {
            Some(v) => Ok(Vec3::from(v)),
            None => ctx.err(
                l.kind.span(),
                key.clone(),
                format!("a {} light needs `{what}`", l.kind.get_ref()),
            ),
        }
    };
    let kind = match l.kind.get_ref().as_str() {
        "point" => LightKind::Point {
            position: need(l.position, "position")?,
        },
        "directional" => LightKind::Directional {
            direction: need(l.direction, "direction")?,
        },
        "spot" => {
            let cutoff = l.cutoff.as_ref().map_or(30.0, |c| *c.get_ref());
            if !(0.0..=90.0).contains(&cutoff) {
                return ctx.err(
                    l.cutoff.as_ref().unwrap().span(),
                    format!("{key}.cutoff"),
                    format!("{cutoff} must be 0 to 90 degrees"),
                );
            }
            LightKind::Spot {
                position: need(l.position, "position")?,
                direction: need(l.direction, "direction")?,
                cutoff,
                exponent: l.exponent.unwrap_or(0.0),
            }
        }
        other => {
            return ctx.err(
                l.kind.span(),
                format!("{key}.kind"),
                format!("unknown light kind {other:?} (known: point, directional, spot)"),
            );
        }
    };
    Ok(LightSpec {
        kind,
        color: l.color.map_or(Vec3::ONE, Vec3::from),
        ambient: l.ambient.map_or(Vec3::ZERO, Vec3::from),
        attenuation: l.attenuation.unwrap_or([1.0, 0.0, 0.0]),
    })
}

fn material_index(ctx: &Ctx, s: &Spanned<String>, key: String) -> Result<f32, SceneError> {
    Material::by_name(s.get_ref())
        .map(|m| m.index)
        .or_else(|e| ctx.err(s.span(), key, e.to_string()))
}

fn convert_object(ctx: &Ctx, i: usize, o: ObjectFile) -> Result<Object, SceneError> {
    let key = |k: &str| format!("objects[{i}].{k}");
    let mesh_span = o.mesh.span();
    let mesh = match o.mesh.into_inner() {
        MeshFile::Obj { path } => MeshSource::Obj(ctx.path(&path)),
        MeshFile::UvSphere { radius, stacks, slices } => MeshSource::UvSphere {
            radius: radius.unwrap_or(1.0),
            stacks: stacks.unwrap_or(32),
            slices: slices.unwrap_or(64),
        },
        MeshFile::Icosphere { radius, level } => {
            let l = level.unwrap_or(4);
            if l > 7 {
                return ctx.err(
                    mesh_span,
                    key("mesh.level"),
                    format!("{l} is above the largest subdivision level, 7"),
                );
            }
            MeshSource::Icosphere {
                radius: radius.unwrap_or(1.0),
                level: l,
            }
        }
        MeshFile::Torus {
            major,
            minor,
            rings,
            sides,
        } => MeshSource::Torus {
            major: major.unwrap_or(1.0),
            minor: minor.unwrap_or(0.35),
            rings: rings.unwrap_or(64),
            sides: sides.unwrap_or(32),
        },
        MeshFile::Cube { half_size } => MeshSource::Cube {
            half_size: half_size.unwrap_or(1.0),
        },
        MeshFile::Plane { half_size, divisions } => MeshSource::Plane {
            half_size: half_size.unwrap_or(1.0),
            divisions: divisions.unwrap_or(1),
        },
    };
    let t = &o.transform;
    let scale = match t.scale {
        None => Vec3::ONE,
        Some(file::Scale::Uniform(s)) => Vec3::splat(s),
        Some(file::Scale::Axes(a)) => Vec3::from(a),
    };
    let r = t
        .rotate
        .map_or(Vec3::ZERO, |r| Vec3::from(r) * (std::f32::consts::PI / 180.0));
    // Rotate about x, then y, then z: R = Rz·Ry·Rx.
    let rotation = Quat::from_euler(EulerRot::ZYX, r.z, r.y, r.x);
    let model = Mat4::from_scale_rotation_translation(scale, rotation, t.translate.map_or(Vec3::ZERO, Vec3::from));

    let shader = spanned_parse(ctx, &o.shader, &key("shader"), ShaderName::parse)?.unwrap_or(ShaderName::Fresnel);
    let index = match (&o.material, &o.index) {
        (Some(_), Some(n)) => {
            return ctx.err(n.span(), key("index"), "give either `material` or `index`, not both");
        }
        (Some(m), None) => Some(material_index(ctx, m, key("material"))?),
        (None, Some(n)) => {
            let v = *n.get_ref();
            if !(v.is_finite() && v > 0.0) {
                return ctx.err(
                    n.span(),
                    key("index"),
                    format!("{v} is not a positive index of refraction"),
                );
            }
            Some(v)
        }
        (None, None) => None,
    };
    let outside = match &o.outside {
        Some(m) => material_index(ctx, m, key("outside"))?,
        None => AIR.index,
    };
    let opacity = match &o.opacity {
        None => 1.0,
        Some(a) if (0.0..=1.0).contains(a.get_ref()) => *a.get_ref(),
        Some(a) => {
            return ctx.err(a.span(), key("opacity"), format!("{} must be 0 to 1", a.get_ref()));
        }
    };
    let cull = spanned_parse(ctx, &o.cull, &key("cull"), parse_cull)?;
    let pf = o.phong.unwrap_or_default();
    let pd = prism_shaders::PhongMaterial::default();
    let v3 = |v: Option<[f32; 3]>, d: Vec3| v.map_or(d, Vec3::from);
    let phong = prism_shaders::PhongMaterial {
        emission: v3(pf.emission, pd.emission),
        ambient: v3(pf.ambient, pd.ambient),
        diffuse: v3(pf.diffuse, pd.diffuse),
        specular: v3(pf.specular, pd.specular),
        shininess: pf.shininess.unwrap_or(pd.shininess),
        transmission: v3(pf.transmission, pd.transmission),
        transmission_exponent: pf.transmission_exponent.unwrap_or(pd.transmission_exponent),
        index: index.unwrap_or(pd.index),
    };
    Ok(Object {
        name: o.name.unwrap_or_else(|| format!("object {i}")),
        mesh,
        model,
        shader,
        per_fragment: o.per_fragment.unwrap_or(false),
        optics: Optics {
            index,
            outside,
            eta: o.eta,
            eta_rgb: o.eta_rgb,
            fresnel_power: o.fresnel_power,
            color: o.color.map_or(Vec4::new(0.8, 0.8, 0.8, 1.0), Vec4::from),
            phong,
        },
        opacity,
        cull,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Scene, SceneError> {
        Scene::from_toml(text, "t.toml", Path::new("."))
    }

    const MINIMAL: &str = "[[objects]]\nmesh = { kind = \"cube\" }\n";

    #[test]
    fn builtin_scene_parses() {
        let s = Scene::builtin();
        assert_eq!(s.objects[0].shader, ShaderName::Chromatic);
        assert!(matches!(s.environment, EnvironmentSource::Procedural { .. }));
    }

    #[test]
    fn minimal_scene_gets_defaults() {
        let s = parse(MINIMAL).unwrap();
        assert_eq!((s.width, s.height), (512, 512));
        assert_eq!(s.camera, Camera::default());
        assert_eq!(s.tolerance, default_tolerance());
        assert_eq!(s.name, "t");
    }

    #[test]
    fn unknown_key_names_line_and_key() {
        let e = parse("[camera]\nfovyy = 3\n[[objects]]\nmesh = { kind = \"cube\" }\n").unwrap_err();
        let text = e.to_string();
        assert!(text.starts_with("t.toml:2:1: "), "{text}");
        assert!(text.contains("fovyy"), "{text}");
    }

    #[test]
    fn bad_material_names_key() {
        let e = parse("[[objects]]\nmesh = { kind = \"cube\" }\nmaterial = \"diamond\"\n").unwrap_err();
        assert_eq!(e.origin.line, 3);
        assert_eq!(e.key.as_deref(), Some("objects[0].material"));
        assert!(e.message.contains("diamond"));
    }

    #[test]
    fn oversized_framebuffer_is_refused() {
        let e = parse(&format!("size = [20000, 10]\n{MINIMAL}")).unwrap_err();
        assert_eq!((e.origin.line, e.key.as_deref()), (1, Some("size")));
        assert!(e.message.contains("16384"), "{}", e.message);
    }

    #[test]
    fn tolerance_table_is_read() {
        let s = parse(&format!("{MINIMAL}[[tolerance]]\nkind = \"max-diff\"\nvalue = 2\n")).unwrap();
        assert_eq!(s.tolerance, Tolerance::new(vec![Check::MaxDiff(2)]));
    }

    #[test]
    fn line_column_counts_from_one() {
        assert_eq!(line_column("ab\ncd", 0), (1, 1));
        assert_eq!(line_column("ab\ncd", 4), (2, 2));
    }

    #[test]
    fn environment_image_keys() {
        let env = |keys: &str| parse(&format!("[environment]\n{keys}\n{MINIMAL}"));
        let s = env("image = \"sky.hdr\"\nlayout = \"equirect\"\nsize = 512").unwrap();
        let expect = EnvironmentSource::Image {
            path: Path::new(".").join("sky.hdr"),
            layout: Some(Layout::Equirect),
            size: Some(512),
        };
        assert_eq!(s.environment, expect);
        let s = env("image = \"cross.png\"").unwrap();
        assert!(matches!(
            s.environment,
            EnvironmentSource::Image {
                layout: None,
                size: None,
                ..
            }
        ));
        let errors = [
            ("dir = \"env\"\nimage = \"sky.hdr\"", "environment", "one of"),
            (
                "image = \"a.png\"\nlayout = \"cube\"",
                "environment.layout",
                "cross-vertical",
            ),
            ("layout = \"equirect\"", "environment.layout", "`image` only"),
            (
                "image = \"a.png\"\nlayout = \"cross-vertical\"\nsize = 64",
                "environment.size",
                "own size",
            ),
            ("image = \"a.hdr\"\nsize = 0", "environment.size", "4096"),
        ];
        for (keys, key, words) in errors {
            let e = env(keys).unwrap_err();
            assert_eq!(e.key.as_deref(), Some(key), "{keys}: {e}");
            assert!(e.message.contains(words), "{keys}: {e}");
        }
    }

    #[test]
    fn orbit_keeps_distance() {
        let c = Camera::default().orbited(1.0);
        assert!(((c.eye - c.target).length() - 4.0).abs() < 1e-5);
    }
}
