//! Preparing a scene for one camera: the meshes and the environment loaded once, then
//! everything placed (lights in eye coordinates, each object's transforms, shader and
//! fixed-function state, the draw order, the sky) again whenever the camera or the size changes.

use prism_shaders::arithmetic::VertexArithmetic;
use std::sync::Arc;

use glam::{Mat3, Mat4, Vec3, Vec4};
use prism_shaders::{Light, Transforms};

use prism::framebuffer::ColorFormat;
use prism::mesh::{Mesh, MeshError};
use prism::state::{BlendState, DepthState, State};
use prism::texture::{CubeMap, CubeMapError, CubeSampler, Filter, FilterModel, MipLevels};

use super::sky::place_sky;
use super::{PreparedShader, PreparedSky, RenderError, resolve_shader};
use crate::limits::{self, MemoryEstimate};
use crate::{BlendMode, Camera, EnvironmentSource, LightKind, LightSpec, MeshSource, Object, Scene, Settings};

/// One object, ready to draw on any backend.
#[derive(Clone, Debug)]
pub struct PreparedObject {
    /// Its name.
    pub name: String,
    /// Its index in the scene file (also `state.object_id`).
    pub index: usize,
    /// The geometry (model space).
    pub mesh: Arc<Mesh>,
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
    /// Its mipmap levels, built once, when the scene mipmaps its lookups.
    pub mip_levels: Option<Arc<MipLevels>>,
    /// The cube-map filter.
    pub filter: Filter,
    /// `TEXTURE_CUBE_MAP_SEAMLESS`.
    pub seamless: bool,
    /// The texture arithmetic.
    pub filter_model: FilterModel,
    /// The arithmetic of the shaders' vertex stages: prism's own, or lavapipe's
    /// (`prism compare` takes the peer's, [`prism_shaders::arithmetic`]).
    pub vertex_arithmetic: VertexArithmetic,
    /// The clear colour.
    pub clear: Vec4,
    /// The sky box, when the background is the environment.
    pub sky: Option<PreparedSky>,
    /// Lights in eye coordinates (as the phong-refract shaders hold them).
    pub lights: Vec<Light>,
    /// Things worth telling the user (an OBJ without normals, more than 8 lights).
    pub warnings: Vec<String>,
    /// What the scene takes in memory besides the framebuffer, estimated before it was loaded
    /// (each frame checks it with its framebuffer against the budget, [`crate::limits`]).
    pub memory: MemoryEstimate,
}

/// Loads one mesh; `true` when its normals had to be computed.
pub fn load_mesh(source: &MeshSource) -> Result<(Mesh, bool), MeshError> {
    Ok(match *source {
        MeshSource::Obj(ref path) => return Mesh::load_obj(path),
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
    prepare_with(scene, None)
}

/// [`prepare`], with the environment (and its mipmap levels, where both mipmap) taken from
/// `loaded` when that scene's environment comes from the same source: what a sweep over many
/// variants of one scene loads once. The environment is loaded as usual otherwise.
pub fn prepare_like(scene: &Scene, loaded: &PreparedScene) -> Result<PreparedScene, RenderError> {
    prepare_with(scene, Some(loaded).filter(|l| l.scene.environment == scene.environment))
}

/// [`prepare`], the environment taken from `loaded` where given.
fn prepare_with(scene: &Scene, loaded: Option<&PreparedScene>) -> Result<PreparedScene, RenderError> {
    crate::check_size(scene.width, scene.height).map_err(RenderError::Scene)?;
    scene
        .camera
        .check()
        .map_err(|m| RenderError::Scene(format!("{}: camera: {m}", scene.file)))?;
    // Every limit that needs a file read, and the memory estimate, before anything is loaded.
    let memory = limits::estimate(scene)?;
    let samples = scene.settings.samples;
    let framebuffer = limits::framebuffer_bytes(scene.width, scene.height, ColorFormat::Rgba8Unorm, false, samples);
    memory.check(scene, framebuffer).map_err(RenderError::Limit)?;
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
        meshes.push(Arc::new(mesh));
    }
    if scene.lights.len() > prism_shaders::phong_refract::MAX_LIGHTS {
        warnings.push(format!(
            "{} lights given; the light model uses the first {}",
            scene.lights.len(),
            prism_shaders::phong_refract::MAX_LIGHTS
        ));
    }
    let environment = match loaded {
        Some(l) => l.environment.clone(),
        None => load_environment(&scene.environment).map_err(RenderError::Environment)?,
    };
    let mip_levels = scene.settings.mipmaps.then(|| {
        loaded
            .and_then(|l| l.mip_levels.clone())
            .unwrap_or_else(|| Arc::new(MipLevels::new(&environment)))
    });
    let mut prepared = PreparedScene {
        scene: scene.clone(),
        width: scene.width,
        height: scene.height,
        view: Mat4::IDENTITY,
        projection: Mat4::IDENTITY,
        objects: Vec::new(),
        mip_levels,
        environment,
        filter: scene.settings.filter,
        seamless: scene.settings.seamless,
        filter_model: scene.settings.filter_model,
        vertex_arithmetic: VertexArithmetic::Exact,
        clear: scene.background.clear,
        sky: None,
        lights: Vec::new(),
        warnings,
        memory,
    };
    prepared.place(meshes);
    Ok(prepared)
}

impl PreparedScene {
    /// Every draw's state: the objects' in order, then the sky's.
    pub fn states_mut(&mut self) -> impl Iterator<Item = &mut State> {
        let sky = self.sky.iter_mut().map(|s| &mut s.state);
        self.objects.iter_mut().map(|o| &mut o.state).chain(sky)
    }

    /// Whether the sky box can be drawn after the objects, behind them, with the same image:
    /// when every object is opaque (no blending, or `ONE, ZERO`, which replaces a finite
    /// colour) and depth-tested `LESS` with writes against the cleared depth of 1. Then each sample an object covered holds that object's colour
    /// and a depth below 1 whichever comes first, and the sky, tested `LEQUAL` at depth 1,
    /// reaches exactly the others. Drawn first, the sky would be shaded under every object too
    /// (GL's sky-box-last idiom; `prism bench --ablate sky-last` measures what it saves).
    pub fn sky_behind(&self) -> bool {
        self.sky.is_some()
            && self.objects.iter().all(|o| {
                o.state.blend.is_none_or(|b| b == BlendState::REPLACE) && o.state.depth == DepthState::LESS_WRITE
            })
    }

    /// The environment as the shaders sample it: this scene's filter, seam mode and
    /// arithmetic model.
    pub fn sampler(&self) -> CubeSampler<'_> {
        CubeSampler::new(&self.environment, self.filter, self.seamless).with_model(self.filter_model)
    }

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
        let samples = self.scene.settings.samples;
        let framebuffer = limits::framebuffer_bytes(width, height, ColorFormat::Rgba8Unorm, false, samples);
        self.memory
            .check(&self.scene, framebuffer)
            .map_err(RenderError::Limit)?;
        self.scene.width = width;
        self.scene.height = height;
        self.width = width;
        self.height = height;
        self.replace();
        Ok(())
    }

    /// Places everything again with the meshes already loaded (each back at its file index).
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
    fn place(&mut self, meshes: Vec<Arc<Mesh>>) {
        let scene = &self.scene;
        let view = scene.camera.view();
        let projection = scene.camera.projection(self.width as f32 / self.height as f32);
        let lights: Vec<Light> = scene.lights.iter().map(|l| eye_light(l, view)).collect();
        let mut objects: Vec<PreparedObject> = scene
            .objects
            .iter()
            .zip(meshes)
            .enumerate()
            .map(|(index, (o, mesh))| place_object(scene, index, o, mesh, view, projection, &lights))
            .collect();
        sort_draw_order(&mut objects);
        self.sky = place_sky(scene, projection);
        self.view = view;
        self.projection = projection;
        self.lights = lights;
        self.objects = objects;
    }
}

/// `glLight`: a light's position and spot direction taken to eye coordinates by the view matrix,
/// as GL stores them when the light is set.
fn eye_light(l: &LightSpec, view: Mat4) -> Light {
    let view3 = Mat3::from_mat4(view);
    let (position, spot_direction, spot_cutoff, spot_exponent) = match l.kind {
        LightKind::Point { position } => ((view * position.extend(1.0)), Vec3::new(0.0, 0.0, -1.0), 180.0, 0.0),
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
}

/// One object placed for the camera: its transforms, resolved shader, translucency, sort key and
/// fixed-function state.
fn place_object(
    scene: &Scene,
    index: usize,
    o: &Object,
    mesh: Arc<Mesh>,
    view: Mat4,
    projection: Mat4,
    lights: &[Light],
) -> PreparedObject {
    let shader = resolve_shader(o, lights, scene.global_ambient);
    let alpha = if let PreparedShader::Plain(p) = &shader {
        p.color.w
    } else {
        1.0
    };
    let translucent = o.opacity * alpha < 1.0;
    let state = object_state(&scene.settings, o, index, translucent);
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
}

/// Per-fragment operations of an object's draw: the depth test (`LESS`, read-only when
/// translucent), blending for translucent objects, culling, the edge rule and its coverage id.
fn object_state(settings: &Settings, o: &Object, index: usize, translucent: bool) -> State {
    let depth = match (settings.depth_test, translucent) {
        (false, _) => DepthState::DISABLED,
        (true, false) => DepthState::LESS_WRITE,
        (true, true) => DepthState::LESS_READ_ONLY,
    };
    let blend = match (translucent, settings.blend) {
        (false, _) | (true, BlendMode::None) => None,
        (true, BlendMode::Auto) => Some(BlendState::ALPHA),
        (true, BlendMode::Additive) => Some(BlendState::ADDITIVE),
    }
    .map(|b| BlendState {
        arithmetic: settings.blend_arithmetic,
        ..b
    });
    State {
        fill_rule: settings.fill_rule,
        cull: o.cull.unwrap_or(settings.cull),
        depth,
        blend,
        object_id: index as u32,
        centroid: settings.centroid,
        interpolation: settings.interpolation,
        ..State::default()
    }
}

/// The draw order: opaque objects first in file order, then translucent ones back to front
/// (farthest, the most negative eye-space z, first).
fn sort_draw_order(objects: &mut [PreparedObject]) {
    objects.sort_by(|a, b| match (a.translucent, b.translucent) {
        (false, false) => a.index.cmp(&b.index),
        (true, true) => a.eye_depth.total_cmp(&b.eye_depth).then(a.index.cmp(&b.index)),
        (x, _) => x.cmp(&!x),
    });
}
