//! The peer's point of the sweep: the scene as it is on wgpu, against the truth, and prism's
//! fastest point at least as close, the two timed in turn in one run.

use std::time::Instant;

use prism::pipeline::Pipeline;
use prism_gpu::compare::{frame, gpu_objects, like_the_peer, measured_fill_rule};
use prism_gpu::{Backend, GpuRenderer};
use prism_oracle::{Rgba8Image, Tolerance};
use prism_scene::Scene;
use prism_scene::render::{self, RenderOptions};
use serde::Serialize;

use super::{Point, box_filter, variant};
use crate::{CliResult, ms};

/// The peer's point: the scene as it is on wgpu, and prism's fastest point at least as close to
/// the truth, the two timed in turn in one run (the sweep's three fastest such points each
/// timed in turn with the peer, the fastest kept).
#[derive(Clone, Debug, Serialize)]
pub struct PeerPoint {
    /// `vulkan` or `gl`.
    pub backend: &'static str,
    /// The adapter.
    pub adapter: String,
    /// The peer's minimum frame time in ms (colour pass and readback, prepared once), over
    /// every frame timed in turn.
    pub ms: f64,
    /// The peer's PSNR against the truth.
    pub psnr: f64,
    /// prism's fastest point with at least the peer's PSNR (else its closest), its `ms` the
    /// minimum of its frames timed in turn with the peer's.
    pub prism: Point,
    /// The peer's time over prism's: above 1, prism is faster at the peer's error or better.
    pub ratio: f64,
}

/// Frames of each side timed in turn for the peer's point, after three untimed ones each.
const PEER_FRAMES: u32 = 10;

/// prism's points timed in turn with the peer: its fastest at least as close by the sweep's
/// times.
const PEER_CANDIDATES: usize = 3;

/// The peer's point of the sweep (see [`PeerPoint`]), prism's side on `pipeline` of `threads`
/// threads, among the points timed on as many.
pub fn peer_point(
    scene: &Scene,
    (pipeline, threads): (&Pipeline, usize),
    points: &[Point],
    reference: &Rgba8Image,
    backend: Backend,
) -> CliResult<PeerPoint> {
    let prepared = render::prepare(scene)?;
    let gpu = GpuRenderer::new(backend)?;
    let p = like_the_peer(&prepared, measured_fill_rule(backend), gpu.seamless_cube_maps());
    let objects = gpu_objects(&p)?;
    let mut prepared_gpu = gpu.prepare(&frame(&p, &objects))?;
    let image = gpu.render_prepared(&mut prepared_gpu)?;
    let peer_image = Rgba8Image {
        width: image.width,
        height: image.height,
        data: image.rgba8,
    };
    let psnr = prism_oracle::compare(reference, &peer_image, &Tolerance::exact())?
        .psnr_db
        .unwrap_or(f64::INFINITY);
    // The sweep's own times are single runs of noisy frames, so its fastest point at least as
    // close may not be the fastest: the few fastest are each timed in turn with the peer.
    let points: Vec<&Point> = points.iter().filter(|q| q.threads == threads).collect();
    let mut candidates: Vec<&Point> = points.iter().copied().filter(|q| q.psnr >= psnr).collect();
    candidates.sort_by(|a, b| a.ms.total_cmp(&b.ms));
    candidates.truncate(PEER_CANDIDATES);
    if candidates.is_empty() {
        candidates.extend(points.iter().copied().max_by(|a, b| a.psnr.total_cmp(&b.psnr)));
    }
    let (mut best, mut gpu_ms): (Option<Point>, f64) = (None, f64::INFINITY);
    for chosen in candidates {
        let k = chosen.supersampling;
        let tessellation = (chosen.tessellation[0], chosen.tessellation[1]);
        let aa = (k, chosen.samples, chosen.mipmaps);
        let ours = render::prepare_like(&variant(scene, tessellation, chosen.per_fragment, aa), &prepared)?;
        let cpu = || -> CliResult<f64> {
            let start = Instant::now();
            let frame = render::render_with(pipeline, &ours, &RenderOptions::default())?;
            box_filter(frame.framebuffer.to_rgba8(), scene.width * k, scene.height * k, k);
            Ok(ms(start.elapsed()))
        };
        let mut peer = || -> CliResult<f64> {
            let start = Instant::now();
            gpu.render_prepared(&mut prepared_gpu)?;
            Ok(ms(start.elapsed()))
        };
        let (cpu_ms, peer_ms) = in_turn(cpu, &mut peer)?;
        gpu_ms = gpu_ms.min(peer_ms);
        if best.as_ref().is_none_or(|b| cpu_ms < b.ms) {
            best = Some(Point {
                ms: cpu_ms,
                ..chosen.clone()
            });
        }
    }
    let best = best.ok_or("no point")?;
    let cpu_ms = best.ms;
    Ok(PeerPoint {
        backend: match backend {
            Backend::Vulkan => "vulkan",
            Backend::Gl => "gl",
        },
        adapter: gpu.adapter_info(),
        ms: gpu_ms,
        psnr,
        prism: best,
        ratio: gpu_ms / cpu_ms,
    })
}

/// The minima of `cpu` and `peer` over [`PEER_FRAMES`] frames each after three untimed ones,
/// alternating which goes first.
fn in_turn(cpu: impl Fn() -> CliResult<f64>, peer: &mut impl FnMut() -> CliResult<f64>) -> CliResult<(f64, f64)> {
    let (mut cpu_ms, mut peer_ms) = (f64::INFINITY, f64::INFINITY);
    for i in 0..3 + PEER_FRAMES {
        let (c, g) = if i % 2 == 0 {
            let c = cpu()?;
            (c, peer()?)
        } else {
            let g = peer()?;
            (cpu()?, g)
        };
        if i >= 3 {
            (cpu_ms, peer_ms) = (cpu_ms.min(c), peer_ms.min(g));
        }
    }
    Ok((cpu_ms, peer_ms))
}
