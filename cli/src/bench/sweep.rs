//! `prism bench SCENE --sweep`: run time against error, the error measured against the truth
//! (`prism-truth`, the analytic reference at 8×8 samples a pixel). Every point of the sweep is
//! the scene with one set of choices:
//!
//! - **tessellation**: every UV sphere at 16×8 … 512×256 segments, every icosphere at the level
//!   with about as many triangles, every torus at as many segments around the ring and tube;
//! - **shading**: per vertex or per fragment;
//! - **anti-aliasing**: none; multisampling at 4 or 8 samples a pixel (coverage and depth per
//!   sample, one shading a pixel, [`prism::multisample`]); or supersampling, the frame drawn at
//!   2 or 4 times the width and height and box-filtered down (the 8-bit samples averaged, then
//!   rounded);
//! - **mipmaps**: off or on (`LINEAR_MIPMAP_LINEAR`, each 2×2 quad's level of detail,
//!   [`prism::texture::MipSampler`]), for every point;
//! - **threads**: each of these timed on one thread and on the command's thread count (the
//!   image is the same for any count, so its error is measured once).
//!
//! Each point's time is the minimum over [`FRAMES`] frames (the box filter included), its error
//! the PSNR, max, mean and FLIP of its image against the truth's 8-bit image, and the PSNR away
//! from silhouettes. The table marks the Pareto front: the points no other point beats on both
//! time and PSNR. `--json OUT` writes every point; `--plot OUT.png` draws time against PSNR.

use std::time::Instant;

use prism::pipeline::Pipeline;
use prism_oracle::{Rgba8Image, Tolerance};
use prism_scene::render::{self, PreparedScene, RenderOptions};
use prism_scene::{MeshSource, Scene};
use prism_truth::{TruthImage, TruthScene};
use serde::Serialize;

use crate::{CliResult, ms};

mod peer;
mod plot;
pub use peer::{PeerPoint, peer_point};
pub use plot::plot;

/// Frames timed at each point.
pub const FRAMES: u32 = 3;

/// The tessellations: UV sphere slices × stacks.
const TESSELLATIONS: [(u32, u32); 6] = [(16, 8), (32, 16), (64, 32), (128, 64), (256, 128), (512, 256)];

/// The anti-aliasing of the points: supersampling per side and samples per pixel.
const ANTI_ALIASING: [(u32, usize); 5] = [(1, 1), (1, 4), (1, 8), (2, 1), (4, 1)];

/// One point of the sweep: its settings, time and error.
#[derive(Clone, Debug, Serialize)]
pub struct Point {
    /// UV sphere slices × stacks (other meshes follow, see the module docs).
    pub tessellation: [u32; 2],
    /// The triangles of the scene's objects at this tessellation.
    pub triangles: usize,
    /// Per-fragment shading (else per vertex).
    pub per_fragment: bool,
    /// Supersampling per side: 1, 2 or 4.
    pub supersampling: u32,
    /// Samples per pixel (multisampling): 1, 4 or 8.
    pub samples: usize,
    /// Mipmapped environment lookups.
    pub mipmaps: bool,
    /// Worker threads it was timed on.
    pub threads: usize,
    /// The frame's minimum time in ms, box filter included.
    pub ms: f64,
    /// PSNR against the truth, dB, over R, G, B.
    pub psnr: f64,
    /// PSNR away from silhouettes.
    pub psnr_interior: f64,
    /// Largest difference of a channel, in 1/255 steps.
    pub max: u8,
    /// Largest channel mean difference, in 1/255 steps.
    pub mean: f64,
    /// FLIP mean.
    pub flip: f64,
    /// On the Pareto front: no other point is both faster and closer to the truth.
    pub pareto: bool,
}

/// The truth's 8-bit image of `scene`, and which pixels are near a silhouette.
pub fn reference(scene: &Scene) -> CliResult<(Rgba8Image, Vec<bool>)> {
    let truth = TruthScene::new(scene)?.render(8)?;
    let image = Rgba8Image {
        width: truth.width,
        height: truth.height,
        data: truth.to_rgba8(),
    };
    Ok((image, truth.near_silhouette()))
}

/// The sweep of `scene` against the truth's `reference` image, each configuration drawn on the
/// first of `pipelines` (with their thread counts) and timed on each: every point, the front
/// marked.
pub fn sweep(
    scene: &Scene,
    pipelines: &[(usize, Pipeline)],
    (reference, near): &(Rgba8Image, Vec<bool>),
) -> CliResult<Vec<Point>> {
    let ((threads, pipeline), others) = pipelines.split_first().ok_or("no pipeline")?;
    let truth = TruthImage::from_rgba8(reference.width, reference.height, &reference.data);
    let reference_image = truth;
    let mut points = Vec::new();
    // The environment is loaded once, and its mipmap levels built once, for every point.
    let mut loaded: Option<PreparedScene> = None;
    for &tessellation in &TESSELLATIONS {
        for per_fragment in [false, true] {
            let filtering = ANTI_ALIASING
                .iter()
                .flat_map(|&(k, samples)| [(k, samples, false), (k, samples, true)]);
            for (k, samples, mipmaps) in filtering {
                let chosen = variant(scene, tessellation, per_fragment, (k, samples, mipmaps));
                let prepared = match &loaded {
                    Some(l) => render::prepare_like(&chosen, l)?,
                    None => render::prepare(&chosen)?,
                };
                let (ms, image, triangles) = timed(&prepared, pipeline, k)?;
                let mut times = vec![(*threads, ms)];
                for (n, other) in others {
                    times.push((*n, timed(&prepared, other, k)?.0));
                }
                if loaded
                    .as_ref()
                    .is_none_or(|l| l.mip_levels.is_none() && prepared.mip_levels.is_some())
                {
                    loaded = Some(prepared);
                }
                let report = prism_oracle::compare(reference, &image, &Tolerance::exact())?;
                let interior = reference_image
                    .difference(&TruthImage::from_rgba8(image.width, image.height, &image.data), |p| {
                        !near[p]
                    });
                points.extend(times.into_iter().map(|(threads, ms)| Point {
                    tessellation: [tessellation.0, tessellation.1],
                    triangles,
                    per_fragment,
                    supersampling: k,
                    samples,
                    mipmaps,
                    threads,
                    ms,
                    psnr: report.psnr_db.unwrap_or(f64::INFINITY),
                    psnr_interior: interior.psnr_db,
                    max: report.channels.max(),
                    mean: report.channels.max_mean(),
                    flip: f64::from(report.flip.mean),
                    pareto: false,
                }));
            }
        }
    }
    mark_front(&mut points);
    Ok(points)
}

/// The scene with the point's tessellation and shading, at `k` times its size, `samples`
/// samples a pixel, mipmapped or not.
fn variant(
    scene: &Scene,
    tessellation: (u32, u32),
    per_fragment: bool,
    (k, samples, mipmaps): (u32, usize, bool),
) -> Scene {
    let mut s = tessellated(scene, tessellation);
    (s.width, s.height) = (scene.width * k, scene.height * k);
    s.settings.samples = samples;
    s.settings.mipmaps = mipmaps;
    for o in &mut s.objects {
        o.per_fragment = per_fragment;
    }
    s
}

/// The scene with every UV sphere at `slices × stacks`, every icosphere at the level with about
/// as many triangles, every torus at `slices` rings of `stacks` sides.
pub fn tessellated(scene: &Scene, (slices, stacks): (u32, u32)) -> Scene {
    let mut s = scene.clone();
    for o in &mut s.objects {
        match &mut o.mesh {
            MeshSource::UvSphere {
                stacks: a, slices: b, ..
            } => (*a, *b) = (stacks, slices),
            // 20·4^level triangles against a UV sphere's 2·slices·stacks.
            MeshSource::Icosphere { level, .. } => {
                let triangles = f64::from(2 * slices * stacks);
                *level = ((triangles / 20.0).log(4.0).round() as u32).min(7);
            }
            MeshSource::Torus { rings, sides, .. } => (*rings, *sides) = (slices, stacks),
            MeshSource::Cube { .. } | MeshSource::Plane { .. } | MeshSource::Obj(_) => {}
        }
    }
    s
}

/// The finest tessellation of the sweep.
pub const FINEST: (u32, u32) = TESSELLATIONS[TESSELLATIONS.len() - 1];

/// The minimum time of [`FRAMES`] frames of `prepared` (drawn, then box-filtered by `k`), the
/// last frame's filtered image, and the objects' triangles.
fn timed(prepared: &PreparedScene, pipeline: &Pipeline, k: u32) -> CliResult<(f64, Rgba8Image, usize)> {
    let scene = &prepared.scene;
    let triangles = prepared.objects.iter().map(|o| o.mesh.indices.len() / 3).sum();
    let mut best = f64::INFINITY;
    let mut image = None;
    for _ in 0..FRAMES {
        let start = Instant::now();
        let frame = render::render_with(pipeline, prepared, &RenderOptions::default())?;
        let filtered = box_filter(frame.framebuffer.to_rgba8(), scene.width, scene.height, k);
        best = best.min(ms(start.elapsed()));
        image = Some(filtered);
    }
    Ok((best, image.ok_or("no frame")?, triangles))
}

/// `rgba` (`w`×`h`, top row first) averaged over `k`×`k` blocks, rounded to 8 bits (half up,
/// as rounding [`box_average`]'s mean); `k = 1` hands the image back as it is.
pub fn box_filter(rgba: Vec<u8>, w: u32, h: u32, k: u32) -> Rgba8Image {
    let (ow, oh) = (w / k, h / k);
    if k == 1 {
        return Rgba8Image {
            width: w,
            height: h,
            data: rgba,
        };
    }
    let n = k * k;
    let mut data = Vec::with_capacity((ow * oh * 4) as usize);
    for y in 0..oh {
        for x in 0..ow {
            let mut sum = [0u32; 4];
            for j in 0..k {
                let row = (((y * k + j) * w + x * k) * 4) as usize;
                for px in rgba[row..row + (4 * k) as usize].chunks_exact(4) {
                    sum.iter_mut().zip(px).for_each(|(s, &v)| *s += u32::from(v));
                }
            }
            data.extend(sum.map(|s| ((2 * s + n) / (2 * n)) as u8));
        }
    }
    Rgba8Image {
        width: ow,
        height: oh,
        data,
    }
}

/// RGBA `samples` (`w`×`h`, top row first) averaged over `k`×`k` blocks.
pub fn box_average(samples: &[f64], w: u32, h: u32, k: u32) -> Vec<f64> {
    let (ow, oh) = (w / k, h / k);
    let mut out = Vec::with_capacity((ow * oh * 4) as usize);
    for y in 0..oh {
        for x in 0..ow {
            for c in 0..4 {
                let mut sum = 0.0;
                for j in 0..k {
                    for i in 0..k {
                        sum += samples[(((y * k + j) * w + x * k + i) * 4 + c) as usize];
                    }
                }
                out.push(sum / f64::from(k * k));
            }
        }
    }
    out
}

/// Marks the points no other point dominates: none is at least as fast and as close to the
/// truth, and better in one of the two.
fn mark_front(points: &mut [Point]) {
    let dominates = |q: &Point, p: &Point| q.ms <= p.ms && q.psnr >= p.psnr && (q.ms < p.ms || q.psnr > p.psnr);
    let beaten = |p: &Point, all: &[Point]| all.iter().any(|q| dominates(q, p));
    let flags: Vec<bool> = points.iter().map(|p| !beaten(p, points)).collect();
    for (p, f) in points.iter_mut().zip(flags) {
        p.pareto = f;
    }
}

/// The table, one row a point, the front starred.
pub fn table(points: &[Point]) -> String {
    let mut out = String::from(
        "tessellation  triangles  shading       AA          threads  time ms   PSNR dB  interior dB  max  mean   FLIP     front\n",
    );
    for p in points {
        out += &format!(
            "{:>4}x{:<4}     {:>9}  {:<12}  {:<10}  {:>7}  {:8.2}  {:7.2}  {:11.2}  {:3}  {:.3}  {:.5}  {}\n",
            p.tessellation[0],
            p.tessellation[1],
            p.triangles,
            if p.per_fragment { "per fragment" } else { "per vertex" },
            p.anti_aliasing(),
            p.threads,
            p.ms,
            p.psnr,
            p.psnr_interior,
            p.max,
            p.mean,
            p.flip,
            if p.pareto { "*" } else { "" }
        );
    }
    out
}

impl Point {
    /// Its anti-aliasing and filtering in words: `none`, `MSAA 4`, `SS 2x2`, `SS 2x2 mip`.
    pub fn anti_aliasing(&self) -> String {
        let aa = match (self.supersampling, self.samples) {
            (1, 1) => "none".into(),
            (1, n) => format!("MSAA {n}"),
            (k, 1) => format!("SS {k}x{k}"),
            (k, n) => format!("SS {k}x{k} MSAA {n}"),
        };
        match (self.mipmaps, self.supersampling, self.samples) {
            (true, 1, 1) => "mip".into(),
            (true, ..) => format!("{aa} mip"),
            (false, ..) => aa,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(ms: f64, psnr: f64) -> Point {
        Point {
            tessellation: [16, 8],
            triangles: 256,
            per_fragment: false,
            supersampling: 1,
            samples: 1,
            mipmaps: false,
            threads: 1,
            ms,
            psnr,
            psnr_interior: psnr,
            max: 0,
            mean: 0.0,
            flip: 0.0,
            pareto: false,
        }
    }

    #[test]
    fn the_front_is_what_nothing_beats_on_both() {
        let mut p = vec![
            point(1.0, 30.0),
            point(2.0, 29.0),
            point(3.0, 35.0),
            point(4.0, 35.0),
            point(0.5, 20.0),
        ];
        mark_front(&mut p);
        let front: Vec<bool> = p.iter().map(|p| p.pareto).collect();
        assert_eq!(front, [true, false, true, false, true]);
        // The plot of these points: the canvas, a front of three drawn.
        let canvas = plot(&p, None, "t");
        assert_eq!((canvas.width(), canvas.height()), (800, 500));
    }

    #[test]
    fn the_box_filter_averages_and_rounds() {
        // 2×2 pixels of one channel value each, filtered by 2: (0 + 1 + 2 + 2) / 4 = 1.25 → 1.
        let px = |v: u8| [v, v, v, 255];
        let rgba: Vec<u8> = [px(0), px(1), px(2), px(2)].concat();
        let out = box_filter(rgba.clone(), 2, 2, 2);
        assert_eq!((out.width, out.height, out.data), (1, 1, vec![1, 1, 1, 255]));
        assert_eq!(box_filter(rgba.clone(), 2, 2, 1).data, rgba);
    }

    /// The 8-bit filter's integer rounding is the rounded mean of [`box_average`], for every
    /// block size the sweep and the budget use and sums that end in exactly one half.
    #[test]
    fn the_box_filter_is_the_rounded_average() {
        for k in 1..=4u32 {
            let (w, h) = (3 * k, 2 * k);
            let rgba: Vec<u8> = (0..w * h * 4).map(|i| (i * 37 % 256) as u8).collect();
            let samples: Vec<f64> = rgba.iter().map(|&b| f64::from(b)).collect();
            let rounded: Vec<u8> = box_average(&samples, w, h, k).iter().map(|v| v.round() as u8).collect();
            assert_eq!(box_filter(rgba, w, h, k).data, rounded, "k = {k}");
        }
        let halves: Vec<u8> = [[1, 2, 3, 255], [2, 3, 4, 255], [1, 2, 3, 255], [2, 3, 4, 255]].concat();
        assert_eq!(box_filter(halves, 2, 2, 2).data, [2, 3, 4, 255]);
    }
}
