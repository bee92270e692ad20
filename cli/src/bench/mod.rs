//! `prism bench`: per-stage times over many frames, then the same scene shaded per vertex and
//! per fragment: the time of each and the per-vertex image's error against the per-fragment one
//! (the exact evaluation of the slide's formulas at every pixel). See docs/performance.md.
//!
//! Times are the minimum and the median over frames, as ratios between runs of one process are
//! what is comparable on a shared machine.
//!
//! With `--against vulkan|gl` it times the CPU frame against wgpu's instead ([`against`]).

mod against;
mod budget;
mod sweep;

use prism::pipeline::Pipeline;
use prism_oracle::{Report, Rgba8Image, Tolerance};
use prism_scene::render::{self, Ablation, PreparedScene, RenderOptions, Rendered};

use crate::args::BenchArgs;
use crate::scene_input::{load_prepared, load_with_overrides};
use crate::{CliResult, ms};
use prism::output::write_atomically;

/// The frames of one scene, timed.
struct Timing {
    /// Every frame's wall time in ms, sorted.
    frames: Vec<f64>,
    /// Vertex, setup, binning and raster+shading time in ms, each the minimum over frames.
    stages: [f64; 4],
    /// The last frame rendered.
    last: Rendered,
}

impl Timing {
    /// The median frame time in ms.
    fn median(&self) -> f64 {
        median(&self.frames)
    }
}

/// `prism bench`: the scene's stage times, then run time against error; with `--against`, the
/// CPU against wgpu.
pub fn bench_command(a: BenchArgs) -> CliResult<()> {
    if a.sweep {
        return sweep_command(&a);
    }
    if a.budget {
        let scene = load_with_overrides(a.scene.as_deref(), &a.overrides)?;
        let pipeline = render::pipeline(a.overrides.threads.map(|t| t as usize).or(scene.settings.threads))?;
        println!(
            "scene {} · {}x{} · error budget against the truth at 8x8 samples a pixel",
            scene.name, scene.width, scene.height
        );
        print!("{}", budget::table(&budget::budget(&scene, &pipeline)?));
        return Ok(());
    }
    let prepared = load_prepared(a.scene.as_deref(), &a.overrides)?;
    crate::args::check_frames("--frames", a.frames, prepared.width, prepared.height)?;
    let threads = a
        .overrides
        .threads
        .map(|t| t as usize)
        .or(prepared.scene.settings.threads);
    let pipeline = render::pipeline(threads)?;
    if let Some(backend) = a.against {
        let backend = crate::wgpu_backend(backend);
        return against::against_command(&a, &prepared, &pipeline, thread_count(threads), backend);
    }
    let (prepared, options) = ablated(&prepared, &a.ablate);
    let scene = time_frames(&pipeline, &prepared, &options, a.frames)?;
    let lanes = pipeline.simd().name();
    print_stages(&prepared, a.frames, (thread_count(threads), lanes), &scene);
    print_ablated(&a.ablate);
    let per_vertex = time_frames(&pipeline, &with_shading(&prepared, false), &options, a.frames)?;
    let per_fragment = time_frames(&pipeline, &with_shading(&prepared, true), &options, a.frames)?;
    let error = prism_oracle::compare(
        &rgba8(&per_fragment.last),
        &rgba8(&per_vertex.last),
        &Tolerance::new(Vec::new()),
    )?;
    print_run_time_against_error(&per_vertex, &per_fragment, &error);
    Ok(())
}

/// `prism bench --sweep`: the table, then `--json` and `--plot` when asked.
fn sweep_command(a: &BenchArgs) -> CliResult<()> {
    let scene = load_with_overrides(a.scene.as_deref(), &a.overrides)?;
    let threads = a.overrides.threads.map(|t| t as usize).or(scene.settings.threads);
    let count = thread_count(threads);
    // Each configuration on the command's thread count, then on one thread.
    let mut pipelines = vec![(count, render::pipeline(threads)?)];
    if count > 1 {
        pipelines.push((1, render::pipeline(Some(1))?));
    }
    println!(
        "scene {} · {}x{} · timed on {} threads · each point the minimum of {} frames, against the truth at 8x8 samples a pixel",
        scene.name,
        scene.width,
        scene.height,
        pipelines
            .iter()
            .map(|(n, _)| n.to_string())
            .collect::<Vec<_>>()
            .join(" and "),
        sweep::FRAMES
    );
    let reference = sweep::reference(&scene)?;
    let points = sweep::sweep(&scene, &pipelines, &reference)?;
    let pipeline = &pipelines[0].1;
    print!("{}", sweep::table(&points));
    let peer = match a.against {
        Some(backend) => {
            let backend = crate::wgpu_backend(backend);
            let q = sweep::peer_point(&scene, (pipeline, count), &points, &reference.0, backend)?;
            println!(
                "{} ({}): {:.2} ms, PSNR {:.2} dB; prism at least as close ({}x{}, {}, anti-aliasing {}): {:.2} ms, PSNR {:.2} dB, timed in turn; {} / prism {:.2}",
                q.backend,
                q.adapter,
                q.ms,
                q.psnr,
                q.prism.tessellation[0],
                q.prism.tessellation[1],
                if q.prism.per_fragment {
                    "per fragment"
                } else {
                    "per vertex"
                },
                q.prism.anti_aliasing(),
                q.prism.ms,
                q.prism.psnr,
                q.backend,
                q.ratio
            );
            Some(q)
        }
        None => None,
    };
    if let Some(path) = &a.json {
        let document = serde_json::json!({
            "scene": scene.name,
            "width": scene.width,
            "height": scene.height,
            "points": points,
            "peer": peer,
        });
        let json = serde_json::to_string_pretty(&document)?;
        write_atomically(path, |tmp| std::fs::write(tmp, &json)).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &a.plot {
        let title = format!(
            "{}: run time against error ({}x{})",
            scene.name, scene.width, scene.height
        );
        let png = sweep::plot(&points, peer.as_ref(), &title)
            .png()
            .map_err(|e| format!("cannot encode the plot: {e}"))?;
        write_atomically(path, |tmp| std::fs::write(tmp, &png)).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// The worker threads of a pipeline made for `threads`: the count asked for, or rayon's default.
fn thread_count(threads: Option<usize>) -> usize {
    threads.filter(|&n| n > 0).unwrap_or_else(rayon::current_num_threads)
}

/// The median of sorted frame times in ms.
fn median(sorted: &[f64]) -> f64 {
    sorted[sorted.len() / 2]
}

/// Renders `n` frames of `p` and keeps their times.
fn time_frames(pipeline: &Pipeline, p: &PreparedScene, options: &RenderOptions, n: u32) -> CliResult<Timing> {
    let mut frames = Vec::new();
    let mut stages = [f64::INFINITY; 4];
    let mut last: Option<Rendered> = None;
    for _ in 0..n {
        // Each frame into the last one's buffers, as the wgpu side renders into one target.
        let r = render::render_reusing(pipeline, p, options, last.take().map(|r| r.framebuffer))?;
        let t = &r.total.times;
        for (m, v) in stages.iter_mut().zip([t.vertex, t.setup, t.binning, t.raster]) {
            *m = m.min(ms(v));
        }
        frames.push(ms(r.elapsed));
        last = Some(r);
    }
    frames.sort_by(f64::total_cmp);
    Ok(Timing {
        frames,
        stages,
        last: last.ok_or("no frame")?,
    })
}

/// The scene, its frame times, its stage minima and its fragment counts.
fn print_stages(p: &PreparedScene, n: u32, (threads, simd): (usize, &str), t: &Timing) {
    println!(
        "scene {} · {}x{} · {} frames · {} threads · {} lanes",
        p.scene.name, p.width, p.height, n, threads, simd
    );
    println!("frame       min {:.3} ms  median {:.3} ms", t.frames[0], t.median());
    let s = &t.stages;
    println!(
        "stages      (minimum over frames, summed over draws) vertex {:.3} ms  setup {:.3} ms  binning {:.3} ms  raster+shading {:.3} ms",
        s[0], s[1], s[2], s[3]
    );
    let stats = &t.last.total.stats;
    println!(
        "fragments   {} shaded, {} covered",
        stats.fragments_shaded, stats.fragments_covered
    );
}

/// The scene and the frame's options with the `--ablate` skips turned off: the same image,
/// with the work each skip saves done anyway.
fn ablated(prepared: &PreparedScene, ablate: &[Ablation]) -> (PreparedScene, RenderOptions) {
    let mut p = prepared.clone();
    let mut options = RenderOptions::default();
    for a in ablate {
        a.apply(&mut p, &mut options);
    }
    (p, options)
}

/// The skips turned off, if any.
fn print_ablated(ablate: &[Ablation]) {
    if !ablate.is_empty() {
        let names: Vec<&str> = ablate.iter().map(|a| a.name()).collect();
        println!(
            "ablated     {} (the work these skips save done anyway)",
            names.join(", ")
        );
    }
}

/// The scene with every object shaded per fragment or per vertex.
fn with_shading(prepared: &PreparedScene, per_fragment: bool) -> PreparedScene {
    let mut p = prepared.clone();
    for o in &mut p.objects {
        o.per_fragment = per_fragment;
    }
    p
}

/// A frame's colour as the oracle's 8-bit image, top row first.
fn rgba8(r: &Rendered) -> Rgba8Image {
    Rgba8Image {
        width: r.framebuffer.width(),
        height: r.framebuffer.height(),
        data: r.framebuffer.to_rgba8(),
    }
}

/// The table of median time and error, per-fragment shading being the reference.
fn print_run_time_against_error(per_vertex: &Timing, per_fragment: &Timing, e: &Report) {
    println!("\nrun time against error (per-fragment shading is the reference)");
    println!("  shading        median ms   max diff (r,g,b)   mean diff (r,g,b)        FLIP mean");
    println!(
        "  per fragment   {:9.3}   0, 0, 0            0, 0, 0                  0",
        per_fragment.median()
    );
    let c = &e.channels;
    println!(
        "  per vertex     {:9.3}   {}, {}, {}    {:.3}, {:.3}, {:.3}    {:.5}",
        per_vertex.median(),
        c.r.max,
        c.g.max,
        c.b.max,
        c.r.mean,
        c.g.mean,
        c.b.mean,
        e.flip.mean
    );
}
