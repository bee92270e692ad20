//! The scene every subcommand starts from: the scene file (docs/scenes.md) or the built-in
//! `chromatic.toml`, changed by the command line's overrides (docs/cli.md, "Overrides"), then
//! prepared for drawing with its warnings printed.
//!
//! The overrides apply in one order: mesh, environment, size, camera (checked again as a whole,
//! so `--eye` equal to the target is refused), every object's shading, then the pipeline
//! settings and the clear colour.

use std::path::Path;

use glam::Mat4;
use prism_scene::render::{self, PreparedScene};
use prism_scene::{EnvironmentSource, MeshSource, Object, Scene, Site};

use crate::{CliResult, Overrides};

/// The scene at `path` (or the built-in one) with the overrides applied, prepared for drawing
/// (`PreparedScene::scene` keeps the scene itself); the preparation's warnings go to stderr.
pub fn load_prepared(path: Option<&Path>, overrides: &Overrides) -> CliResult<PreparedScene> {
    let mut scene = load_scene(path)?;
    apply_overrides(&mut scene, overrides)?;
    let prepared = render::prepare(&scene)?;
    warn(&prepared);
    Ok(prepared)
}

/// The scene at `path` (or the built-in one) with the overrides applied, not prepared: for a
/// renderer that loads what it needs itself (`prism truth`).
pub fn load_with_overrides(path: Option<&Path>, overrides: &Overrides) -> CliResult<Scene> {
    let mut scene = load_scene(path)?;
    apply_overrides(&mut scene, overrides)?;
    Ok(scene)
}

/// The scene file, or the built-in one.
fn load_scene(path: Option<&Path>) -> CliResult<Scene> {
    Ok(match path {
        Some(p) => Scene::load(p)?,
        None => Scene::builtin(),
    })
}

/// Applies the command line's overrides to a scene.
fn apply_overrides(scene: &mut Scene, o: &Overrides) -> CliResult<()> {
    if let Some(path) = &o.mesh {
        override_mesh(scene, path);
    }
    if let Some(path) = &o.env {
        scene.environment = environment_at(path);
        scene.sites.environment = Site::option("--env");
    }
    if let Some((w, h)) = o.size {
        scene.width = w;
        scene.height = h;
        scene.sites.size = Site::option("--size");
    }
    override_camera(scene, o)?;
    override_objects(scene, o);
    override_settings(scene, o);
    Ok(())
}

/// `--mesh`: the OBJ as the one object, identity model matrix, the first object's shading.
fn override_mesh(scene: &mut Scene, path: &Path) {
    let first = scene.objects[0].clone();
    let name = path
        .file_stem()
        .map_or("mesh".into(), |s| s.to_string_lossy().into_owned());
    scene.objects = vec![Object {
        name,
        mesh: MeshSource::Obj(path.to_path_buf()),
        site: Site::option("--mesh"),
        model: Mat4::IDENTITY,
        opacity: 1.0,
        ..first
    }];
}

/// `--env`: a folder of six faces, or one image whose layout its aspect ratio gives.
fn environment_at(path: &Path) -> EnvironmentSource {
    if path.is_dir() {
        EnvironmentSource::Dir(path.to_path_buf())
    } else {
        EnvironmentSource::Image {
            path: path.to_path_buf(),
            layout: None,
            size: None,
        }
    }
}

/// `--eye`, `--target`, `--up`, `--fovy`, `--near`, `--far`, then the camera checked as a whole.
fn override_camera(scene: &mut Scene, o: &Overrides) -> CliResult<()> {
    let c = &mut scene.camera;
    c.eye = o.eye.unwrap_or(c.eye);
    c.target = o.target.unwrap_or(c.target);
    c.up = o.up.unwrap_or(c.up);
    c.fovy = o.fovy.unwrap_or(c.fovy);
    c.near = o.near.unwrap_or(c.near);
    c.far = o.far.unwrap_or(c.far);
    c.check()
        .map_err(|m| format!("camera (after the command line's changes): {m}"))?;
    Ok(())
}

/// `--shader`, `--eta`, `--eta-rgb`, `--fresnel-power`, `--per-fragment`, `--cull`: for every object.
fn override_objects(scene: &mut Scene, o: &Overrides) {
    for obj in &mut scene.objects {
        if let Some(s) = o.shader {
            obj.shader = s;
        }
        if o.eta.is_some() {
            obj.optics.eta = o.eta;
        }
        if o.eta_rgb.is_some() {
            obj.optics.eta_rgb = o.eta_rgb;
        }
        if o.fresnel_power.is_some() {
            obj.optics.fresnel_power = o.fresnel_power;
        }
        if o.per_fragment {
            obj.per_fragment = true;
        }
        if let Some(cull) = o.cull {
            obj.cull = Some(cull);
        }
    }
}

/// `--samples`, `--seamless`, `--mipmaps`, `--filter-model`, `--blend-arithmetic`, `--fill-rule`, `--cull`,
/// `--threads`, and `--clear` (which replaces a sky box).
fn override_settings(scene: &mut Scene, o: &Overrides) {
    let s = &mut scene.settings;
    s.samples = o.samples.unwrap_or(s.samples);
    s.centroid |= o.centroid;
    s.seamless = o.seamless.unwrap_or(s.seamless);
    s.mipmaps = o.mipmaps.unwrap_or(s.mipmaps);
    s.filter_model = o.filter_model.unwrap_or(s.filter_model);
    s.blend_arithmetic = o.blend_arithmetic.unwrap_or(s.blend_arithmetic);
    s.interpolation = o.interpolation.unwrap_or(s.interpolation);
    s.fill_rule = o.fill_rule.unwrap_or(s.fill_rule);
    if let Some(cull) = o.cull {
        s.cull = cull;
    }
    if let Some(t) = o.threads {
        s.threads = Some(t as usize);
    }
    if let Some(clear) = o.clear {
        scene.background.clear = clear;
        scene.background.sky = false;
    }
}

/// The preparation's warnings (an OBJ without normals, …), one line each on stderr.
fn warn(prepared: &PreparedScene) {
    for w in &prepared.warnings {
        eprintln!("prism: warning: {w}");
    }
}
