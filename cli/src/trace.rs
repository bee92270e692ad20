//! `prism trace`: what happened at one pixel. The scene is drawn once with every draw traced
//! there (prism-scene's tracer, the CPU reference path, no GPU), and each fragment that reached
//! the pixel is printed in draw order, those that failed the depth test included: the draw and
//! triangle, barycentrics, varyings, depths, cube-map lookups, the shader's colour and the
//! stored one. Text by default; `--json` writes the document docs/cli.md describes.

use std::fmt::Write as _;

use serde::Serialize;

use prism::framebuffer::pack_unorm8;
use prism::texture::Filter;
use prism_scene::render::RenderOptions;
use prism_scene::trace::{TracedFragment, trace_pixel};

use crate::CliResult;
use crate::args::TraceArgs;
use crate::scene_input::load_prepared;

/// The trace of one pixel, as `--json` writes it.
#[derive(Debug, Serialize)]
struct PixelTrace {
    /// The scene's name.
    scene: String,
    /// The scene's file (or the built-in one's name).
    file: String,
    /// The image's width and height.
    size: [u32; 2],
    /// The pixel in image coordinates (top row first, as in the PNG).
    image_pixel: [u32; 2],
    /// The pixel in GL window coordinates (origin lower left).
    window_pixel: [u32; 2],
    /// The pixel's final colour as the PNG holds it.
    stored: [u8; 4],
    /// How the cube map is sampled.
    sampler: SamplerModes,
    /// The arithmetic of interpolation (`exact`, `llvmpipe`, ...).
    interpolation: &'static str,
    /// Every fragment that reached the pixel, in draw order.
    fragments: Vec<TracedFragment>,
}

/// The cube-map sampler's modes, as the trace reports them.
#[derive(Debug, Serialize)]
struct SamplerModes {
    /// `linear` or `nearest`.
    filter: &'static str,
    /// `TEXTURE_CUBE_MAP_SEAMLESS`.
    seamless: bool,
    /// The texture arithmetic: `exact`, `mesa-float` or `fixed8`.
    model: &'static str,
    /// Mipmapped lookups (`LINEAR_MIPMAP_LINEAR`, each quad's level of detail).
    mipmaps: bool,
}

/// `prism trace`: the pixel's fragments, as text or JSON.
pub fn trace_command(a: TraceArgs) -> CliResult<()> {
    let (scene, x, y) = a.scene_and_pixel()?;
    let prepared = load_prepared(scene.as_deref(), &a.overrides)?;
    let (w, h) = (prepared.width, prepared.height);
    let system = if a.gl { "GL window" } else { "image" };
    if !(0..i64::from(w)).contains(&x) || !(0..i64::from(h)).contains(&y) {
        return Err(format!("pixel ({x}, {y}) ({system} coordinates) is outside the {w}x{h} image").into());
    }
    let (x, y) = (x as u32, y as u32);
    // Image rows run top down; GL's window origin is the lower left.
    let (image, window) = if a.gl {
        ([x, h - 1 - y], [x, y])
    } else {
        ([x, y], [x, h - 1 - y])
    };
    let (fb, fragments) = trace_pixel(&prepared, &RenderOptions::default(), (window[0], window[1]))?;
    let trace = PixelTrace {
        scene: prepared.scene.name.clone(),
        file: prepared.scene.file.clone(),
        size: [w, h],
        image_pixel: image,
        window_pixel: window,
        stored: pack_unorm8(fb.color_at(window[0], window[1])),
        sampler: SamplerModes {
            filter: match prepared.filter {
                Filter::Linear => "linear",
                Filter::Nearest => "nearest",
            },
            seamless: prepared.seamless,
            model: prepared.filter_model.name(),
            mipmaps: prepared.mip_levels.is_some(),
        },
        interpolation: prepared.scene.settings.interpolation.name(),
        fragments,
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&trace)?);
    } else {
        print!("{}", text(&trace));
    }
    if let Some(path) = &a.html {
        let title = format!("prism trace: {} at ({}, {})", trace.scene, image[0], image[1]);
        crate::html::write_trace_page(path, &title, &fb.to_image(), (image[0], image[1]), &text(&trace))?;
        eprintln!("prism: wrote {}", path.display());
    }
    Ok(())
}

/// The trace as text: a header, then one block per fragment.
fn text(t: &PixelTrace) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "scene       {} ({}), {}x{}", t.scene, t.file, t.size[0], t.size[1]);
    let _ = writeln!(
        o,
        "pixel       image ({}, {}) (top row first) = GL window ({}, {}) (origin lower left)",
        t.image_pixel[0], t.image_pixel[1], t.window_pixel[0], t.window_pixel[1]
    );
    let _ = writeln!(o, "stored      {:?} (the PNG's pixel)", t.stored);
    let s = &t.sampler;
    let seams = if s.seamless { "seamless" } else { "clamped to each face" };
    let mip = if s.mipmaps {
        ", mipmapped (each quad's level of detail)"
    } else {
        ""
    };
    let _ = writeln!(o, "sampler     {}, {seams}, filter model {}{mip}", s.filter, s.model);
    let _ = writeln!(o, "interpolation {}", t.interpolation);
    let n = t.fragments.len();
    let _ = writeln!(o, "fragments   {n}, in draw order");
    if n == 0 {
        let _ = writeln!(o, "    no fragment here: the pixel holds the clear colour");
    }
    for (i, f) in t.fragments.iter().enumerate() {
        let _ = writeln!(o, "\nfragment {} of {n}", i + 1);
        let _ = writeln!(o, "{f}");
    }
    o
}
