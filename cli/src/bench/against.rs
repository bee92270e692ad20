//! `prism bench --against vulkan|gl`: prism's CPU frame against wgpu's, on the same prepared
//! scene in the same process (docs/performance.md, "prism against wgpu").
//!
//! Each side is timed as a user gets it:
//! - the CPU: `render_reusing` on one [`Pipeline`] made once, each frame into the buffers of
//!   the one before (as wgpu's into its targets): clear and every draw; the image is then in
//!   memory as the framebuffer.
//! - wgpu: the scene prepared once ([`GpuRenderer::prepare`]: pipelines, cube texture, buffers,
//!   bind groups, targets and readback buffer), then per frame the colour pass recorded,
//!   submitted, waited for, and the image read back into memory ([`GpuRenderer::render_prepared`]);
//!   no coverage pass.
//!
//! Both sides draw the scene as the GPU draws it (seamless cube maps, the backend's fill rule).
//! After [`WARM_UP`] frames of each, the frames alternate, the CPU first on even frames and
//! wgpu first on odd ones, so that the machine's drift falls on both sides alike. The last two
//! images are compared, so that a reader sees both sides drew the same thing.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use prism::output::write_atomically;
use prism::pipeline::Pipeline;
use prism_gpu::compare::{frame, gpu_objects, like_the_peer, measured_fill_rule};
use prism_gpu::{Backend, GpuImage, GpuRenderer, PreparedGpuFrame};
use prism_oracle::{Check, Report, Rgba8Image, Tolerance};
use prism_scene::render::{self, PreparedScene, RenderOptions, Rendered};

use super::{median, rgba8};
use crate::args::BenchArgs;
use crate::{CliResult, ms};

/// Frames of each side drawn, and not timed, before the timed ones.
const WARM_UP: u32 = 3;

/// One side's frame times.
#[derive(Clone, Copy, Debug, Serialize)]
struct Side {
    min_ms: f64,
    median_ms: f64,
}

impl Side {
    /// The minimum and median of `frames` (ms, any order, at least one).
    fn of(mut frames: Vec<f64>) -> Side {
        frames.sort_by(f64::total_cmp);
        Side {
            min_ms: frames[0],
            median_ms: median(&frames),
        }
    }
}

/// How far apart the two last images are, in 1/255 steps and FLIP.
#[derive(Clone, Copy, Debug, Serialize)]
struct Difference {
    /// Largest difference per channel, R, G, B, A.
    max: [u8; 4],
    /// Mean difference per channel, R, G, B, A.
    mean: [f64; 4],
    /// FLIP mean error (0..1).
    flip_mean: f32,
    /// Within the scene's colour tolerances (its coverage checks left out: no coverage here).
    within_tolerance: bool,
}

/// The benchmark's result, as `--json` writes it.
#[derive(Debug, Serialize)]
struct AgainstReport {
    scene: String,
    width: u32,
    height: u32,
    /// The CPU pipeline's worker threads.
    threads: usize,
    /// The SIMD level of its lane loops (`PRISM_SIMD`).
    simd: &'static str,
    /// The skips turned off on the CPU side (`--ablate`).
    ablated: Vec<&'static str>,
    /// `vulkan` or `gl`.
    backend: &'static str,
    /// The wgpu adapter: name, driver, backend, device type.
    adapter: String,
    /// Timed frames of each side.
    frames: u32,
    /// Untimed frames of each side before them.
    warm_up: u32,
    cpu: Side,
    wgpu: Side,
    /// wgpu median / CPU median: above 1, prism is faster.
    ratio: f64,
    /// wgpu minimum / CPU minimum.
    ratio_min: f64,
    images: Difference,
}

/// The two sides' frame times, and their last images.
struct Run {
    cpu: Vec<f64>,
    wgpu: Vec<f64>,
    cpu_image: Rgba8Image,
    gpu_image: GpuImage,
}

/// `prism bench --against BACKEND`: times both sides, prints them, writes `--json`.
pub(super) fn against_command(
    a: &BenchArgs,
    prepared: &PreparedScene,
    pipeline: &Pipeline,
    threads: usize,
    backend: Backend,
) -> CliResult<()> {
    let gpu = GpuRenderer::new(backend)?;
    let p = like_the_peer(prepared, measured_fill_rule(backend), gpu.seamless_cube_maps());
    let objects = gpu_objects(&p)?;
    let mut prepared_gpu = gpu.prepare(&frame(&p, &objects))?;
    // The skips turned off on the CPU side only; wgpu draws the scene as it is.
    let (cpu_scene, options) = super::ablated(&p, &a.ablate);
    super::print_ablated(&a.ablate);
    let run = run(pipeline, (&cpu_scene, &options), &gpu, &mut prepared_gpu, a.frames)?;
    let difference = compare(&run, &p.scene.tolerance)?;
    let (cpu, wgpu) = (Side::of(run.cpu), Side::of(run.wgpu));
    let report = AgainstReport {
        scene: p.scene.name.clone(),
        width: p.width,
        height: p.height,
        threads,
        simd: pipeline.simd().name(),
        ablated: a.ablate.iter().map(|a| a.name()).collect(),
        backend: match backend {
            Backend::Vulkan => "vulkan",
            Backend::Gl => "gl",
        },
        adapter: gpu.adapter_info(),
        frames: a.frames,
        warm_up: WARM_UP,
        cpu,
        wgpu,
        ratio: wgpu.median_ms / cpu.median_ms,
        ratio_min: wgpu.min_ms / cpu.min_ms,
        images: difference,
    };
    print_report(&report);
    if let Some(path) = &a.json {
        write_json(&report, path)?;
    }
    Ok(())
}

/// [`WARM_UP`] untimed frames of each side, then `n` timed frames of each, in turn.
fn run(
    pipeline: &Pipeline,
    (p, options): (&PreparedScene, &RenderOptions),
    gpu: &GpuRenderer,
    prepared_gpu: &mut PreparedGpuFrame,
    n: u32,
) -> CliResult<Run> {
    // Each CPU frame into the last one's buffers, as the wgpu side renders into one target.
    let cpu_frame = |last: Option<Rendered>| -> CliResult<(f64, Rendered)> {
        let start = Instant::now();
        let r = render::render_reusing(pipeline, p, options, last.map(|r| r.framebuffer))?;
        Ok((ms(start.elapsed()), r))
    };
    let mut wgpu_frame = || -> CliResult<(f64, GpuImage)> {
        let start = Instant::now();
        let image = gpu.render_prepared(prepared_gpu)?;
        Ok((ms(start.elapsed()), image))
    };
    let (mut cpu, mut wgpu) = (Vec::new(), Vec::new());
    let (mut cpu_image, mut gpu_image) = (None, None);
    for i in 0..WARM_UP + n {
        let ((tc, ic), (tg, ig)) = if i % 2 == 0 {
            let c = cpu_frame(cpu_image.take())?;
            (c, wgpu_frame()?)
        } else {
            let g = wgpu_frame()?;
            (cpu_frame(cpu_image.take())?, g)
        };
        if i >= WARM_UP {
            cpu.push(tc);
            wgpu.push(tg);
        }
        (cpu_image, gpu_image) = (Some(ic), Some(ig));
    }
    Ok(Run {
        cpu,
        wgpu,
        cpu_image: rgba8(&cpu_image.ok_or("no frame")?),
        gpu_image: gpu_image.ok_or("no frame")?,
    })
}

/// The last CPU image against the last wgpu image, under the scene's colour tolerances.
fn compare(run: &Run, tolerance: &Tolerance) -> CliResult<Difference> {
    let gpu = Rgba8Image {
        width: run.gpu_image.width,
        height: run.gpu_image.height,
        data: run.gpu_image.rgba8.clone(),
    };
    let colour_checks = tolerance
        .checks
        .iter()
        .filter(|c| !matches!(c, Check::CoverageMismatches(_)))
        .copied()
        .collect();
    let r: Report = prism_oracle::compare(&run.cpu_image, &gpu, &Tolerance::new(colour_checks))?;
    let c = r.channels.all();
    Ok(Difference {
        max: c.map(|s| s.max),
        mean: c.map(|s| s.mean),
        flip_mean: r.flip.mean,
        within_tolerance: r.passed(),
    })
}

/// Both sides' minimum and median, their ratios, and how far apart the images are.
fn print_report(r: &AgainstReport) {
    println!(
        "scene {} · {}x{} · {} frames of each side, in turn, after {} warm-up frames",
        r.scene, r.width, r.height, r.frames, r.warm_up
    );
    println!("prism     CPU, {} threads, {} lanes", r.threads, r.simd);
    println!("wgpu      {}", r.adapter);
    println!("              min ms   median ms");
    println!("prism     {:9.3}   {:9.3}", r.cpu.min_ms, r.cpu.median_ms);
    println!("wgpu      {:9.3}   {:9.3}", r.wgpu.min_ms, r.wgpu.median_ms);
    println!(
        "wgpu/CPU  {:9.3}   {:9.3}   (above 1: prism is faster)",
        r.ratio_min, r.ratio
    );
    let d = &r.images;
    println!(
        "images    max diff r,g,b,a {},{},{},{} · mean {:.4},{:.4},{:.4},{:.4} · FLIP mean {:.5} · {}",
        d.max[0],
        d.max[1],
        d.max[2],
        d.max[3],
        d.mean[0],
        d.mean[1],
        d.mean[2],
        d.mean[3],
        d.flip_mean,
        if d.within_tolerance {
            "within the scene's tolerance"
        } else {
            "BEYOND the scene's tolerance: the sides drew different images"
        }
    );
}

/// `--json OUT.json`, written atomically.
fn write_json(r: &AgainstReport, path: &Path) -> CliResult<()> {
    let json = serde_json::to_string_pretty(r)? + "\n";
    write_atomically(path, |tmp| std::fs::write(tmp, &json))
        .map_err(|e: std::io::Error| format!("{}: {e}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}
