//! Per-stage times of the benchmark scene (20k-triangle sphere, 1024², constant colour), the
//! minimum over 50 frames (`FRAMES=n` for more): `THREADS=1 cargo bench -p prism --bench profile`;
//! `VARYINGS=1` for the 13-varying draw.
mod common;

use prism::Pipeline;

fn main() {
    let mut bench = common::Bench::new();
    let p = match std::env::var("THREADS") {
        Ok(t) => Pipeline::with_threads(t.parse().expect("THREADS is a number")).expect("thread pool"),
        Err(_) => Pipeline::new(),
    };
    let varyings = std::env::var("VARYINGS").is_ok();
    let mut best = [f64::INFINITY; 5];
    let frames: usize = std::env::var("FRAMES").ok().and_then(|f| f.parse().ok()).unwrap_or(50);
    for _ in 0..frames {
        bench.fb.clear_depth(1.0);
        let t = std::time::Instant::now();
        let r = bench.draw(&p, varyings).expect("draw");
        let total = t.elapsed();
        let ms = [r.times.vertex, r.times.setup, r.times.binning, r.times.raster, total].map(|d| d.as_secs_f64() * 1e3);
        for (b, m) in best.iter_mut().zip(ms) {
            *b = b.min(m);
        }
    }
    println!(
        "min ms: vertex {:.3} setup {:.3} binning {:.3} raster {:.3} total {:.3}",
        best[0], best[1], best[2], best[3], best[4]
    );
}
