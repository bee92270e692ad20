//! `prism render`: a scene to PNG, and with `--float` to 32-bit float EXR rendered into a float
//! framebuffer; with `--view NAME` a debug view instead (`view.rs`); with `--turntable N`, N
//! frames orbiting the camera around its target, numbered `OUT_000.png`, `OUT_001.png`, …, and
//! the whole turn as one animated PNG, `OUT.apng` (docs/cli.md). Every file is written atomically: a failed write leaves no partial file.
//!
//! The animation is APNG rather than GIF: the `png` crate that encodes it is already in the build
//! (it is `image`'s PNG codec), where GIF would add the `gif` and `color_quant` crates and cut
//! every frame to 256 colours, banding the refraction's gradients. APNG keeps the frames' full
//! 8-bit RGBA, and a viewer without APNG support shows the first frame.

use std::fs::File;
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
    if let Some(view) = a.view {
        return crate::view::write_view(&prepared, view, &a.output);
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

/// The animation's frame rate: frames per second.
const FRAMES_PER_SECOND: u16 = 25;

/// `n` frames, the camera orbited by a turn over `n` each, with a progress bar: each to its own
/// PNG and, as it is rendered, to the animation `OUT.apng`; then the file names on stderr.
fn render_turntable(
    a: &RenderArgs,
    n: u32,
    pipeline: &Pipeline,
    prepared: &mut PreparedScene,
    options: &RenderOptions,
) -> CliResult<()> {
    let bar = progress_bar(n)?;
    let camera = prepared.scene.camera;
    let animation = a.output.with_extension("apng");
    let (width, height) = (prepared.width, prepared.height);
    write_atomically(&animation, |tmp| -> CliResult<()> {
        let mut apng = animation_writer(tmp, width, height, n)?;
        let mut last = None;
        for i in 0..n {
            prepared.set_camera(camera.orbited(std::f32::consts::TAU * i as f32 / n as f32))?;
            let r = render::render_reusing(pipeline, prepared, options, last.take())?;
            write_png(&r, &frame_path(&a.output, i, n))?;
            if let Some(exr) = &a.float {
                write_exr(&r, &frame_path(exr, i, n))?;
            }
            apng.write_image_data(&r.framebuffer.to_rgba8())?;
            last = Some(r.framebuffer);
            bar.inc(1);
        }
        apng.finish()?;
        Ok(())
    })
    .map_err(|e| format!("cannot write {}: {e}", animation.display()))?;
    bar.finish();
    eprintln!(
        "prism: wrote {} .. {} and {} ({n} frames, {FRAMES_PER_SECOND} per second)",
        frame_path(&a.output, 0, n).display(),
        frame_path(&a.output, n - 1, n).display(),
        animation.display()
    );
    Ok(())
}

/// An APNG encoder writing `frames` RGBA frames of `width`×`height` to `path`, looping forever.
/// Unbuffered: the encoder writes whole chunks, and every write error reaches the caller.
fn animation_writer(path: &Path, width: u32, height: u32, frames: u32) -> CliResult<png::Writer<File>> {
    let mut encoder = png::Encoder::new(File::create(path)?, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_animated(frames, 0)?;
    encoder.set_frame_delay(1, FRAMES_PER_SECOND)?;
    Ok(encoder.write_header()?)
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
