//! # Rendering a scene: from a [`Scene`] to draw calls on the CPU pipeline
//!
//! Not a GL stage: the application that issues the draws. Two steps, so that another backend
//! (the wgpu oracle) can draw exactly the same thing:
//!
//! 1. [`prepare`] loads the meshes and the environment and places everything for the camera:
//!    per object its mesh, model matrix, [`Transforms`], concrete shader with its parameters,
//!    fixed-function [`State`], in **draw order** (opaque objects in file order, then the
//!    translucent ones back to front), plus the sky and the clear colour ([`PreparedScene`]).
//! 2. [`render_prepared`] issues one [`Pipeline::draw`] per object: clear, the sky box, the
//!    objects. [`render_scene`] does both.
//!
//! ## The sky box
//! The slide shaders look up eye-space directions (`Reflect`, `Refract`) through an identity
//! `TextureMatrix`, so the environment turns with the camera. The sky must agree: each pixel
//! shows `texture(env, d)` with `d` the eye-space ray through the pixel. It is one full-screen
//! triangle in clip space (`(-1,-1) (3,-1) (-1,3)`, `z = 0, w = 1`) whose varying is its NDC
//! position; the fragment stage turns NDC into the ray with the inverse projection,
//! `d = (P⁻¹·(x, y, 1, 1)).xyz / w`. It is drawn first with the depth test off, so every object
//! covers it; it writes no coverage (the coverage buffer, when asked for, is added after it).
//!
//! ## Transparency
//! Objects with `opacity < 1` (or a plain colour with alpha below 1) are translucent: drawn after
//! every opaque object, sorted back to front by the eye-space depth of their model origin, with
//! the depth test on and depth writes off, blended `SRC_ALPHA, ONE_MINUS_SRC_ALPHA`.

use std::fmt;
use std::time::{Duration, Instant};

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use prism_shaders::glsl::{SamplerCube, dot};
use prism_shaders::{Chromatic, Fresnel, Light, PhongRefract, SurfaceVaryings, Transforms, VertexIn};

use crate::{BlendMode, Camera, EnvironmentSource, LightKind, MeshSource, Object, Scene, ShaderName};
use prism::draw::{Draw, Program};
use prism::framebuffer::{BadSize, ColorFormat, Framebuffer};
use prism::mesh::{Mesh, MeshError, Vertex};
use prism::pipeline::{DrawError, DrawReport, Pipeline};
use prism::state::{BlendState, CullMode, DepthState, State};
use prism::texture::{CubeMap, CubeMapError, CubeSampler, Filter};

/// The "plain" shader: a constant colour under a headlight, both faces lit,
/// `rgb·(0.25 + 0.75·|dot(n, -i)|)`, alpha from the colour. For scenes that need an opaque
/// or translucent object that is not glass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plain {
    /// The colour, RGBA.
    pub color: Vec4,
}

impl Plain {
    /// The colour at a point with unit view direction `i` and unit normal `n`.
    pub fn shade(&self, i: Vec3, n: Vec3) -> Vec4 {
        let lit = 0.25 + 0.75 * dot(n, -i).abs();
        (self.color.truncate() * lit).extend(self.color.w)
    }

    /// Per vertex: the shaded colour is the varying.
    pub fn vertex(&self, t: &Transforms, v: &VertexIn) -> (Vec4, Vec4) {
        let (clip, s) = SurfaceVaryings::vertex(t, v);
        let (i, n) = s.view_and_normal();
        (clip, self.shade(i, n))
    }

    /// Per fragment: shaded from the interpolated surface.
    pub fn fragment_per_fragment(&self, s: &SurfaceVaryings) -> Vec4 {
        let (i, n) = s.view_and_normal();
        self.shade(i, n)
    }
}

/// An object's shader with every parameter resolved.
#[derive(Clone, Debug, PartialEq)]
pub enum PreparedShader {
    /// The slide's Fresnel shader.
    Fresnel(Fresnel),
    /// The slide's chromatic aberration shader.
    Chromatic(Chromatic),
    /// The local light model with refraction (lights already in eye coordinates).
    PhongRefract(PhongRefract),
    /// [`Plain`].
    Plain(Plain),
}

impl PreparedShader {
    /// The shader's name in the scene format.
    pub fn name(&self) -> &'static str {
        match self {
            PreparedShader::Fresnel(_) => "fresnel",
            PreparedShader::Chromatic(_) => "chromatic",
            PreparedShader::PhongRefract(_) => "phong-refract",
            PreparedShader::Plain(_) => "plain",
        }
    }

    /// The WGSL twin, where one exists (the plain shader has none yet).
    pub fn wgsl(&self) -> Option<&'static str> {
        match self {
            PreparedShader::Fresnel(_) => Some(prism_shaders::fresnel::WGSL),
            PreparedShader::Chromatic(_) => Some(prism_shaders::chromatic::WGSL),
            PreparedShader::PhongRefract(_) => Some(prism_shaders::phong_refract::WGSL),
            PreparedShader::Plain(_) => None,
        }
    }

    /// The WGSL twin's packed `Uniforms` for these transforms (`None` without a twin).
    pub fn uniforms(&self, t: &Transforms) -> Option<Vec<f32>> {
        match self {
            PreparedShader::Fresnel(s) => Some(s.uniforms(t)),
            PreparedShader::Chromatic(s) => Some(s.uniforms(t)),
            PreparedShader::PhongRefract(s) => Some(s.uniforms(t)),
            PreparedShader::Plain(_) => None,
        }
    }

    /// The WGSL entry points `(vertex, fragment)` for per-vertex or per-fragment shading.
    pub fn entry_points(per_fragment: bool) -> (&'static str, &'static str) {
        if per_fragment {
            ("vs_per_fragment", "fs_per_fragment")
        } else {
            ("vs_main", "fs_main")
        }
    }
}

/// One object, ready to draw on any backend.
#[derive(Clone, Debug)]
pub struct PreparedObject {
    /// Its name.
    pub name: String,
    /// Its index in the scene file (also `state.object_id`).
    pub index: usize,
    /// The geometry (model space).
    pub mesh: std::sync::Arc<Mesh>,
    /// Model to world.
    pub model: Mat4,
    /// `MVMatrix`, `ProjectionMatrix`, `NormalMatrix`, `TextureMatrix` for the current camera.
    pub transforms: Transforms,
    /// The shader with its parameters.
    pub shader: PreparedShader,
    /// Per-fragment variant instead of per-vertex.
    pub per_fragment: bool,
    /// Multiplies the fragment's alpha (the WGSL twins write alpha 1).
    pub opacity: f32,
    /// Drawn after the opaque objects, blended, without depth writes.
    pub translucent: bool,
    /// Eye-space z of the model origin (more negative is farther), the sort key.
    pub eye_depth: f32,
    /// The fixed-function state of its draw.
    pub state: State,
}

/// The sky box draw (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedSky {
    /// `ProjectionMatrix⁻¹`: NDC to eye space.
    pub inverse_projection: Mat4,
    /// Its state: no depth test, no culling, no blending.
    pub state: State,
}

impl PreparedSky {
    /// The full-screen triangle, in NDC (`z = 0, w = 1`).
    pub const TRIANGLE: [Vec2; 3] = [Vec2::new(-1.0, -1.0), Vec2::new(3.0, -1.0), Vec2::new(-1.0, 3.0)];

    /// The eye-space ray through NDC point `ndc` (not normalized).
    #[inline]
    pub fn ray(&self, ndc: Vec2) -> Vec3 {
        let p = self.inverse_projection * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        p.truncate() / p.w
    }
}

/// A scene with its assets loaded and everything placed for one camera.
#[derive(Clone, Debug)]
pub struct PreparedScene {
    /// The scene it came from (camera and size as placed).
    pub scene: Scene,
    /// Framebuffer width.
    pub width: u32,
    /// Framebuffer height.
    pub height: u32,
    /// `lookAt`.
    pub view: Mat4,
    /// `perspective`, GL's depth range.
    pub projection: Mat4,
    /// The objects in draw order.
    pub objects: Vec<PreparedObject>,
    /// The environment cube map.
    pub environment: CubeMap,
    /// The cube-map filter.
    pub filter: Filter,
    /// `TEXTURE_CUBE_MAP_SEAMLESS`.
    pub seamless: bool,
    /// The clear colour.
    pub clear: Vec4,
    /// The sky box, when the background is the environment.
    pub sky: Option<PreparedSky>,
    /// Lights in eye coordinates (as the phong-refract shaders hold them).
    pub lights: Vec<Light>,
    /// Things worth telling the user (an OBJ without normals, more than 8 lights).
    pub warnings: Vec<String>,
}

/// Why a scene could not be rendered; one line, naming the file or object at fault.
#[derive(Debug)]
pub enum RenderError {
    /// A mesh file.
    Mesh {
        /// The object.
        object: String,
        /// The fault (names the file).
        error: MeshError,
    },
    /// The environment's images.
    Environment(CubeMapError),
    /// The framebuffer size.
    Size(BadSize),
    /// The scene's values (camera, …).
    Scene(String),
    /// A draw the pipeline refused.
    Draw {
        /// The object.
        object: String,
        /// Why.
        error: DrawError,
    },
    /// The thread pool.
    Threads(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Mesh { object, error } => write!(f, "mesh of {object}: {error}"),
            RenderError::Environment(e) => write!(f, "environment: {e}"),
            RenderError::Size(e) => e.fmt(f),
            RenderError::Scene(m) => f.write_str(m),
            RenderError::Draw { object, error } => write!(f, "drawing {object}: {error}"),
            RenderError::Threads(m) => write!(f, "thread pool: {m}"),
        }
    }
}

impl std::error::Error for RenderError {}

/// Loads one mesh; `true` when its normals had to be computed.
pub fn load_mesh(source: &MeshSource) -> Result<(Mesh, bool), MeshError> {
    Ok(match *source {
        MeshSource::Obj(ref path) => {
            // tobj only says "open file failed": ask the OS why first.
            if let Err(e) = std::fs::File::open(path) {
                return Err(MeshError {
                    path: path.clone(),
                    message: e.to_string(),
                });
            }
            return Mesh::load_obj(path);
        }
        MeshSource::UvSphere { radius, stacks, slices } => (Mesh::uv_sphere(radius, stacks, slices), false),
        MeshSource::Icosphere { radius, level } => (Mesh::icosphere(radius, level), false),
        MeshSource::Torus {
            major,
            minor,
            rings,
            sides,
        } => (Mesh::torus(major, minor, rings, sides), false),
        MeshSource::Cube { half_size } => (Mesh::cube(half_size), false),
        MeshSource::Plane { half_size, divisions } => (Mesh::plane(half_size, divisions), false),
    })
}

/// Loads the environment cube map.
pub fn load_environment(source: &EnvironmentSource) -> Result<CubeMap, CubeMapError> {
    match source {
        EnvironmentSource::Procedural { size } => Ok(prism::texture::environment::default_environment(*size)),
        EnvironmentSource::Dir(dir) => CubeMap::from_dir(dir),
        EnvironmentSource::Faces(files) => CubeMap::from_files((**files).clone()),
        EnvironmentSource::Image { path, layout, size } => CubeMap::from_image(path, *layout, *size),
    }
}

/// Loads the scene's meshes and environment and places everything for its camera and size.
pub fn prepare(scene: &Scene) -> Result<PreparedScene, RenderError> {
    crate::check_size(scene.width, scene.height).map_err(RenderError::Scene)?;
    scene
        .camera
        .check()
        .map_err(|m| RenderError::Scene(format!("{}: camera: {m}", scene.file)))?;
    let mut warnings = Vec::new();
    let mut meshes = Vec::with_capacity(scene.objects.len());
    for o in &scene.objects {
        let (mesh, computed) = load_mesh(&o.mesh).map_err(|error| RenderError::Mesh {
            object: o.name.clone(),
            error,
        })?;
        if let (true, MeshSource::Obj(p)) = (computed, &o.mesh) {
            warnings.push(format!(
                "{}: the OBJ has no normals; using smooth normals computed from its faces",
                p.display()
            ));
        }
        meshes.push(std::sync::Arc::new(mesh));
    }
    if scene.lights.len() > prism_shaders::phong_refract::MAX_LIGHTS {
        warnings.push(format!(
            "{} lights given; the light model uses the first {}",
            scene.lights.len(),
            prism_shaders::phong_refract::MAX_LIGHTS
        ));
    }
    let environment = load_environment(&scene.environment).map_err(RenderError::Environment)?;
    let mut prepared = PreparedScene {
        scene: scene.clone(),
        width: scene.width,
        height: scene.height,
        view: Mat4::IDENTITY,
        projection: Mat4::IDENTITY,
        objects: Vec::new(),
        environment,
        filter: scene.settings.filter,
        seamless: scene.settings.seamless,
        clear: scene.background.clear,
        sky: None,
        lights: Vec::new(),
        warnings,
    };
    prepared.place(meshes);
    Ok(prepared)
}

impl PreparedScene {
    /// Moves the camera (e.g. one turntable frame) and places everything again.
    pub fn set_camera(&mut self, camera: Camera) -> Result<(), RenderError> {
        camera.check().map_err(|m| RenderError::Scene(format!("camera: {m}")))?;
        self.scene.camera = camera;
        self.replace();
        Ok(())
    }

    /// Changes the framebuffer size (the projection's aspect follows).
    pub fn set_size(&mut self, width: u32, height: u32) -> Result<(), RenderError> {
        crate::check_size(width, height).map_err(RenderError::Scene)?;
        self.scene.width = width;
        self.scene.height = height;
        self.width = width;
        self.height = height;
        self.replace();
        Ok(())
    }

    fn replace(&mut self) {
        let mut meshes: Vec<_> = (0..self.scene.objects.len()).map(|_| None).collect();
        for o in self.objects.drain(..) {
            meshes[o.index] = Some(o.mesh);
        }
        self.place(
            meshes
                .into_iter()
                .map(|m| m.expect("every object was placed"))
                .collect(),
        );
    }

    /// Computes view, projection, eye-space lights, every object's transforms, shader and state,
    /// and the draw order.
    fn place(&mut self, meshes: Vec<std::sync::Arc<Mesh>>) {
        let scene = &self.scene;
        let view = scene.camera.view();
        let projection = scene.camera.projection(self.width as f32 / self.height as f32);
        let view3 = Mat3::from_mat4(view);
        let lights: Vec<Light> = scene
            .lights
            .iter()
            .map(|l| {
                let (position, spot_direction, spot_cutoff, spot_exponent) = match l.kind {
                    LightKind::Point { position } => {
                        ((view * position.extend(1.0)), Vec3::new(0.0, 0.0, -1.0), 180.0, 0.0)
                    }
                    // GL's directional position points toward the light: minus the travel direction.
                    LightKind::Directional { direction } => (
                        (-(view3 * direction)).extend(0.0),
                        Vec3::new(0.0, 0.0, -1.0),
                        180.0,
                        0.0,
                    ),
                    LightKind::Spot {
                        position,
                        direction,
                        cutoff,
                        exponent,
                    } => (view * position.extend(1.0), view3 * direction, cutoff, exponent),
                };
                Light {
                    position,
                    ambient: l.ambient,
                    diffuse: l.color,
                    specular: l.color,
                    spot_direction,
                    spot_exponent,
                    spot_cutoff,
                    constant_attenuation: l.attenuation[0],
                    linear_attenuation: l.attenuation[1],
                    quadratic_attenuation: l.attenuation[2],
                }
            })
            .collect();
        let mut objects: Vec<PreparedObject> = scene
            .objects
            .iter()
            .zip(meshes)
            .enumerate()
            .map(|(index, (o, mesh))| {
                let shader = resolve_shader(o, &lights, scene.global_ambient);
                let alpha = if let PreparedShader::Plain(p) = &shader {
                    p.color.w
                } else {
                    1.0
                };
                let translucent = o.opacity * alpha < 1.0;
                let settings = &scene.settings;
                let depth = match (settings.depth_test, translucent) {
                    (false, _) => DepthState::DISABLED,
                    (true, false) => DepthState::LESS_WRITE,
                    (true, true) => DepthState::LESS_READ_ONLY,
                };
                let blend = match (translucent, settings.blend) {
                    (false, _) | (true, BlendMode::None) => None,
                    (true, BlendMode::Auto) => Some(BlendState::ALPHA),
                    (true, BlendMode::Additive) => Some(BlendState::ADDITIVE),
                };
                let state = State {
                    fill_rule: settings.fill_rule,
                    cull: o.cull.unwrap_or(settings.cull),
                    depth,
                    blend,
                    object_id: index as u32,
                    ..State::default()
                };
                let eye_depth = (view * o.model.w_axis).z;
                PreparedObject {
                    name: o.name.clone(),
                    index,
                    mesh,
                    model: o.model,
                    transforms: Transforms::new(o.model, view, projection),
                    shader,
                    per_fragment: o.per_fragment,
                    opacity: o.opacity,
                    translucent,
                    eye_depth,
                    state,
                }
            })
            .collect();
        // Opaque first in file order, then translucent back to front (farthest: most negative z).
        objects.sort_by(|a, b| match (a.translucent, b.translucent) {
            (false, false) => a.index.cmp(&b.index),
            (true, true) => a.eye_depth.total_cmp(&b.eye_depth).then(a.index.cmp(&b.index)),
            (x, _) => x.cmp(&!x),
        });
        let sky_state = State {
            fill_rule: scene.settings.fill_rule,
            cull: CullMode::None,
            depth: DepthState::DISABLED,
            blend: None,
            object_id: scene.objects.len() as u32,
            ..State::default()
        };
        self.sky = scene.background.sky.then(|| PreparedSky {
            inverse_projection: projection.inverse(),
            state: sky_state,
        });
        self.view = view;
        self.projection = projection;
        self.lights = lights;
        self.objects = objects;
    }
}

/// Builds an object's concrete shader from its optics: `Eta = n_outside / n_object` when a
/// material or index is given, the slide's values otherwise; chromatic spreads `EtaR, EtaB`
/// 0.02 either side of `EtaG`, as on the slide (0.65, 0.67, 0.69).
pub fn resolve_shader(o: &Object, lights: &[Light], global_ambient: Vec3) -> PreparedShader {
    let p = &o.optics;
    let eta = p.eta.or(p.index.map(|n| p.outside / n));
    match o.shader {
        ShaderName::Fresnel => {
            let d = Fresnel::default();
            PreparedShader::Fresnel(Fresnel {
                eta: eta.unwrap_or(d.eta),
                fresnel_power: p.fresnel_power.unwrap_or(d.fresnel_power),
            })
        }
        ShaderName::Chromatic => {
            let d = Chromatic::default();
            let [eta_r, eta_g, eta_b] = p
                .eta_rgb
                .or(eta.map(|e| [e - 0.02, e, e + 0.02]))
                .unwrap_or([d.eta_r, d.eta_g, d.eta_b]);
            PreparedShader::Chromatic(Chromatic {
                eta_r,
                eta_g,
                eta_b,
                fresnel_power: p.fresnel_power.unwrap_or(d.fresnel_power),
            })
        }
        ShaderName::PhongRefract => {
            let mut material = p.phong;
            if let Some(e) = p.eta.filter(|e| *e > 0.0) {
                material.index = p.outside / e;
            }
            PreparedShader::PhongRefract(PhongRefract {
                material,
                lights: lights.to_vec(),
                global_ambient,
                outside_index: p.outside,
            })
        }
        ShaderName::Plain => PreparedShader::Plain(Plain { color: p.color }),
    }
}

/// How to render.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderOptions {
    /// Overrides the scene's size.
    pub size: Option<(u32, u32)>,
    /// Overrides the scene's thread count.
    pub threads: Option<usize>,
    /// The framebuffer's colour format (`Rgba32Float` keeps values past 1 for EXR output).
    pub format: ColorFormat,
    /// Keep a coverage buffer (`object_id + 1` per pixel; the sky writes none).
    pub coverage: bool,
}

/// One draw's report.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawRecord {
    /// The object's name (`sky` for the sky box).
    pub name: String,
    /// Counts and times.
    pub report: DrawReport,
}

/// A rendered frame.
#[derive(Debug)]
pub struct Rendered {
    /// The image (and depth, and coverage when asked for).
    pub framebuffer: Framebuffer,
    /// One record per draw, in draw order.
    pub draws: Vec<DrawRecord>,
    /// All draws summed.
    pub total: DrawReport,
    /// Wall time of the whole frame, clearing included.
    pub elapsed: Duration,
}

/// Prepares and renders a scene.
pub fn render_scene(scene: &Scene, options: &RenderOptions) -> Result<Rendered, RenderError> {
    let mut prepared = prepare(scene)?;
    if let Some((w, h)) = options.size {
        prepared.set_size(w, h)?;
    }
    render_prepared(&prepared, options)
}

/// A pipeline for `threads` (rayon's global pool when `None`).
pub fn pipeline(threads: Option<usize>) -> Result<Pipeline, RenderError> {
    match threads {
        None | Some(0) => Ok(Pipeline::new()),
        Some(n) => Pipeline::with_threads(n).map_err(|e| RenderError::Threads(e.to_string())),
    }
}

/// Renders a prepared scene (its own size; `options.size` is ignored here).
pub fn render_prepared(p: &PreparedScene, options: &RenderOptions) -> Result<Rendered, RenderError> {
    let pipeline = pipeline(options.threads.or(p.scene.settings.threads))?;
    render_with(&pipeline, p, options)
}

/// [`render_prepared`] on a given pipeline (reused across turntable frames).
pub fn render_with(pipeline: &Pipeline, p: &PreparedScene, options: &RenderOptions) -> Result<Rendered, RenderError> {
    let start = Instant::now();
    let env = CubeSampler::new(&p.environment, p.filter, p.seamless);
    let (framebuffer, results) = render_frame(pipeline, p, options, &env)?;
    let draws: Vec<DrawRecord> = results
        .into_iter()
        .map(|(name, report)| DrawRecord { name, report })
        .collect();
    let mut total = DrawReport::default();
    for d in &draws {
        total.stats += d.report.stats;
        total.times += d.report.times;
    }
    Ok(Rendered {
        framebuffer,
        draws,
        total,
        elapsed: start.elapsed(),
    })
}

/// How a frame's draws are issued: plainly ([`Pipeline`]), or tracing a pixel as they go (the
/// oracle's explanations). The scene code is written once, against this.
pub trait DrawCall {
    /// What one draw returns.
    type Out;
    /// Issues one draw.
    fn issue<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<Self::Out, DrawError>
    where
        P::Varyings: fmt::Debug;
}

impl DrawCall for Pipeline {
    type Out = DrawReport;
    fn issue<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<DrawReport, DrawError>
    where
        P::Varyings: fmt::Debug,
    {
        self.draw(fb, state, draw)
    }
}

/// Draws a frame: clear, the sky box, the objects in order, each through `calls`, sampling the
/// environment through `env`. Returns the framebuffer and each draw's name and result.
pub fn render_frame<D: DrawCall, S: SamplerCube + Sync>(
    calls: &D,
    p: &PreparedScene,
    options: &RenderOptions,
    env: &S,
) -> Result<(Framebuffer, Vec<(String, D::Out)>), RenderError> {
    let mut fb = Framebuffer::new(p.width, p.height, options.format).map_err(RenderError::Size)?;
    fb.clear_color(p.clear);
    fb.clear_depth(1.0);
    let mut draws = Vec::new();
    if let Some(sky) = &p.sky {
        let out = calls
            .issue(
                &mut fb,
                &sky.state,
                &Draw::new(
                    &PreparedSky::TRIANGLE,
                    &[0, 1, 2],
                    |&ndc: &Vec2| (ndc.extend(0.0).extend(1.0), ndc),
                    |_, ndc: &Vec2| env.texture(sky.ray(*ndc)),
                ),
            )
            .map_err(|error| RenderError::Draw {
                object: "sky".into(),
                error,
            })?;
        draws.push(("sky".to_string(), out));
    }
    if options.coverage {
        fb = fb.with_coverage();
    }
    for o in &p.objects {
        let out = draw_object(calls, &mut fb, o, env).map_err(|error| RenderError::Draw {
            object: o.name.clone(),
            error,
        })?;
        draws.push((o.name.clone(), out));
    }
    Ok((fb, draws))
}

/// The vertex attributes as the shaders name them.
#[inline(always)]
fn attributes(v: &Vertex) -> VertexIn {
    VertexIn {
        position: v.position,
        normal: v.normal,
    }
}

/// One object's draw: the shader's vertex and fragment stages as the pipeline's closures.
fn draw_object<D: DrawCall, S: SamplerCube + Sync>(
    calls: &D,
    fb: &mut Framebuffer,
    o: &PreparedObject,
    env: &S,
) -> Result<D::Out, DrawError> {
    let t = &o.transforms;
    let (vertices, indices, state) = (&o.mesh.vertices[..], &o.mesh.indices[..], &o.state);
    let alpha = o.opacity;
    let out = move |c: Vec4| c.truncate().extend(c.w * alpha);
    macro_rules! draw {
        ($vs:expr, $fs:expr) => {
            calls.issue(
                fb,
                state,
                &Draw::new(
                    vertices,
                    indices,
                    |v: &Vertex| $vs(&attributes(v)),
                    |_, v: &_| out($fs(v)),
                ),
            )
        };
    }
    match (&o.shader, o.per_fragment) {
        (PreparedShader::Fresnel(s), false) => draw!(|v| s.vertex(t, v), |v| s.fragment(env, v)),
        (PreparedShader::Fresnel(s), true) => {
            draw!(|v| s.vertex_per_fragment(t, v), |v| s.fragment_per_fragment(t, env, v))
        }
        (PreparedShader::Chromatic(s), false) => draw!(|v| s.vertex(t, v), |v| s.fragment(env, v)),
        (PreparedShader::Chromatic(s), true) => {
            draw!(|v| s.vertex_per_fragment(t, v), |v| s.fragment_per_fragment(t, env, v))
        }
        (PreparedShader::PhongRefract(s), false) => {
            draw!(|v| s.vertex(t, v), |v| s.fragment(env, v))
        }
        (PreparedShader::PhongRefract(s), true) => {
            draw!(|v| s.vertex_per_fragment(t, v), |v| s.fragment_per_fragment(t, env, v))
        }
        (PreparedShader::Plain(s), false) => draw!(|v| s.vertex(t, v), |v: &Vec4| *v),
        (PreparedShader::Plain(s), true) => draw!(|v| SurfaceVaryings::vertex(t, v), |v| s.fragment_per_fragment(v)),
    }
}
