//! From a checked [`Scene`] to what the reference renders, in f64: the camera (`lookAt`,
//! `perspective`), each object's exact surface, its eye-to-object matrix and normal matrix, its
//! shader's parameters, culling and translucency, in the scene's draw order; the lights in eye
//! coordinates; the environment as prism-scene loads it. What the reference cannot render
//! exactly is refused here, in one line naming the file and the key.

use glam::{DMat3, DMat4, DVec3, DVec4, Mat4};
use prism::state::CullMode;
use prism::texture::{CubeMap, Filter};
use prism_scene::render::{PreparedShader, load_environment, resolve_shader};
use prism_scene::{BlendMode, LightKind, LightSpec, Scene, limits};

use crate::geometry::Surface;
use crate::shaders::{Light64, Shader64};

/// The most pixels the reference renders (4096², 512 MiB of f64 RGBA).
pub const MAX_PIXELS: u64 = 1 << 24;

/// The largest `--spp` (N×N samples a pixel).
pub const MAX_SPP: u32 = 64;

/// The most samples in all: 2^34 (a 512² image at 256×256 a pixel).
pub const MAX_SAMPLES: u64 = 1 << 34;

/// Why the reference cannot render a scene: one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TruthError(pub String);

impl std::fmt::Display for TruthError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for TruthError {}

/// One object as the reference sees it.
#[derive(Clone, Debug)]
pub struct TruthObject {
    /// Its name.
    pub name: String,
    /// The exact surface (object space).
    pub surface: Surface,
    /// `MVMatrix⁻¹`: eye to object coordinates.
    pub eye_to_object: DMat4,
    /// The eye (the eye-space origin) in object coordinates: where every ray starts.
    pub eye_in_object: DVec3,
    /// `NormalMatrix`: the inverse-transpose of `MVMatrix`'s 3×3.
    pub normal_matrix: DMat3,
    /// `MVMatrix` mirrors (negative determinant): counter-clockwise faces become clockwise.
    pub mirrored: bool,
    /// The shader in f64.
    pub shader: Shader64,
    /// Its culling.
    pub cull: CullMode,
    /// Multiplies the fragment's alpha.
    pub opacity: f64,
    /// Drawn after the opaque objects, blended, without depth writes.
    pub translucent: bool,
}

/// A scene ready for the reference: see the module docs.
pub struct TruthScene {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// `tan(fovy/2)·aspect` and `tan(fovy/2)`: the eye ray through NDC `(x, y)` is
    /// `(x·tan_x, y·tan_y, −1)`.
    pub tan_x: f64,
    /// See `tan_x`.
    pub tan_y: f64,
    /// The near and far planes: a hit at eye depth `t` is seen when `near ≤ t ≤ far`.
    pub near: f64,
    /// See `near`.
    pub far: f64,
    /// Opaque objects in file order, then translucent ones back to front.
    pub objects: Vec<TruthObject>,
    /// The environment.
    pub environment: CubeMap,
    /// Its filter.
    pub filter: Filter,
    /// `TEXTURE_CUBE_MAP_SEAMLESS`.
    pub seamless: bool,
    /// The sky box along the eye ray, else the clear colour.
    pub sky: bool,
    /// The clear colour.
    pub clear: DVec4,
    /// How translucent objects blend.
    pub blend: BlendMode,
}

/// `glLight`: a light taken to eye coordinates by the view matrix.
fn eye_light(l: &LightSpec, view: DMat4) -> Light64 {
    let view3 = DMat3::from_mat4(view);
    let none = (DVec3::NEG_Z, 180.0, 0.0);
    let (position, (spot_direction, spot_cutoff, spot_exponent)) = match l.kind {
        LightKind::Point { position } => (view * position.as_dvec3().extend(1.0), none),
        LightKind::Directional { direction } => ((-(view3 * direction.as_dvec3())).extend(0.0), none),
        LightKind::Spot {
            position,
            direction,
            cutoff,
            exponent,
        } => (
            view * position.as_dvec3().extend(1.0),
            (view3 * direction.as_dvec3(), cutoff as f64, exponent as f64),
        ),
    };
    Light64 {
        position,
        ambient: l.ambient.as_dvec3(),
        diffuse: l.color.as_dvec3(),
        specular: l.color.as_dvec3(),
        spot_direction,
        spot_exponent,
        spot_cutoff,
        attenuation: l.attenuation.map(|a| a as f64),
    }
}

/// Checks `spp` and the image size against the limits, before anything is allocated.
pub fn check_limits(width: u32, height: u32, spp: u32) -> Result<(), TruthError> {
    if spp == 0 || spp > MAX_SPP {
        return Err(TruthError(format!(
            "--spp {spp}: the samples a pixel are N×N with N from 1 to {MAX_SPP}"
        )));
    }
    let pixels = u64::from(width) * u64::from(height);
    if pixels > MAX_PIXELS {
        return Err(TruthError(format!(
            "size {width}x{height}: the reference renders at most {MAX_PIXELS} pixels (4096x4096)"
        )));
    }
    let samples = pixels * u64::from(spp) * u64::from(spp);
    if samples > MAX_SAMPLES {
        return Err(TruthError(format!(
            "size {width}x{height} at --spp {spp}: {samples} samples; at most {MAX_SAMPLES} (2^34)"
        )));
    }
    Ok(())
}

/// The model matrix in f64 (the scene's f32 values, widened).
fn widen(m: Mat4) -> DMat4 {
    m.as_dmat4()
}

impl TruthScene {
    /// Checks what the reference needs and loads the environment.
    pub fn new(scene: &Scene) -> Result<TruthScene, TruthError> {
        let fault = |m: String| TruthError(format!("{}: {m}", scene.file));
        prism_scene::check_size(scene.width, scene.height).map_err(fault)?;
        scene.camera.check().map_err(|m| fault(format!("camera: {m}")))?;
        for (k, o) in scene.objects.iter().enumerate() {
            if Surface::of(&o.mesh).is_none() {
                let message = format!("truth needs analytic objects: object '{}' is an OBJ mesh", o.name);
                let mut site = o.site.clone();
                if site.key.is_empty() {
                    site.key = format!("objects[{k}].mesh");
                }
                return Err(TruthError(site.error(message).to_string()));
            }
        }
        if !scene.settings.depth_test {
            return Err(fault(
                "pipeline.depth_test: the reference needs the depth test (without it the image depends on triangle order)".into(),
            ));
        }
        let memory = limits::estimate(scene).map_err(|e| TruthError(e.to_string()))?;
        // The image (f64 RGBA, the silhouettes) and the rows it is assembled from, per pixel.
        let image = u64::from(scene.width) * u64::from(scene.height) * 80;
        memory.check(scene, image).map_err(|e| TruthError(e.to_string()))?;
        let environment = load_environment(&scene.environment).map_err(|e| fault(format!("environment: {e}")))?;
        Ok(TruthScene::place(scene, environment))
    }

    /// Places everything for the camera (see the module docs).
    fn place(scene: &Scene, environment: CubeMap) -> TruthScene {
        let c = &scene.camera;
        let view = DMat4::look_at_rh(c.eye.as_dvec3(), c.target.as_dvec3(), c.up.as_dvec3());
        let lights: Vec<Light64> = scene.lights.iter().map(|l| eye_light(l, view)).collect();
        let ga = scene.global_ambient.as_dvec3();
        let mut placed: Vec<(usize, f64, TruthObject)> = Vec::new();
        for (index, o) in scene.objects.iter().enumerate() {
            let prepared = resolve_shader(o, &[], scene.global_ambient);
            let alpha = match &prepared {
                PreparedShader::Plain(p) => p.color.w,
                _ => 1.0,
            };
            let model_view = view * widen(o.model);
            let m3 = DMat3::from_mat4(model_view);
            let eye_to_object = model_view.inverse();
            let object = TruthObject {
                name: o.name.clone(),
                surface: Surface::of(&o.mesh).unwrap_or(Surface::Sphere { radius: 0.0 }),
                eye_to_object,
                eye_in_object: eye_to_object.transform_point3(DVec3::ZERO),
                normal_matrix: m3.inverse().transpose(),
                mirrored: m3.determinant() < 0.0,
                shader: Shader64::from_prepared(&prepared, &lights, ga),
                cull: o.cull.unwrap_or(scene.settings.cull),
                opacity: o.opacity as f64,
                translucent: o.opacity * alpha < 1.0,
            };
            placed.push((index, (view * widen(o.model).w_axis).z, object));
        }
        // Opaque objects in file order, then translucent ones farthest (most negative z) first.
        placed.sort_by(|a, b| match (a.2.translucent, b.2.translucent) {
            (false, false) => a.0.cmp(&b.0),
            (true, true) => a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)),
            (x, _) => x.cmp(&!x),
        });
        let tan_y = (0.5 * (c.fovy as f64).to_radians()).tan();
        TruthScene {
            width: scene.width,
            height: scene.height,
            tan_x: tan_y * (scene.width as f64 / scene.height as f64),
            tan_y,
            near: c.near as f64,
            far: c.far as f64,
            objects: placed.into_iter().map(|p| p.2).collect(),
            environment,
            filter: scene.settings.filter,
            seamless: scene.settings.seamless,
            sky: scene.background.sky,
            clear: scene.background.clear.as_dvec4(),
            blend: scene.settings.blend,
        }
    }
}
