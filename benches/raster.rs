//! The pipeline's benchmarks: a 20k-triangle UV sphere at 1024×1024.
//!
//! - `constant`: raster + depth only (a constant-colour fragment closure, no varyings);
//! - `varyings13`: 13 float varyings interpolated perspective-correctly and summed by the shader;
//! - `clear`: recording a clear of colour and depth. Clears are deferred per tile (see
//!   `Framebuffer`): the tiles a draw touches are cleared inside that draw, so `constant` and
//!   `varyings13`, which clear depth each iteration, include that cost.
//!
//! Each is measured on 1 thread and on all cores, so speed-ups are ratios from one run: each
//! line gives the minimum and the median of 30 timed runs, after 3 untimed ones. The machines
//! drift, so compare minima from one run. Run: `cargo bench --bench raster`.

use std::hint::black_box;
use std::time::Instant;

mod common;

use prism::Pipeline;

fn main() {
    let mut bench = common::Bench::new();
    let threads = [1, std::thread::available_parallelism().map_or(1, |n| n.get())];
    let size = common::SIZE;
    for &t in &threads {
        let p = Pipeline::with_threads(t).unwrap();
        time(&format!("sphere20k_{size}/constant/{t}"), || {
            bench.draw(&p, false).unwrap()
        });
        time(&format!("sphere20k_{size}/varyings13/{t}"), || {
            bench.draw(&p, true).unwrap()
        });
        time(&format!("sphere20k_{size}/clear/{t}"), || {
            bench.fb.clear_color(glam::Vec4::ZERO);
            bench.fb.clear_depth(1.0);
        });
    }
}

/// Runs `f` 3 times untimed, then 30 times timed, and prints the minimum and the median.
fn time<R>(name: &str, mut f: impl FnMut() -> R) {
    for _ in 0..3 {
        black_box(f());
    }
    let mut us: Vec<f64> = (0..30)
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    us.sort_by(f64::total_cmp);
    println!(
        "{name:<32} min {:>10.1} µs  median {:>10.1} µs",
        us[0],
        us[us.len() / 2]
    );
}
