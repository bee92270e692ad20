//! Explaining one pixel: what the CPU pipeline computed there, stage by stage.
//!
//! The scene is drawn again with every draw traced at the pixel ([`Pipeline::draw_traced`]),
//! and the environment sampled through a recording sampler that logs the lookups of the traced
//! fragments only (a thread-local flag armed around the fragment closure at that pixel), so the
//! explanation names the covering triangle, barycentrics, depths, varyings, each cube-map lookup
//! with its face and texel, and the colour before and after the framebuffer's conversion.

use std::cell::Cell;
use std::fmt;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::{Vec3, Vec4};
use prism_shaders::SamplerCube;
use serde::Serialize;

use prism::draw::{Draw, Program};
use prism::fragment::FragmentIn;
use prism::framebuffer::{Framebuffer, pack_unorm8};
use prism::pipeline::{DrawError, DrawReport, Pipeline};
use prism::state::State;
use prism::texture::CubeSampler;
use prism::trace::DepthOutcome;
use prism_scene::render::{DrawCall, PreparedScene, RenderError, RenderOptions, render_frame};

/// One cube-map lookup a traced fragment made.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Lookup {
    /// The direction looked up (as the shader passed it).
    pub direction: [f32; 3],
    /// The channel read (`texture_channel`), or `None` for all four.
    pub channel: Option<usize>,
    /// The face chosen (`px` … `nz`), `None` for a zero or non-finite direction.
    pub face: Option<&'static str>,
    /// Face coordinates `s, t` in [0, 1].
    pub st: Option<[f32; 2]>,
    /// The lower-left texel of the bilinear footprint, and the nearest texel.
    pub texels: Option<[[i32; 2]; 2]>,
    /// The filtered value returned.
    pub value: [f32; 4],
}

/// One fragment at the explained pixel, stage by stage.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExplainedFragment {
    /// The draw (object name, or `sky`).
    pub draw: String,
    /// The API triangle.
    pub primitive: u32,
    /// `gl_FrontFacing`.
    pub front_facing: bool,
    /// Window-space barycentrics.
    pub window_barycentrics: [f32; 3],
    /// Perspective-corrected barycentrics.
    pub perspective_barycentrics: [f32; 3],
    /// Window depth (or the shader's).
    pub depth: f32,
    /// The stored depth before the test.
    pub stored_depth: f32,
    /// `passed`, `failed` or `disabled`.
    pub depth_test: &'static str,
    /// The interpolated varyings, as Rust prints them.
    pub varyings: String,
    /// The cube-map lookups the fragment closure made.
    pub lookups: Vec<Lookup>,
    /// The fragment closure's colour (float), `None` if discarded or not run.
    pub shader_output: Option<[f32; 4]>,
    /// The shader's colour as 8-bit unorm (GL's conversion), before blending.
    pub shader_output_unorm8: Option<[u8; 4]>,
    /// The colour stored (after blending and conversion), if written.
    pub written: Option<[f32; 4]>,
}

impl fmt::Display for ExplainedFragment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let b = |v: [f32; 3]| format!("({:.4}, {:.4}, {:.4})", v[0], v[1], v[2]);
        writeln!(
            f,
            "    draw '{}', triangle {} ({} facing)",
            self.draw,
            self.primitive,
            if self.front_facing { "front" } else { "back" }
        )?;
        writeln!(
            f,
            "      raster       barycentrics window {} perspective {}",
            b(self.window_barycentrics),
            b(self.perspective_barycentrics)
        )?;
        writeln!(
            f,
            "      depth        {:.7} vs stored {:.7}: {}",
            self.depth, self.stored_depth, self.depth_test
        )?;
        writeln!(f, "      varyings     {}", self.varyings)?;
        for l in &self.lookups {
            let ch = l.channel.map_or("rgba".to_string(), |c| {
                ["r", "g", "b", "a"].get(c).unwrap_or(&"?").to_string()
            });
            match (l.face, l.st, l.texels) {
                (Some(face), Some(st), Some([t0, tn])) => writeln!(
                    f,
                    "      texture      .{ch} dir ({:.4}, {:.4}, {:.4}) → face {face} s,t ({:.5}, {:.5}) texels {:?}+1 nearest {:?} = ({:.4}, {:.4}, {:.4}, {:.4})",
                    l.direction[0],
                    l.direction[1],
                    l.direction[2],
                    st[0],
                    st[1],
                    t0,
                    tn,
                    l.value[0],
                    l.value[1],
                    l.value[2],
                    l.value[3]
                )?,
                _ => writeln!(
                    f,
                    "      texture      .{ch} dir {:?} → no face (zero or non-finite): {:?}",
                    l.direction, l.value
                )?,
            }
        }
        match (self.shader_output, self.shader_output_unorm8) {
            (Some(c), Some(u)) => writeln!(
                f,
                "      fragment     ({:.5}, {:.5}, {:.5}, {:.5}) → unorm8 {:?}",
                c[0], c[1], c[2], c[3], u
            )?,
            _ => writeln!(f, "      fragment     not run or discarded")?,
        }
        match self.written {
            Some(c) => write!(f, "      framebuffer  stored {:?}", pack_unorm8(Vec4::from_array(c))),
            None => write!(f, "      framebuffer  not written"),
        }
    }
}

thread_local! {
    /// Set while the fragment closure runs for the traced pixel, on this thread.
    static ARMED: Cell<bool> = const { Cell::new(false) };
}

/// A sampler that logs the lookups made while [`ARMED`] is set.
struct Recording<'a> {
    inner: CubeSampler<'a>,
    log: Mutex<Vec<(usize, Lookup)>>,
    /// Sequence number of the traced fragment being shaded (one per armed closure call).
    fragment: AtomicUsize,
}

impl Recording<'_> {
    fn record(&self, dir: Vec3, channel: Option<usize>, value: Vec4) {
        if !ARMED.with(Cell::get) {
            return;
        }
        let loc = self.inner.locate(dir);
        let lookup = Lookup {
            direction: dir.to_array(),
            channel,
            face: loc.map(|l| l.face.name()),
            st: loc.map(|l| [l.s, l.t]),
            texels: loc.map(|l| [[l.i0, l.j0], [l.i as i32, l.j as i32]]),
            value: value.to_array(),
        };
        let n = self.fragment.load(Ordering::Relaxed);
        self.log.lock().unwrap_or_else(|e| e.into_inner()).push((n, lookup));
    }
}

impl SamplerCube for Recording<'_> {
    fn texture(&self, dir: Vec3) -> Vec4 {
        let v = self.inner.texture(dir);
        self.record(dir, None, v);
        v
    }
    fn texture_channel(&self, dir: Vec3, channel: usize) -> f32 {
        let v = self.inner.texture_channel(dir, channel);
        self.record(dir, Some(channel), Vec4::splat(v));
        v
    }
}

/// Draws with a trace at one pixel, arming the recording sampler around its fragments.
struct Tracer<'a, 'b> {
    pipeline: &'a Pipeline,
    pixel: (u32, u32),
    sampler: &'a Recording<'b>,
}

impl DrawCall for Tracer<'_, '_> {
    type Out = Vec<(ExplainedFragment, usize)>;

    fn issue<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<Self::Out, DrawError>
    where
        P::Varyings: fmt::Debug,
    {
        let (px, py) = (self.pixel.0 as f32 + 0.5, self.pixel.1 as f32 + 0.5);
        let first = self.sampler.fragment.load(Ordering::Relaxed);
        let armed = |input: &FragmentIn, v: &P::Varyings| {
            let here = input.frag_coord.x == px && input.frag_coord.y == py;
            if here {
                ARMED.with(|a| a.set(true));
            }
            let out = draw.program.fragment(input, v);
            if here {
                ARMED.with(|a| a.set(false));
                self.sampler.fragment.fetch_add(1, Ordering::Relaxed);
            }
            out
        };
        let (_, trace): (DrawReport, _) = self.pipeline.draw_traced(
            fb,
            state,
            &Draw::new(draw.vertices, draw.indices, |a: &A| draw.program.vertex(a), armed),
            self.pixel,
        )?;
        let mut seq = first;
        Ok(trace
            .fragments
            .into_iter()
            .map(|r| {
                // The closure ran unless the early depth test killed the fragment.
                let ran = !(r.depth_test == DepthOutcome::Failed && r.shader_output.is_none());
                let id = seq;
                if ran {
                    seq += 1;
                }
                let e = ExplainedFragment {
                    draw: String::new(),
                    primitive: r.primitive,
                    front_facing: r.front_facing,
                    window_barycentrics: r.barycentrics.window,
                    perspective_barycentrics: r.barycentrics.perspective,
                    depth: r.depth,
                    stored_depth: r.stored_depth,
                    depth_test: match r.depth_test {
                        DepthOutcome::Disabled => "disabled",
                        DepthOutcome::Passed => "passed",
                        DepthOutcome::Failed => "failed",
                    },
                    varyings: format!("{:?}", r.varyings),
                    lookups: Vec::new(),
                    shader_output: r.shader_output.map(|c| c.to_array()),
                    shader_output_unorm8: r.shader_output.map(pack_unorm8),
                    written: r.written.map(|c| c.to_array()),
                };
                (e, if ran { id } else { usize::MAX })
            })
            .collect())
    }
}

/// Every fragment the CPU pipeline produced at window pixel `(x, y)` (origin lower left) while
/// drawing the scene, in order, with its lookups.
pub fn explain_pixel(
    p: &PreparedScene,
    options: &RenderOptions,
    pixel: (u32, u32),
) -> Result<Vec<ExplainedFragment>, RenderError> {
    let pipeline = prism_scene::render::pipeline(options.threads)?;
    let sampler = Recording {
        inner: CubeSampler::new(&p.environment, p.filter, p.seamless),
        log: Mutex::new(Vec::new()),
        fragment: AtomicUsize::new(0),
    };
    let tracer = Tracer {
        pipeline: &pipeline,
        pixel,
        sampler: &sampler,
    };
    let (_, draws) = render_frame(&tracer, p, options, &sampler)?;
    let log = sampler.log.into_inner().unwrap_or_else(|e| e.into_inner());
    let mut out = Vec::new();
    for (name, fragments) in draws {
        for (mut e, id) in fragments {
            e.draw = name.clone();
            e.lookups = log.iter().filter(|(n, _)| *n == id).map(|(_, l)| l.clone()).collect();
            out.push(e);
        }
    }
    Ok(out)
}
