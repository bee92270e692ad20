//! The pipeline on arbitrary triangles: any positions (NaN, ±∞, 1e38, denormals, `w ≤ 0`), every
//! fixed-function state (depth functions and writes, blending, culling and winding, fill rules,
//! clip-depth conventions, viewports, scissors, depth ranges, early z), both colour formats, with
//! and without coverage, on framebuffers of 16×16 to 64×64, drawn one to three times.
//!
//! Oracles: no panic; every pixel in range afterwards (RGBA32F finite, depth in [0, 1]); every
//! fragment's `gl_FragCoord` finite with `w > 0`, and its varyings finite; the same bytes
//! on 1 and 2 threads, and on the reference per-pixel path.

#![no_main]

use std::sync::{Mutex, OnceLock};

use glam::Vec4;
use libfuzzer_sys::fuzz_target;
use prism::fragment::FragmentOutput;
use prism::state::{
    BlendArithmetic, BlendEquation, BlendFactor, BlendState, ClipDepth, CompareFunc, CullMode, DepthState, FillRule,
    FrontFace, Scissor, Viewport,
};
use prism::{ColorFormat, Draw, FragmentIn, Framebuffer, Pipeline, ShadingPath, State, WithDepth};
use prism_fuzz::{Bytes, check_framebuffer, framebuffer_bytes};

/// One vertex: `gl_Position`, a colour and a depth in `[-2, 2]` (the varyings).
#[derive(Clone, Copy, Debug)]
struct Vertex {
    position: Vec4,
    varyings: (Vec4, f32),
}

/// The first fragment a fragment stage saw with a non-finite `gl_FragCoord` or varyings.
static BAD_FRAGMENT: Mutex<Option<String>> = Mutex::new(None);

/// The pipelines compared: 1 thread, 2 threads, and 1 thread on the reference path.
fn pipelines() -> &'static [Pipeline; 3] {
    static PIPELINES: OnceLock<[Pipeline; 3]> = OnceLock::new();
    PIPELINES.get_or_init(|| {
        let one = || Pipeline::with_threads(1).expect("a thread pool");
        [
            one().with_path(ShadingPath::Fast),
            Pipeline::with_threads(2)
                .expect("a thread pool")
                .with_path(ShadingPath::Fast),
            one().with_path(ShadingPath::Reference),
        ]
    })
}

const FUNCS: [CompareFunc; 8] = [
    CompareFunc::Never,
    CompareFunc::Less,
    CompareFunc::Equal,
    CompareFunc::LessEqual,
    CompareFunc::Greater,
    CompareFunc::NotEqual,
    CompareFunc::GreaterEqual,
    CompareFunc::Always,
];

const FACTORS: [BlendFactor; 10] = [
    BlendFactor::Zero,
    BlendFactor::One,
    BlendFactor::SrcColor,
    BlendFactor::OneMinusSrcColor,
    BlendFactor::DstColor,
    BlendFactor::OneMinusDstColor,
    BlendFactor::SrcAlpha,
    BlendFactor::OneMinusSrcAlpha,
    BlendFactor::DstAlpha,
    BlendFactor::OneMinusDstAlpha,
];

const EQUATIONS: [BlendEquation; 5] = [
    BlendEquation::Add,
    BlendEquation::Subtract,
    BlendEquation::ReverseSubtract,
    BlendEquation::Min,
    BlendEquation::Max,
];

/// Every fixed-function state, from the bytes.
fn state(b: &mut Bytes, object_id: u32) -> State {
    let mut s = State {
        clip_depth: [ClipDepth::NegativeOneToOne, ClipDepth::ZeroToOne][b.choose(2)],
        fill_rule: [FillRule::Vulkan, FillRule::Gl][b.choose(2)],
        cull: [CullMode::None, CullMode::Front, CullMode::Back][b.choose(3)],
        front_face: [FrontFace::Ccw, FrontFace::Cw][b.choose(2)],
        depth: DepthState {
            test: b.bool(),
            func: FUNCS[b.choose(FUNCS.len())],
            write: b.bool(),
        },
        early_z: b.bool(),
        object_id,
        ..State::default()
    };
    if b.bool() {
        s.blend = Some(BlendState {
            src_rgb: FACTORS[b.choose(FACTORS.len())],
            dst_rgb: FACTORS[b.choose(FACTORS.len())],
            src_alpha: FACTORS[b.choose(FACTORS.len())],
            dst_alpha: FACTORS[b.choose(FACTORS.len())],
            equation: EQUATIONS[b.choose(EQUATIONS.len())],
            arithmetic: BlendArithmetic::ALL[b.choose(BlendArithmetic::ALL.len())],
        });
    }
    if b.u8() % 4 == 0 {
        s.viewport = Some(Viewport {
            x: b.u32() as i32 >> b.range(0, 31),
            y: b.u32() as i32 >> b.range(0, 31),
            width: b.u32() >> b.range(0, 31),
            height: b.u32() >> b.range(0, 31),
        });
    }
    if b.u8() % 4 == 0 {
        s.scissor = Some(Scissor {
            x: (b.u8() as i8).into(),
            y: (b.u8() as i8).into(),
            width: b.u8().into(),
            height: b.u8().into(),
        });
    }
    if b.u8() % 4 == 0 {
        s.depth_range = (b.f32(), b.f32());
    }
    s
}

/// Draws with the fragment output `O` (colour, discard, shader depth) on every pipeline.
fn draw_all<O: FragmentOutput>(
    fbs: &mut [Framebuffer; 3],
    state: &State,
    vertices: &[Vertex],
    indices: &[u32],
    output: impl Fn(Vec4, f32) -> O + Sync,
) {
    let vertex = |v: &Vertex| (v.position, v.varyings);
    let fragment = |f: &FragmentIn, v: &(Vec4, f32)| {
        // Finite, not necessarily within the vertices' values: the f32 planes of a sliver a
        // thousandth of a pixel wide round far off its λ at the bounding box's corner.
        if !(f.frag_coord.is_finite() && f.frag_coord.w > 0.0 && v.0.is_finite() && v.1.is_finite()) {
            let mut bad = BAD_FRAGMENT.lock().unwrap_or_else(|e| e.into_inner());
            bad.get_or_insert_with(|| format!("{f:?} {v:?}"));
        }
        output(v.0, v.1)
    };
    let draw = Draw::new(vertices, indices, vertex, fragment);
    let results: Vec<_> = pipelines()
        .iter()
        .zip(fbs.iter_mut())
        .map(|(p, fb)| p.draw(fb, state, &draw).map(|r| r.stats).map_err(|e| e.to_string()))
        .collect();
    assert!(
        results.windows(2).all(|w| w[0] == w[1]),
        "the pipelines disagree on the draw: {results:?}"
    );
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes::new(data);
    let (width, height) = (b.range(16, 64), b.range(16, 64));
    let format = [ColorFormat::Rgba8Unorm, ColorFormat::Rgba32Float][b.choose(2)];
    let coverage = b.bool();
    let clear = Vec4::new(b.small(), b.small(), b.small(), b.small());
    let clear_depth = b.f32();
    let mut fbs: [Framebuffer; 3] = std::array::from_fn(|_| {
        let fb = Framebuffer::new(width, height, format).expect("a small framebuffer");
        let mut fb = if coverage { fb.with_coverage() } else { fb };
        fb.clear_color(clear);
        fb.clear_depth(clear_depth);
        fb
    });
    let count = b.range(3, 48) as usize;
    let vertices: Vec<Vertex> = (0..count)
        .map(|_| Vertex {
            position: b.vec4(),
            varyings: (Vec4::new(b.small(), b.small(), b.small(), b.small()), b.small()),
        })
        .collect();
    *BAD_FRAGMENT.lock().unwrap_or_else(|e| e.into_inner()) = None;
    for draw in 0..b.range(1, 3) {
        let state = state(&mut b, draw);
        // Indices mostly in range, some past the end (a refused draw).
        let indices: Vec<u32> = (0..3 * b.range(1, 24))
            .map(|_| u32::from(b.u8()) % (count as u32 + 1))
            .collect();
        if std::env::var_os("PRISM_FUZZ_PRINT").is_some() {
            eprintln!(
                "{width}x{height} {format:?} coverage {coverage} clear {clear} {clear_depth}\n{state:?}\n{vertices:?}\n{indices:?}"
            );
        }
        match b.choose(4) {
            0 => draw_all(&mut fbs, &state, &vertices, &indices, |c, _| c),
            1 => draw_all(&mut fbs, &state, &vertices, &indices, |c, d| (d < 0.5).then_some(c)),
            2 => draw_all(&mut fbs, &state, &vertices, &indices, |c, d| WithDepth {
                color: c,
                depth: d,
            }),
            _ => draw_all(&mut fbs, &state, &vertices, &indices, |c, d| {
                (d > -1.5).then_some(WithDepth {
                    color: c,
                    depth: d * 1e30,
                })
            }),
        }
    }
    if let Some(bad) = BAD_FRAGMENT.lock().unwrap_or_else(|e| e.into_inner()).take() {
        panic!("a fragment with a non-finite gl_FragCoord or varyings: {bad}");
    }
    for fb in &fbs {
        if let Err(e) = check_framebuffer(fb) {
            panic!("{e}");
        }
    }
    let bytes = framebuffer_bytes(&fbs[0]);
    assert!(bytes == framebuffer_bytes(&fbs[1]), "1 and 2 threads differ");
    assert!(
        bytes == framebuffer_bytes(&fbs[2]),
        "the fast and the reference path differ"
    );
});
