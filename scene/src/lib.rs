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
//! The full format is in `docs/scenes.md`. Every error names the file, the line and
//! column, and the key; unknown keys are errors.
//!
//! ## Files
//! - the `prism-scene-file` crate (`scene-file/`): the file as written, deserialized by serde
//!   (unknown keys refused).
//! - `convert.rs`: the file checked, with its defaults filled in, into the model.
//! - `model.rs`: the checked scene ([`Scene`], [`Camera`], [`Object`], [`LightSpec`], …).
//! - `error.rs`: [`SceneError`] and its [`Origin`] (file, line, column).
//! - `limits.rs`: what a scene may ask for, and the memory estimate checked before loading.
//! - `render/`: the CPU render of a scene ([`render::prepare`], then [`render::render_prepared`]).
//! - `trace/`: one pixel followed through the frame, fragment by fragment ([`trace::trace_pixel`]).
//! - `views.rs`: debug views, each a fragment closure over the same pipeline ([`views::render_view`]).

mod convert;
mod error;
pub mod limits;
mod model;
pub mod render;
pub mod trace;
pub mod views;

use std::path::Path;

pub use error::{Origin, SceneError, line_column};
pub use model::{
    Background, BlendMode, Camera, EnvironmentSource, LightKind, LightSpec, MeshSource, Object, Optics, Scene,
    Settings, ShaderName, Site, Sites, check_size, default_tolerance, parse_blend_arithmetic, parse_cull,
    parse_fill_rule, parse_filter_model, parse_interpolation,
};

use convert::{Ctx, convert};
use prism_scene_file::SceneFile;

/// The default scene, compiled into the binary: `prism render` with no scene draws it.
pub const DEFAULT_SCENE: &str = include_str!("../../assets/scenes/chromatic.toml");
/// The name [`DEFAULT_SCENE`] reports as its file.
pub const DEFAULT_SCENE_NAME: &str = "chromatic.toml (built in)";

impl Scene {
    /// Reads and checks a scene file; relative paths in it are relative to its folder.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        let fault = |message: String| SceneError {
            origin: Origin {
                file: file.clone(),
                line: 0,
                column: 0,
            },
            key: None,
            message,
        };
        let text = limits::read_scene_file(path).map_err(fault)?;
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
        limits::check_scene_bytes(text.len() as u64).map_err(|message| SceneError {
            origin: Origin {
                file: file.to_string(),
                line: 0,
                column: 0,
            },
            key: None,
            message,
        })?;
        let raw: SceneFile = prism_scene_file::parse(text).map_err(|e| {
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use prism::texture::Layout;
    use prism_oracle::{Check, Tolerance};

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
    fn filter_model_is_read_and_checked() {
        let s = parse(&format!("[pipeline]\nfilter_model = \"fixed8\"\n{MINIMAL}")).unwrap();
        assert_eq!(s.settings.filter_model, prism::texture::FilterModel::Fixed8);
        assert_eq!(
            parse(MINIMAL).unwrap().settings.filter_model,
            prism::texture::FilterModel::Exact
        );
        let e = parse(&format!("[pipeline]\nfilter_model = \"float\"\n{MINIMAL}")).unwrap_err();
        assert_eq!((e.origin.line, e.key.as_deref()), (2, Some("pipeline.filter_model")));
        assert!(e.to_string().contains("known: exact, mesa-float, fixed8"), "{e}");
    }

    #[test]
    fn interpolation_is_read_checked_and_reaches_every_draw() {
        use prism::state::Interpolation;
        let s = parse(&format!("[pipeline]\ninterpolation = \"llvmpipe\"\n{MINIMAL}")).unwrap();
        let llvmpipe = Interpolation::Llvmpipe {
            first_vertex_convention: true,
        };
        assert_eq!(s.settings.interpolation, llvmpipe);
        assert_eq!(parse(MINIMAL).unwrap().settings.interpolation, Interpolation::Exact);
        let p = crate::render::prepare(&s).unwrap();
        assert!(p.objects.iter().all(|o| o.state.interpolation == llvmpipe));
        assert!(p.sky.iter().all(|sky| sky.state.interpolation == llvmpipe));
        let e = parse(&format!("[pipeline]\ninterpolation = \"gallium\"\n{MINIMAL}")).unwrap_err();
        assert_eq!((e.origin.line, e.key.as_deref()), (2, Some("pipeline.interpolation")));
        assert!(
            e.to_string().contains("known: exact, llvmpipe, llvmpipe-last-vertex"),
            "{e}"
        );
    }

    #[test]
    fn samples_are_read_and_checked() {
        let s = parse(&format!("[pipeline]\nsamples = 8\n{MINIMAL}")).unwrap();
        assert_eq!((s.settings.samples, parse(MINIMAL).unwrap().settings.samples), (8, 1));
        for bad in ["2", "16", "0"] {
            let e = parse(&format!("[pipeline]\nsamples = {bad}\n{MINIMAL}")).unwrap_err();
            assert_eq!((e.origin.line, e.key.as_deref()), (2, Some("pipeline.samples")));
            assert!(e.to_string().contains("prism draws 1, 4 or 8"), "{e}");
        }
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
    fn absurd_procedural_meshes_are_refused_before_anything_is_built() {
        let mesh = |m: &str| parse(&format!("\n[[objects]]\nmesh = {{ {m} }}\n"));
        for m in [
            "kind = \"uv-sphere\", radius = 1.0, stacks = 100000, slices = 100000",
            "kind = \"torus\", rings = 100000, sides = 100000",
            "kind = \"plane\", divisions = 1000000",
            "kind = \"plane\", divisions = 1449",
            "kind = \"uv-sphere\", stacks = 4294967295, slices = 4294967295",
        ] {
            let e = mesh(m).unwrap_err();
            assert_eq!(e.key.as_deref(), Some("objects[0].mesh"), "{m}: {e}");
            assert!(e.message.contains("at most 4194304"), "{m}: {e}");
            let text = e.to_string();
            assert!(text.starts_with("t.toml:3:"), "{m}: {text}");
        }
        // At the limit, and the largest icosphere, are accepted.
        for m in [
            "kind = \"plane\", divisions = 1448",
            "kind = \"uv-sphere\", stacks = 1024, slices = 2048",
            "kind = \"icosphere\", level = 7",
        ] {
            assert!(mesh(m).is_ok(), "{m}");
        }
    }

    #[test]
    fn orbit_keeps_distance() {
        let c = Camera::default().orbited(1.0);
        assert!(((c.eye - c.target).length() - 4.0).abs() < 1e-5);
    }
}
