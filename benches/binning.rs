//! Binning at scale: 2^22 small triangles (8192 setup chunks) over a 4096² framebuffer (1024
//! tiles; `SIDE=16384` for 16384 tiles), scattered, or with `SAME=1` one triangle drawn 2^22
//! times (one tile). Prints per-stage minima over 5 draws and the peak resident memory:
//! `SAME=1 SIDE=16384 cargo bench -p prism --bench binning`.
use glam::Vec4;
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::state::State;
use prism::{Draw, Pipeline};

/// Peak resident memory in MB (Linux; NaN elsewhere).
fn hwm_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kb = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.split_whitespace().next()?.parse::<f64>().ok());
    kb.map_or(f64::NAN, |kb| kb / 1024.0)
}

fn main() {
    let n: usize = 1 << 22;
    let mut seed = 0x9e3779b97f4a7c15u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f32 / (1u64 << 53) as f32
    };
    let mut verts = Vec::with_capacity(3 * n);
    for _ in 0..n {
        let (x, y) = (rnd() * 2.0 - 1.0, rnd() * 2.0 - 1.0);
        let d = 2.0 / 4096.0 * 3.0; // 3 px at 4096²
        verts.push(Vec4::new(x, y, 0.5, 1.0));
        verts.push(Vec4::new(x + d, y, 0.5, 1.0));
        verts.push(Vec4::new(x, y + d, 0.5, 1.0));
    }
    // SAME=1: one small triangle's three vertices, drawn 2^22 times (one tile, many chunks).
    let same = std::env::var("SAME").is_ok();
    let idx: Vec<u32> = if same {
        (0..3 * n as u32).map(|i| i % 3).collect()
    } else {
        (0..3 * n as u32).collect()
    };
    if same {
        verts.truncate(3);
    }
    let side: u32 = std::env::var("SIDE").ok().and_then(|s| s.parse().ok()).unwrap_or(4096);
    let mut fb = Framebuffer::new(side, side, ColorFormat::Rgba8Unorm).unwrap();
    let p = Pipeline::new();
    let before = hwm_mb();
    let mut best = f64::INFINITY;
    let (mut bin, mut setup, mut raster) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    for _ in 0..5 {
        let t = std::time::Instant::now();
        let r = p
            .draw(
                &mut fb,
                &State::default(),
                &Draw::new(&verts, &idx, |v: &Vec4| (*v, ()), |_, _: &()| Vec4::ONE),
            )
            .unwrap();
        best = best.min(t.elapsed().as_secs_f64() * 1e3);
        bin = bin.min(r.times.binning.as_secs_f64() * 1e3);
        setup = setup.min(r.times.setup.as_secs_f64() * 1e3);
        raster = raster.min(r.times.raster.as_secs_f64() * 1e3);
    }
    println!(
        "draw {best:.1} ms: setup {setup:.1} binning {bin:.1} raster {raster:.1} ms, peak RSS {:.0} MB (before drawing {before:.0} MB)",
        hwm_mb()
    );
}
