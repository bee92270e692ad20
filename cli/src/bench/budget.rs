//! `prism bench SCENE --budget`: the error budget against the truth. The scene as it is (one
//! sample a pixel, its own meshes and shading, 8-bit output) is compared with the truth (8×8
//! samples a pixel); then each source of error is taken away alone, and the share of the mean
//! squared error that goes with it is reported:
//!
//! | source | taken away by |
//! |---|---|
//! | tessellation | every mesh at the sweep's finest (512×256 segments, icosphere level 7) |
//! | shading rate | every object shaded per fragment |
//! | coverage and aliasing | 4×4 samples a pixel, box-filtered (the truth's own is 8×8) |
//! | texture filtering | mipmapped lookups: each pixel's footprint on the environment prefiltered |
//! | 8-bit output | a float framebuffer compared with the truth's float image |
//!
//! The shares need not add up to the whole: the sources interact (a finer mesh shows more of the
//! silhouette's aliasing; supersampling takes much of the texture's aliasing away too). The
//! last row takes every source away at once, the texture's footprint by the 4×4 supersampling
//! (mipmapped lookups on top of it would blur it twice); what remains is the error of the CPU's
//! arithmetic and the truth's own sampling.

use prism::framebuffer::ColorFormat;
use prism::pipeline::Pipeline;
use prism_scene::Scene;
use prism_scene::render::{self, RenderOptions};
use prism_truth::{TruthImage, TruthScene};

use super::sweep::{FINEST, box_average, box_filter, tessellated};
use crate::CliResult;

/// One row of the budget.
pub struct Line {
    /// The source, or "none" for the scene as it is, "all" for every source taken away.
    pub source: &'static str,
    /// PSNR against the truth with that source taken away.
    pub psnr: f64,
    /// The share of the scene's mean squared error that goes with it.
    pub share: f64,
}

/// Which sources a render takes away.
#[derive(Clone, Copy, Default)]
struct Without {
    tessellation: bool,
    shading: bool,
    aliasing: bool,
    filtering: bool,
    quantization: bool,
}

/// The budget of `scene` on `pipeline`: the scene as it is, each source taken away, all of them.
pub fn budget(scene: &Scene, pipeline: &Pipeline) -> CliResult<Vec<Line>> {
    let truth = TruthScene::new(scene)?.render(8)?;
    let truth8 = TruthImage::from_rgba8(truth.width, truth.height, &truth.to_rgba8());
    let mse = |w: Without| -> CliResult<f64> {
        let image = frame(scene, pipeline, w)?;
        let reference = if w.quantization { &truth } else { &truth8 };
        let d = reference.difference(&image, |_| true);
        Ok(10f64.powf(-d.psnr_db / 10.0))
    };
    let base = mse(Without::default())?;
    let rows = [
        ("none", Without::default()),
        (
            "tessellation",
            Without {
                tessellation: true,
                ..Default::default()
            },
        ),
        (
            "shading rate",
            Without {
                shading: true,
                ..Default::default()
            },
        ),
        (
            "coverage and aliasing",
            Without {
                aliasing: true,
                ..Default::default()
            },
        ),
        (
            "texture filtering",
            Without {
                filtering: true,
                ..Default::default()
            },
        ),
        (
            "8-bit output",
            Without {
                quantization: true,
                ..Default::default()
            },
        ),
        (
            "all",
            Without {
                tessellation: true,
                shading: true,
                aliasing: true,
                // 4×4 supersampling integrates each pixel's footprint on the texture as well;
                // mipmapped lookups on top of it would blur it twice.
                filtering: false,
                quantization: true,
            },
        ),
    ];
    rows.into_iter()
        .map(|(source, w)| {
            let e = if source == "none" { base } else { mse(w)? };
            Ok(Line {
                source,
                psnr: -10.0 * e.log10(),
                share: (base - e) / base,
            })
        })
        .collect()
}

/// The scene's frame with the sources `w` takes away, as a float image at the scene's size.
fn frame(scene: &Scene, pipeline: &Pipeline, w: Without) -> CliResult<TruthImage> {
    let mut s = if w.tessellation {
        tessellated(scene, FINEST)
    } else {
        scene.clone()
    };
    if w.shading {
        s.objects.iter_mut().for_each(|o| o.per_fragment = true);
    }
    s.settings.mipmaps |= w.filtering;
    let k = if w.aliasing { 4 } else { 1 };
    (s.width, s.height) = (scene.width * k, scene.height * k);
    let format = if w.quantization {
        ColorFormat::Rgba32Float
    } else {
        ColorFormat::Rgba8Unorm
    };
    let options = RenderOptions {
        format,
        ..Default::default()
    };
    let fb = render::render_with(pipeline, &render::prepare(&s)?, &options)?.framebuffer;
    // Box-filtered by k, and for 8-bit output stored as 8 bits again, as a resolve does.
    let (w, h) = (s.width, s.height);
    Ok(match format {
        ColorFormat::Rgba8Unorm => {
            let resolved = box_filter(fb.to_rgba8(), w, h, k);
            TruthImage::from_rgba8(resolved.width, resolved.height, &resolved.data)
        }
        ColorFormat::Rgba32Float => {
            let samples: Vec<f64> = fb.to_rgba32f().into_iter().map(f64::from).collect();
            let mut image = TruthImage::new(scene.width, scene.height);
            let averaged = box_average(&samples, w, h, k);
            for (px, v) in image.pixels.iter_mut().zip(averaged.chunks_exact(4)) {
                *px = glam::DVec4::from_slice(v);
            }
            image
        }
    })
}

/// The budget as a table.
pub fn table(lines: &[Line]) -> String {
    let mut out = String::from("source taken away          PSNR dB   share of the squared error\n");
    for l in lines {
        out += &format!("{:<26} {:7.2}   {:6.1} %\n", l.source, l.psnr, 100.0 * l.share);
    }
    out
}
