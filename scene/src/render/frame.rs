//! The draws of one frame on the CPU pipeline: clear, the sky box, then each prepared object with
//! its shader's vertex and fragment stages as the pipeline's two closures; or, where every
//! object is opaque, the objects and then the sky box behind them, shaded only where they left
//! the background. The frame is written once against [`DrawCall`], so the same code draws
//! plainly ([`Pipeline`]) or traces a pixel.

use std::fmt;
use std::time::{Duration, Instant};

use glam::Vec4;
use prism_shaders::arithmetic::{Lavapipe, LlvmpipeGl, VertexArithmetic};
use prism_shaders::glsl::SamplerCube;
use prism_shaders::{SurfaceVaryings, VertexIn};

use prism::draw::{Draw, Program};
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::mesh::Vertex;
use prism::pipeline::{DrawError, DrawReport, Pipeline};
use prism::state::State;
use prism::texture::{MipSampler, TexelStore};
use prism_oracle::{CoverageImage, Rgba8Image};

use super::lanes::{Environment, LaneProgram, PerFragment, SkyProgram};
use super::{PreparedObject, PreparedScene, PreparedShader, PreparedSky, RenderError, prepare};
use crate::{Scene, limits};

/// How to render.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderOptions {
    /// Overrides the scene's size.
    pub size: Option<(u32, u32)>,
    /// Overrides the scene's thread count.
    pub threads: Option<usize>,
    /// The framebuffer's colour format (`Rgba32Float` keeps values past 1 for EXR output).
    pub format: ColorFormat,
    /// Keep a coverage buffer (`object_id + 1` per pixel; the sky writes none).
    pub coverage: bool,
    /// Single-channel lookups filter the whole texel (the same image, a full lookup's cost).
    pub whole_texel_lookups: bool,
    /// Which copy of the environment's texels the AVX2 lookups read (the same image); `None`:
    /// the sampler's own choice (`PRISM_TEXELS`, else by the faces' size).
    pub texel_store: Option<TexelStore>,
    /// Draw the sky box first even where it could go behind the objects
    /// ([`PreparedScene::sky_behind`]): the same image, the sky shaded under them too.
    pub sky_first: bool,
}

/// One draw's report.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawRecord {
    /// The object's name (`sky` for the sky box).
    pub name: String,
    /// Counts and times.
    pub report: DrawReport,
}

/// A rendered frame.
#[derive(Debug)]
pub struct Rendered {
    /// The image (and depth, and coverage when asked for).
    pub framebuffer: Framebuffer,
    /// One record per draw, in draw order.
    pub draws: Vec<DrawRecord>,
    /// All draws summed.
    pub total: DrawReport,
    /// Wall time of the whole frame, clearing included.
    pub elapsed: Duration,
}

impl Rendered {
    /// The frame as the oracle compares it: the RGBA8 image and the coverage (object ids, and
    /// each pixel's triangle), both top row first; the coverage is empty when it was not kept.
    pub fn oracle_images(&self) -> (Rgba8Image, CoverageImage) {
        let fb = &self.framebuffer;
        let (width, height) = (fb.width(), fb.height());
        let image = Rgba8Image {
            width,
            height,
            data: fb.to_rgba8(),
        };
        let coverage = CoverageImage {
            width,
            height,
            ids: fb.coverage_top_down().unwrap_or_default(),
            primitives: fb.primitives_top_down().unwrap_or_default(),
            samples: match fb.samples() {
                1 => Vec::new(),
                _ => fb.sample_coverage_top_down().unwrap_or_default(),
            },
        };
        (image, coverage)
    }
}

/// Prepares and renders a scene.
pub fn render_scene(scene: &Scene, options: &RenderOptions) -> Result<Rendered, RenderError> {
    let mut prepared = prepare(scene)?;
    if let Some((w, h)) = options.size {
        prepared.set_size(w, h)?;
    }
    render_prepared(&prepared, options)
}

/// A pipeline for `threads` (rayon's global pool when `None`).
pub fn pipeline(threads: Option<usize>) -> Result<Pipeline, RenderError> {
    match threads {
        None | Some(0) => Ok(Pipeline::new()),
        Some(n) => Pipeline::with_threads(n).map_err(|e| RenderError::Threads(e.to_string())),
    }
}

/// Renders a prepared scene (its own size; `options.size` is ignored here).
pub fn render_prepared(p: &PreparedScene, options: &RenderOptions) -> Result<Rendered, RenderError> {
    let pipeline = pipeline(options.threads.or(p.scene.settings.threads))?;
    render_with(&pipeline, p, options)
}

/// [`render_prepared`] on a given pipeline (reused across turntable frames).
pub fn render_with(pipeline: &Pipeline, p: &PreparedScene, options: &RenderOptions) -> Result<Rendered, RenderError> {
    render_through(pipeline, pipeline, p, options, None)
}

/// [`render_with`] into the buffers of an earlier frame, `last` ([`Framebuffer::recycled`]),
/// where its size, format and sample count are this frame's (else into new ones): the same
/// image, without mapping fresh pages every frame.
pub fn render_reusing(
    pipeline: &Pipeline,
    p: &PreparedScene,
    options: &RenderOptions,
    last: Option<Framebuffer>,
) -> Result<Rendered, RenderError> {
    render_through(pipeline, pipeline, p, options, last)
}

/// [`render_with`], each draw issued through `calls` (which draws with `pipeline`).
pub(super) fn render_through<D: DrawCall<Out = DrawReport>>(
    calls: &D,
    pipeline: &Pipeline,
    p: &PreparedScene,
    options: &RenderOptions,
    last: Option<Framebuffer>,
) -> Result<Rendered, RenderError> {
    let start = Instant::now();
    // The lookups at the pipeline's SIMD level ([`Pipeline::with_simd`]), as its lane loops.
    let mut env = p.sampler().with_level(pipeline.simd());
    if options.whole_texel_lookups {
        env = env.with_channel_lookups(false);
    }
    if let Some(store) = options.texel_store {
        env = env.with_texel_store(store);
    }
    // Mipmapped: the same lookups on every level, each quad's level of detail from its lanes.
    let (framebuffer, results) = match &p.mip_levels {
        Some(levels) => render_frame_into(calls, p, options, &MipSampler::new(env, levels), last)?,
        None => render_frame_into(calls, p, options, &env, last)?,
    };
    let draws: Vec<DrawRecord> = results
        .into_iter()
        .map(|(name, report)| DrawRecord { name, report })
        .collect();
    let mut total = DrawReport::default();
    for d in &draws {
        total.stats += d.report.stats;
        total.times += d.report.times;
    }
    Ok(Rendered {
        framebuffer,
        draws,
        total,
        elapsed: start.elapsed(),
    })
}

/// How a frame's draws are issued: plainly ([`Pipeline`]), or tracing a pixel as they go (the
/// oracle's explanations). The scene code is written once, against this.
pub trait DrawCall {
    /// What one draw returns.
    type Out;
    /// Issues one draw.
    fn issue<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<Self::Out, DrawError>
    where
        P::Varyings: fmt::Debug;
}

impl DrawCall for Pipeline {
    type Out = DrawReport;
    fn issue<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<DrawReport, DrawError>
    where
        P::Varyings: fmt::Debug,
    {
        self.draw(fb, state, draw)
    }
}

/// A drawn frame: the framebuffer and, in draw order, each draw's name and what its call returned.
pub type Frame<Out> = (Framebuffer, Vec<(String, Out)>);

/// Draws a frame: clear, the sky box, the objects in order (or the sky box last, behind them,
/// where [`PreparedScene::sky_behind`] allows it), each through `calls`, sampling the
/// environment through `env`. Returns the framebuffer and each draw's name and result.
pub fn render_frame<D: DrawCall, S: Environment>(
    calls: &D,
    p: &PreparedScene,
    options: &RenderOptions,
    env: &S,
) -> Result<Frame<D::Out>, RenderError> {
    render_frame_into(calls, p, options, env, None)
}

/// [`render_frame`] into `last`'s buffers where they fit ([`render_reusing`]).
fn render_frame_into<D: DrawCall, S: Environment>(
    calls: &D,
    p: &PreparedScene,
    options: &RenderOptions,
    env: &S,
    last: Option<Framebuffer>,
) -> Result<Frame<D::Out>, RenderError> {
    let samples = p.scene.settings.samples;
    let framebuffer = limits::framebuffer_bytes(p.width, p.height, options.format, options.coverage, samples);
    p.memory.check(&p.scene, framebuffer).map_err(RenderError::Limit)?;
    let fits = |fb: &Framebuffer| {
        (fb.width(), fb.height(), fb.format(), fb.samples()) == (p.width, p.height, options.format, samples)
    };
    let mut fb = match last {
        Some(fb) if fits(&fb) => fb.recycled(),
        _ => Framebuffer::new(p.width, p.height, options.format)
            .map_err(RenderError::Size)?
            // The scene's checks allow only counts the framebuffer takes.
            .with_samples(samples)
            .ok_or_else(|| RenderError::Scene(format!("{samples} samples per pixel; prism draws 1, 4 or 8")))?,
    };
    fb.clear_color(p.clear);
    fb.clear_depth(1.0);
    let mut draws = Vec::new();
    // Behind the objects (after them) where that is the same image.
    let behind = p.sky_behind() && !options.sky_first;
    if !behind {
        draws.extend(draw_sky(calls, &mut fb, p, env, |sky| sky.state)?);
    }
    if options.coverage {
        fb = fb.with_coverage();
    }
    for o in &p.objects {
        let out = draw_object(calls, &mut fb, (o, p.vertex_arithmetic), env).map_err(|error| RenderError::Draw {
            object: o.name.clone(),
            error,
        })?;
        draws.push((o.name.clone(), out));
    }
    if behind {
        // The sky writes no coverage id, drawn first (before the buffer is kept) or behind.
        draws.extend(fb.without_coverage(|fb| draw_sky(calls, fb, p, env, PreparedSky::behind))?);
    }
    Ok((fb, draws))
}

/// The sky box's draw, if the scene has one, in the state `state` gives it.
fn draw_sky<D: DrawCall, S: Environment>(
    calls: &D,
    fb: &mut Framebuffer,
    p: &PreparedScene,
    env: &S,
    state: impl Fn(&PreparedSky) -> State,
) -> Result<Option<(String, D::Out)>, RenderError> {
    let Some(sky) = &p.sky else {
        return Ok(None);
    };
    // Neighbouring pixels look up neighbouring texels along the eye rays.
    let coherent = env.coherent();
    let env = coherent.as_ref().unwrap_or(env);
    let draw = Draw::with_program(&PreparedSky::TRIANGLE, &[0, 1, 2], SkyProgram { sky, env });
    let out = calls.issue(fb, &state(sky), &draw).map_err(|error| RenderError::Draw {
        object: "sky".into(),
        error,
    })?;
    Ok(Some(("sky".to_string(), out)))
}

/// The vertex attributes as the shaders name them.
#[inline(always)]
pub(crate) fn attributes(v: &Vertex) -> VertexIn {
    VertexIn {
        position: v.position,
        normal: v.normal,
    }
}

/// A shader's colour with its alpha times the object's opacity.
#[inline(always)]
pub(super) fn with_opacity(c: Vec4, opacity: f32) -> Vec4 {
    c.truncate().extend(c.w * opacity)
}

/// One object's draw: the shader's vertex and fragment stages as the pipeline's closures.
fn draw_object<D: DrawCall, S: Environment>(
    calls: &D,
    fb: &mut Framebuffer,
    (o, arithmetic): (&PreparedObject, VertexArithmetic),
    env: &S,
) -> Result<D::Out, DrawError> {
    let (vertices, indices, state) = (&o.mesh.vertices[..], &o.mesh.indices[..], &o.state);
    macro_rules! lanes {
        ($shader:expr) => {{
            let program = LaneProgram {
                shader: $shader,
                transforms: &o.transforms,
                env,
                opacity: o.opacity,
                arithmetic,
            };
            calls.issue(fb, state, &Draw::with_program(vertices, indices, program))
        }};
    }
    match (&o.shader, o.per_fragment) {
        (PreparedShader::Fresnel(s), false) => lanes!(*s),
        (PreparedShader::Fresnel(s), true) => lanes!(PerFragment(s)),
        (PreparedShader::Chromatic(s), false) => lanes!(*s),
        (PreparedShader::Chromatic(s), true) => lanes!(PerFragment(s)),
        (PreparedShader::PhongRefract(_) | PreparedShader::Plain(_), _) => {
            draw_single(calls, fb, (o, arithmetic), env.single())
        }
    }
}

/// The draw of an object whose shader has no four-lane form, one fragment at a time.
fn draw_single<D: DrawCall, S: SamplerCube + Sync>(
    calls: &D,
    fb: &mut Framebuffer,
    (o, arithmetic): (&PreparedObject, VertexArithmetic),
    env: &S,
) -> Result<D::Out, DrawError> {
    let t = &o.transforms;
    let (vertices, indices, state) = (&o.mesh.vertices[..], &o.mesh.indices[..], &o.state);
    let alpha = o.opacity;
    let out = move |c: Vec4| with_opacity(c, alpha);
    macro_rules! draw {
        ($vs:expr, $fs:expr) => {
            calls.issue(
                fb,
                state,
                &Draw::new(
                    vertices,
                    indices,
                    |v: &Vertex| $vs(&attributes(v)),
                    |_, v: &_| out($fs(v)),
                ),
            )
        };
    }
    match (&o.shader, o.per_fragment) {
        (PreparedShader::PhongRefract(s), false) => {
            draw!(|v| s.vertex(t, v), |v| s.fragment(env, v))
        }
        // The arithmetic is chosen inside each vertex closure: a closure of its own would be
        // another program type, and each compiles the whole pipeline once more.
        (PreparedShader::PhongRefract(s), true) => draw!(
            |v| match arithmetic {
                VertexArithmetic::Exact => s.vertex_per_fragment(t, v),
                // Its vertex_per_fragment is the surface's.
                VertexArithmetic::Lavapipe => SurfaceVaryings::vertex_in::<Lavapipe>(t, v),
                VertexArithmetic::LlvmpipeGl => SurfaceVaryings::vertex_in::<LlvmpipeGl>(t, v),
            },
            |v| s.fragment_per_fragment(t, env, v)
        ),
        (PreparedShader::Plain(s), false) => draw!(
            |v| match arithmetic {
                VertexArithmetic::Exact => s.vertex(t, v),
                VertexArithmetic::Lavapipe => s.vertex_in::<Lavapipe>(t, v),
                VertexArithmetic::LlvmpipeGl => s.vertex_in::<LlvmpipeGl>(t, v),
            },
            |v: &Vec4| *v
        ),
        (PreparedShader::Plain(s), true) => draw!(
            |v| match arithmetic {
                VertexArithmetic::Exact => SurfaceVaryings::vertex(t, v),
                VertexArithmetic::Lavapipe => SurfaceVaryings::vertex_in::<Lavapipe>(t, v),
                VertexArithmetic::LlvmpipeGl => SurfaceVaryings::vertex_in::<LlvmpipeGl>(t, v),
            },
            |v| s.fragment_per_fragment(v)
        ),
        (PreparedShader::Fresnel(_) | PreparedShader::Chromatic(_), _) => {
            unreachable!("lane shaders are drawn by draw_object")
        }
    }
}
