//! `prism render`: a scene to PNG, and with `--float` to 32-bit float EXR rendered into a float
//! framebuffer; with `--turntable N`, N frames orbiting the camera around its target, numbered
//! `OUT_000.png`, `OUT_001.png`, … (docs/cli.md). Every file is written atomically: a failed
//! write leaves no partial file.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use prism::framebuffer::ColorFormat;
use prism::output::write_atomically;
use prism::pipeline::Pipeline;
use prism_scene::render::{self, PreparedScene, RenderOptions, Rendered};

use crate::CliResult;
use crate::args::RenderArgs;
use crate::scene_input::load_prepared;

/// `prism render`: one frame, or a turntable.
pub fn render_command(a: RenderArgs) -> CliResult<()> {
    let mut prepared = load_prepared(a.scene.as_deref(), &a.overrides)?;
    let options = RenderOptions {
        format: if a.float.is_some() {
            ColorFormat::Rgba32Float
        } else {
            ColorFormat::Rgba8Unorm
        },
        ..RenderOptions::default()
    };
    if let Some(n) = a.turntable {
        crate::args::check_frames("--turntable", n, prepared.width, prepared.height)?;
    }
    let pipeline = render::pipeline(prepared.scene.settings.threads)?;
    match a.turntable {
        None => render_one(&a, &pipeline, &prepared, &options),
        Some(n) => render_turntable(&a, n, &pipeline, &mut prepared, &options),
    }
}

/// One frame to `OUT.png` (and `--float`'s EXR), then its size and time on stderr.
fn render_one(a: &RenderArgs, pipeline: &Pipeline, prepared: &PreparedScene, options: &RenderOptions) -> CliResult<()> {
    let r = render::render_with(pipeline, prepared, options)?;
    write_png(&r, &a.output)?;
    if let Some(exr) = &a.float {
        write_exr(&r, exr)?;
    }
    eprintln!(
        "prism: wrote {} ({}x{}, {:.1} ms)",
        a.output.display(),
        prepared.width,
        prepared.height,
        crate::ms(r.elapsed)
    );
    Ok(())
}

/// `n` frames, the camera orbited by a turn over `n` each, with a progress bar; then the first
/// and last file names on stderr.
fn render_turntable(
    a: &RenderArgs,
    n: u32,
    pipeline: &Pipeline,
    prepared: &mut PreparedScene,
    options: &RenderOptions,
) -> CliResult<()> {
    let bar = progress_bar(n)?;
    let camera = prepared.scene.camera;
    for i in 0..n {
        prepared.set_camera(camera.orbited(std::f32::consts::TAU * i as f32 / n as f32))?;
        let r = render::render_with(pipeline, prepared, options)?;
        write_png(&r, &frame_path(&a.output, i, n))?;
        if let Some(exr) = &a.float {
            write_exr(&r, &frame_path(exr, i, n))?;
        }
        bar.inc(1);
    }
    bar.finish();
    eprintln!(
        "prism: wrote {} .. {}",
        frame_path(&a.output, 0, n).display(),
        frame_path(&a.output, n - 1, n).display()
    );
    Ok(())
}

/// The turntable's progress bar: `turntable [====>   ] 3/36 frames, 2s left`.
fn progress_bar(n: u32) -> CliResult<ProgressBar> {
    let bar = ProgressBar::new(n as u64);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} frames, {eta} left")
            .map_err(|e| e.to_string())?
            .progress_chars("=> "),
    );
    bar.set_message("turntable");
    Ok(bar)
}

/// The name of turntable frame `i` of `n`: `OUT_007.png`.
fn frame_path(out: &Path, i: u32, n: u32) -> PathBuf {
    let digits = (n.saturating_sub(1)).to_string().len().max(3);
    let stem = out
        .file_stem()
        .map_or("frame".into(), |s| s.to_string_lossy().into_owned());
    let ext = out
        .extension()
        .map_or("png".into(), |e| e.to_string_lossy().into_owned());
    out.with_file_name(format!("{stem}_{i:0digits$}.{ext}"))
}

/// The frame's colour as 8-bit PNG.
fn write_png(r: &Rendered, path: &Path) -> CliResult<()> {
    r.framebuffer
        .write_png(path)
        .map_err(|e| format!("cannot write {}: {e}", path.display()).into())
}

/// The frame's colour as 32-bit float EXR.
fn write_exr(r: &Rendered, path: &Path) -> CliResult<()> {
    let fb = &r.framebuffer;
    let image =
        image::Rgba32FImage::from_raw(fb.width(), fb.height(), fb.to_rgba32f()).ok_or("framebuffer size mismatch")?;
    write_atomically(path, |tmp| image.save_with_format(tmp, image::ImageFormat::OpenExr))
        .map_err(|e: image::ImageError| format!("cannot write {}: {e}", path.display()).into())
}
