//! From the file as written ([`crate::file`]) to the checked model ([`crate::model`]).
//!
//! One function per table, called in the order the file's tables are checked: size, camera,
//! environment, background, pipeline, lights, objects. Each fills in the defaults and checks
//! the values the model needs; the first fault is returned as a [`SceneError`] that points at
//! the line holding the value (the [`Ctx`] turns toml's byte spans into lines and columns).

use std::ops::Range;
use std::path::{Path, PathBuf};

use glam::{EulerRot, Mat4, Quat, Vec3, Vec4};
use prism_shaders::materials::AIR;
use prism_shaders::{Material, PhongMaterial};
use toml::Spanned;

use prism::mesh::{MAX_MESH_TRIANGLES, Mesh};
use prism::texture::layout::MAX_RESAMPLED_SIZE;
use prism::texture::{Filter, Layout};

use crate::file::{
    BackgroundFile, CameraFile, EnvironmentFile, LightFile, MeshFile, ObjectFile, PhongFile, PipelineFile, Scale,
    SceneFile, TransformFile,
};
use crate::limits::{MAX_LIGHTS, MAX_OBJECTS, MAX_THREADS};
use crate::{
    Background, BlendMode, Camera, EnvironmentSource, LightKind, LightSpec, MeshSource, Object, Optics, Origin, Scene,
    SceneError, Settings, ShaderName, Site, Sites, check_size, default_tolerance, line_column, parse_blend_arithmetic,
    parse_cull, parse_fill_rule, parse_filter_model,
};

/// Validation context: the text (for spans), the file name and the folder paths are relative to.
pub(crate) struct Ctx<'a> {
    /// The scene text, to turn spans into lines and columns.
    pub(crate) text: &'a str,
    /// The file's name in errors.
    pub(crate) file: &'a str,
    /// The folder relative paths are resolved against.
    pub(crate) base: &'a Path,
}

impl Ctx<'_> {
    /// The file, line and column of a span's start.
    fn origin(&self, span: Range<usize>) -> Origin {
        let (line, column) = line_column(self.text, span.start);
        Origin {
            file: self.file.to_string(),
            line,
            column,
        }
    }

    /// An error at `span`, naming `key`.
    fn err<T>(&self, span: Range<usize>, key: impl Into<String>, message: impl Into<String>) -> Result<T, SceneError> {
        Err(SceneError {
            origin: self.origin(span),
            key: Some(key.into()),
            message: message.into(),
        })
    }

    /// The site of a value at `span` named `key`.
    fn site(&self, span: Range<usize>, key: impl Into<String>) -> Site {
        Site {
            origin: self.origin(span),
            key: key.into(),
        }
    }

    /// A path from the file, made relative to the scene's folder.
    fn path(&self, p: &Path) -> PathBuf {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.base.join(p)
        }
    }
}

/// Parses an optional name with `parse`; a fault points at the name.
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

/// The whole file: every table checked in order, then the scene assembled.
pub(crate) fn convert(ctx: &Ctx, raw: SceneFile) -> Result<Scene, SceneError> {
    let (width, height) = convert_size(ctx, &raw.size)?;
    let camera = convert_camera(ctx, &raw.camera)?;
    let environment = convert_environment(ctx, &raw.environment)?;
    let background = convert_background(&raw.background);
    let settings = convert_settings(ctx, &raw.pipeline)?;
    check_counts(ctx, &raw)?;
    let sites = Sites {
        size: raw
            .size
            .as_ref()
            .map_or_else(|| Site::file(ctx.file, "size"), |s| ctx.site(s.span(), "size")),
        environment: environment_site(ctx, &raw.environment),
    };
    let lights = raw
        .lights
        .iter()
        .enumerate()
        .map(|(i, l)| convert_light(ctx, i, l))
        .collect::<Result<Vec<_>, _>>()?;
    let objects = convert_objects(ctx, raw.objects)?;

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
        sites,
    })
}

/// At most [`MAX_OBJECTS`] objects and [`MAX_LIGHTS`] lights; the error points at the first past
/// the limit.
fn check_counts(ctx: &Ctx, raw: &SceneFile) -> Result<(), SceneError> {
    if let Some(o) = raw.objects.get(MAX_OBJECTS) {
        let message = format!("{} objects; a scene has at most {MAX_OBJECTS}", raw.objects.len());
        return ctx.err(o.mesh.span(), "objects", message);
    }
    if let Some(l) = raw.lights.get(MAX_LIGHTS) {
        let message = format!("{} lights; a scene has at most {MAX_LIGHTS}", raw.lights.len());
        return ctx.err(l.kind.span(), "lights", message);
    }
    Ok(())
}

/// The key that gives the environment's source, where it is in the file.
fn environment_site(ctx: &Ctx, e: &EnvironmentFile) -> Site {
    let spans = [
        ("environment.image", e.image.as_ref().map(Spanned::span)),
        ("environment.dir", e.dir.as_ref().map(Spanned::span)),
        ("environment.faces", e.faces.as_ref().map(Spanned::span)),
        ("environment.size", e.size.as_ref().map(Spanned::span)),
    ];
    match spans.into_iter().find_map(|(key, span)| span.map(|s| (key, s))) {
        Some((key, span)) => ctx.site(span, key),
        None => Site::file(ctx.file, "environment"),
    }
}

/// `size`: the framebuffer, 512×512 by default, within the framebuffer limit.
fn convert_size(ctx: &Ctx, size: &Option<Spanned<[u32; 2]>>) -> Result<(u32, u32), SceneError> {
    match size {
        None => Ok((512, 512)),
        Some(s) => {
            let [w, h] = *s.get_ref();
            check_size(w, h).or_else(|m| ctx.err(s.span(), "size", m))?;
            Ok((w, h))
        }
    }
}

/// `[camera]`: `lookAt` and `perspective`, checked; a fault points at the first projection value
/// given (the vectors carry no spans).
fn convert_camera(ctx: &Ctx, c: &CameraFile) -> Result<Camera, SceneError> {
    let d = Camera::default();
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
    Ok(camera)
}

/// `[environment]`: a folder, six face files, one image (a cross or a panorama), or the
/// procedural cube map.
fn convert_environment(ctx: &Ctx, e: &EnvironmentFile) -> Result<EnvironmentSource, SceneError> {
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
    Ok(match (&e.dir, &e.faces, &e.image) {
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
        (None, None, None) => EnvironmentSource::Procedural {
            size: procedural_size(ctx, &e.size)?,
        },
    })
}

/// `[environment] image = ...` with its `layout` and `size`.
fn environment_image(
    ctx: &Ctx,
    image: &Spanned<PathBuf>,
    e: &EnvironmentFile,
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

/// `environment.size`: the procedural cube map's face size, within its range.
fn procedural_size(ctx: &Ctx, size: &Option<Spanned<u32>>) -> Result<u32, SceneError> {
    match size {
        None => Ok(prism::texture::environment::DEFAULT_SIZE),
        Some(s) => {
            let (lo, hi) = prism::texture::environment::SIZE_RANGE;
            if !(lo..=hi).contains(s.get_ref()) {
                return ctx.err(
                    s.span(),
                    "environment.size",
                    format!("{} is outside {lo}..={hi}", s.get_ref()),
                );
            }
            Ok(*s.get_ref())
        }
    }
}

/// `[background]`: the clear colour (opaque black by default) and whether the sky is drawn.
fn convert_background(b: &BackgroundFile) -> Background {
    Background {
        clear: b.clear.map_or(Vec4::new(0.0, 0.0, 0.0, 1.0), Vec4::from),
        sky: b.sky.unwrap_or(false),
    }
}

/// `[pipeline]`: the fixed-function settings, each name parsed, [`Settings::default`] for the rest.
fn convert_settings(ctx: &Ctx, p: &PipelineFile) -> Result<Settings, SceneError> {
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
    if let Some(m) = spanned_parse(ctx, &p.filter_model, "pipeline.filter_model", parse_filter_model)? {
        settings.filter_model = m;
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
    if let Some(a) = spanned_parse(
        ctx,
        &p.blend_arithmetic,
        "pipeline.blend_arithmetic",
        parse_blend_arithmetic,
    )? {
        settings.blend_arithmetic = a;
    }
    settings.seamless = p.seamless.unwrap_or(settings.seamless);
    settings.depth_test = p.depth_test.unwrap_or(settings.depth_test);
    if let Some(t) = &p.threads {
        let threads = *t.get_ref();
        if threads > MAX_THREADS {
            let message = format!("{threads} threads; at most {MAX_THREADS}");
            return ctx.err(t.span(), "pipeline.threads", message);
        }
        settings.threads = Some(threads).filter(|&t| t > 0);
    }
    Ok(settings)
}

/// `[[lights]]` entry `i`: its kind with the placement that kind needs, and its intensities.
fn convert_light(ctx: &Ctx, i: usize, l: &LightFile) -> Result<LightSpec, SceneError> {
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

/// `[[objects]]`: every entry in file order; a scene needs at least one.
fn convert_objects(ctx: &Ctx, objects: Vec<ObjectFile>) -> Result<Vec<Object>, SceneError> {
    let objects = objects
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
    Ok(objects)
}

/// `[[objects]]` entry `i`: mesh, model matrix, shader, optics, opacity and culling.
fn convert_object(ctx: &Ctx, i: usize, o: ObjectFile) -> Result<Object, SceneError> {
    let key = |k: &str| format!("objects[{i}].{k}");
    let site = ctx.site(o.mesh.span(), key("mesh"));
    let mesh = convert_mesh(ctx, i, o.mesh)?;
    let model = model_matrix(&o.transform);
    let shader = spanned_parse(ctx, &o.shader, &key("shader"), ShaderName::parse)?.unwrap_or(ShaderName::Fresnel);
    let index = object_index(ctx, i, &o.material, &o.index)?;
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
    Ok(Object {
        name: o.name.unwrap_or_else(|| format!("object {i}")),
        mesh,
        site,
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
            phong: phong_material(o.phong.unwrap_or_default(), index),
        },
        opacity,
        cull,
    })
}

/// The most triangles a procedural mesh may have: [`MAX_MESH_TRIANGLES`], 2^22 (about 4.2
/// million; the largest icosphere has 327,680). Counted in `u128` (no overflow for any `u32`
/// sizes) before anything is allocated, so that absurd sizes are an error rather than a run
/// without end.
pub const MAX_PRIMITIVE_TRIANGLES: u64 = MAX_MESH_TRIANGLES;

/// `objects[i].mesh`: a file or a primitive with its defaults; the span covers the whole table.
fn convert_mesh(ctx: &Ctx, i: usize, mesh: Spanned<MeshFile>) -> Result<MeshSource, SceneError> {
    let span = mesh.span();
    let source = primitive(ctx, i, span.clone(), mesh.into_inner())?;
    // The triangle count the mesh builders will make, counted before any is built.
    let (triangles, keys) = match &source {
        MeshSource::UvSphere { stacks, slices, .. } => (
            Mesh::uv_sphere_size(*stacks, *slices).triangles,
            "2·slices·(stacks - 1)",
        ),
        MeshSource::Torus { rings, sides, .. } => (Mesh::torus_size(*rings, *sides).triangles, "2·rings·sides"),
        MeshSource::Plane { divisions, .. } => (Mesh::plane_size(*divisions).triangles, "2·divisions²"),
        _ => (0, ""),
    };
    if triangles > u128::from(MAX_PRIMITIVE_TRIANGLES) {
        return ctx.err(
            span,
            format!("objects[{i}].mesh"),
            format!("{keys} = {triangles} triangles; a procedural mesh has at most {MAX_PRIMITIVE_TRIANGLES}"),
        );
    }
    Ok(source)
}

/// A primitive's table with its defaults (and the icosphere's level checked).
fn primitive(ctx: &Ctx, i: usize, span: Range<usize>, mesh: MeshFile) -> Result<MeshSource, SceneError> {
    Ok(match mesh {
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
                    span,
                    format!("objects[{i}].mesh.level"),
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
    })
}

/// `objects[i].transform`: the model matrix `T·R·S`, rotating about x, then y, then z.
fn model_matrix(t: &TransformFile) -> Mat4 {
    let scale = match t.scale {
        None => Vec3::ONE,
        Some(Scale::Uniform(s)) => Vec3::splat(s),
        Some(Scale::Axes(a)) => Vec3::from(a),
    };
    let r = t
        .rotate
        .map_or(Vec3::ZERO, |r| Vec3::from(r) * (std::f32::consts::PI / 180.0));
    // Rotate about x, then y, then z: R = Rz·Ry·Rx.
    let rotation = Quat::from_euler(EulerRot::ZYX, r.z, r.y, r.x);
    Mat4::from_scale_rotation_translation(scale, rotation, t.translate.map_or(Vec3::ZERO, Vec3::from))
}

/// `objects[i].material` or `objects[i].index`: the object's index of refraction, when given.
fn object_index(
    ctx: &Ctx,
    i: usize,
    material: &Option<Spanned<String>>,
    index: &Option<Spanned<f32>>,
) -> Result<Option<f32>, SceneError> {
    let key = |k: &str| format!("objects[{i}].{k}");
    match (material, index) {
        (Some(_), Some(n)) => ctx.err(n.span(), key("index"), "give either `material` or `index`, not both"),
        (Some(m), None) => Ok(Some(material_index(ctx, m, key("material"))?)),
        (None, Some(n)) => {
            let v = *n.get_ref();
            if !(v.is_finite() && v > 0.0) {
                return ctx.err(
                    n.span(),
                    key("index"),
                    format!("{v} is not a positive index of refraction"),
                );
            }
            Ok(Some(v))
        }
        (None, None) => Ok(None),
    }
}

/// A material of the index table, by name: its index of refraction.
fn material_index(ctx: &Ctx, s: &Spanned<String>, key: String) -> Result<f32, SceneError> {
    Material::by_name(s.get_ref())
        .map(|m| m.index)
        .or_else(|e| ctx.err(s.span(), key, e.to_string()))
}

/// `objects[i].phong`: the local light model's coefficients over [`PhongMaterial::default`],
/// with the object's index of refraction.
fn phong_material(pf: PhongFile, index: Option<f32>) -> PhongMaterial {
    let pd = PhongMaterial::default();
    let v3 = |v: Option<[f32; 3]>, d: Vec3| v.map_or(d, Vec3::from);
    PhongMaterial {
        emission: v3(pf.emission, pd.emission),
        ambient: v3(pf.ambient, pd.ambient),
        diffuse: v3(pf.diffuse, pd.diffuse),
        specular: v3(pf.specular, pd.specular),
        shininess: pf.shininess.unwrap_or(pd.shininess),
        transmission: v3(pf.transmission, pd.transmission),
        transmission_exponent: pf.transmission_exponent.unwrap_or(pd.transmission_exponent),
        index: index.unwrap_or(pd.index),
    }
}
