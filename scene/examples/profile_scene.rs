//! Renders a scene file's frames on the CPU and prints the minimum frame and stage times, for
//! profilers (callgrind, perf) and for A/B runs of two builds; it links no GPU code.
//!
//! `cargo run --release -p prism-scene --example profile_scene -- SCENE.toml`
//! Environment: `FRAMES` (default 20), `THREADS` (default: the scene's, else all cores),
//! `STATS=1` (also print each frame's draw counts).

use std::path::Path;
use std::time::Instant;

use prism_scene::Scene;
use prism_scene::render::{RenderOptions, pipeline, prepare, render_reusing};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).ok_or("usage: profile_scene SCENE.toml")?;
    let env = |key: &str| std::env::var(key).ok().and_then(|v| v.parse::<usize>().ok());
    let frames = env("FRAMES").unwrap_or(20).max(1);
    let scene = Scene::load(Path::new(&path))?;
    let prepared = prepare(&scene)?;
    let pipeline = pipeline(env("THREADS").or(scene.settings.threads))?;
    let options = RenderOptions::default();
    let (mut frame, mut stages) = (f64::INFINITY, [f64::INFINITY; 4]);
    let mut last = None;
    for _ in 0..frames {
        let start = Instant::now();
        let r = render_reusing(&pipeline, &prepared, &options, last.take())?;
        frame = frame.min(start.elapsed().as_secs_f64() * 1e3);
        let t = &r.total.times;
        for (m, d) in stages.iter_mut().zip([t.vertex, t.setup, t.binning, t.raster]) {
            *m = m.min(d.as_secs_f64() * 1e3);
        }
        if std::env::var_os("STATS").is_some() {
            println!("{:?}", r.total.stats);
        }
        last = Some(r.framebuffer);
    }
    let [v, s, b, r] = stages;
    println!("vertex {v:.3} setup {s:.3} binning {b:.3} raster {r:.3} total {frame:.3} ms");
    Ok(())
}
