//! From the file as written ([`crate::file`]) to the checked model ([`crate::model`]).
//!
//! One function per table, called in the order the file's tables are checked: size, camera,
//! environment, background, pipeline, lights, objects. Each fills in the defaults and checks
//! the values the model needs; the first fault is returned as a [`SceneError`] that points at
//! the line holding the value (the [`Ctx`] turns toml's byte spans into lines and columns).

mod objects;

use std::ops::Range;
use std::path::{Path, PathBuf};

use glam::{Vec3, Vec4};
use prism_scene_file::Spanned;

use prism::texture::layout::MAX_RESAMPLED_SIZE;
use prism::texture::{Filter, Layout};

use crate::limits::{MAX_LIGHTS, MAX_OBJECTS, MAX_THREADS};
use crate::{
    Background, BlendMode, Camera, EnvironmentSource, LightKind, LightSpec, Origin, Scene, SceneError, Settings, Site,
    Sites, check_size, default_tolerance, line_column, parse_blend_arithmetic, parse_cull, parse_fill_rule,
    parse_filter_model, parse_interpolation,
};
use objects::convert_objects;
use prism_scene_file::{BackgroundFile, CameraFile, EnvironmentFile, LightFile, PipelineFile, SceneFile};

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
    if let Some(m) = spanned_parse(ctx, &p.interpolation, "pipeline.interpolation", parse_interpolation)? {
        settings.interpolation = m;
    }
    if let Some(n) = &p.samples {
        let samples = *n.get_ref();
        if prism::multisample::positions(samples).is_none() {
            let message = format!("{samples} samples per pixel; prism draws 1, 4 or 8");
            return ctx.err(n.span(), "pipeline.samples", message);
        }
        settings.samples = samples;
    }
    settings.centroid = p.centroid.unwrap_or(settings.centroid);
    settings.mipmaps = p.mipmaps.as_ref().map_or(settings.mipmaps, |m| *m.get_ref());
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
