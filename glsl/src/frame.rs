//! A prepared scene as one GL frame: the sky box first, then every object in the CPU's draw
//! order with the slide's own GLSL and its uniforms set by the slide's names, then a coverage
//! pass; both read back top row first.
//!
//! The matrices are the CPU's, unchanged: GL's clip depth `-w ≤ z ≤ w` is what the projection
//! was made for. Per-fragment shading, the light model and the plain shader have no slide GLSL,
//! and blending or opacity below 1 have no slide shader that uses them: such a scene is refused
//! with the object's name rather than drawn differently.

use std::collections::HashMap;

use glam::Vec3;

use crate::gl::{DrawState, Gl, Uniform};
use crate::{GlslError, GlslImage};
use prism::state::{CompareFunc, CullMode, FrontFace, State};
use prism::texture::Filter;
use prism_oracle::{CoverageImage, Rgba8Image};
use prism_scene::render::{PreparedObject, PreparedScene, PreparedShader, PreparedSky};
use prism_shaders::{Transforms, chromatic, fresnel};

/// The GLSL of the sky box draw.
pub const SKY_VERTEX: &str = include_str!("sky.vert");
/// The GLSL of the sky box draw, fragment stage.
pub const SKY_FRAGMENT: &str = include_str!("sky.frag");
/// The coverage pass's fragment stage (each draw keeps its own vertex stage).
pub const COVERAGE_FRAGMENT: &str = include_str!("coverage.frag");

/// The programs a frame draws with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Program {
    Sky,
    Chromatic,
    Fresnel,
}

impl Program {
    /// Its name in errors, and its vertex and fragment GLSL.
    fn source(self) -> (&'static str, &'static str, &'static str) {
        match self {
            Program::Sky => ("sky", SKY_VERTEX, SKY_FRAGMENT),
            Program::Chromatic => ("chromatic", chromatic::GLSL_VERTEX, chromatic::GLSL_FRAGMENT),
            Program::Fresnel => ("fresnel", fresnel::GLSL_VERTEX, fresnel::GLSL_FRAGMENT),
        }
    }
}

/// One draw: its program, geometry, uniforms by name, state and coverage id (`None`: the sky,
/// which the CPU draws before it keeps coverage).
struct Draw {
    program: Program,
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    indices: Vec<u32>,
    uniforms: Vec<(&'static str, Uniform)>,
    state: DrawState,
    object_id: Option<u32>,
}

/// `p` drawn on `gl`: its image and its coverage (object id + 1, 0 where no object is).
pub(crate) fn render(gl: &Gl, p: &PreparedScene) -> Result<GlslImage, GlslError> {
    let max = gl.max_size();
    if p.width > max || p.height > max {
        return Err(GlslError::Unsupported(format!(
            "{}×{} is larger than the driver's {max}×{max} framebuffer",
            p.width, p.height
        )));
    }
    if p.scene.settings.samples > 1 {
        return Err(GlslError::Unsupported(format!(
            "{} samples per pixel: the GLSL backend draws one sample a pixel",
            p.scene.settings.samples
        )));
    }
    let draws = draws(p)?;
    let mut programs = HashMap::new();
    for d in &draws {
        if let std::collections::hash_map::Entry::Vacant(slot) = programs.entry(d.program) {
            let (label, vertex, fragment) = d.program.source();
            let colour = gl.program(label, vertex, fragment, None)?;
            let coverage = gl.program(&format!("{label} coverage"), vertex, COVERAGE_FRAGMENT, Some("Id"))?;
            slot.insert((colour, coverage));
        }
    }
    gl.cube_map(&p.environment, p.filter == Filter::Linear, p.seamless)?;
    let meshes = draws
        .iter()
        .map(|d| gl.mesh(&d.positions, &d.normals, &d.indices))
        .collect::<Result<Vec<_>, _>>()?;
    let targets = gl.targets(p.width, p.height)?;
    gl.check("setting up the frame")?;
    gl.begin_colour(&targets, p.clear.to_array());
    for (d, mesh) in draws.iter().zip(&meshes) {
        let (colour, _) = programs[&d.program];
        gl.set_uniforms(colour, &d.uniforms, true)?;
        gl.draw(colour, mesh, &d.state);
    }
    gl.check("the colour pass")?;
    gl.begin_coverage(&targets);
    for (d, mesh) in draws.iter().zip(&meshes) {
        let (Some(id), (_, coverage)) = (d.object_id, programs[&d.program]) else {
            continue;
        };
        gl.set_uniforms(coverage, &d.uniforms, false)?;
        gl.set_uniforms(coverage, &[("ObjectId", Uniform::UInt(id.wrapping_add(1)))], true)?;
        gl.draw(coverage, mesh, &d.state);
    }
    gl.check("the coverage pass")?;
    let (width, height) = (p.width, p.height);
    let image = Rgba8Image {
        width,
        height,
        data: gl.read_colour(&targets),
    };
    let coverage = CoverageImage {
        width,
        height,
        ids: gl.read_coverage(&targets),
        // The coverage pass writes object ids only (gl_PrimitiveID is not read back here).
        primitives: Vec::new(),
        samples: Vec::new(),
    };
    gl.check("reading the frame back")?;
    Ok(GlslImage { image, coverage })
}

/// Every draw of `p`, the sky first (the CPU draws it last, behind opaque objects, with the same
/// image), or why one cannot be drawn as written.
fn draws(p: &PreparedScene) -> Result<Vec<Draw>, GlslError> {
    let mut out = Vec::with_capacity(p.objects.len() + 1);
    if let Some(sky) = &p.sky {
        out.push(sky_draw(sky));
    }
    for o in &p.objects {
        out.push(object_draw(o)?);
    }
    Ok(out)
}

fn sky_draw(sky: &PreparedSky) -> Draw {
    Draw {
        program: Program::Sky,
        positions: PreparedSky::TRIANGLE.iter().map(|v| [v.x, v.y, 0.0]).collect(),
        normals: Vec::new(),
        indices: vec![0, 1, 2],
        uniforms: vec![
            ("InverseProjection", Uniform::Mat4(sky.inverse_projection)),
            ("Cubemap", Uniform::Int(0)),
        ],
        state: draw_state(&sky.state),
        object_id: None,
    }
}

fn object_draw(o: &PreparedObject) -> Result<Draw, GlslError> {
    let refuse = |what: &str| GlslError::Unsupported(format!("{}: {what}", o.name));
    if o.per_fragment {
        return Err(refuse("per-fragment shading (the slides' GLSL is per vertex)"));
    }
    if o.opacity < 1.0 || o.state.blend.is_some() {
        return Err(refuse(
            "opacity below 1 or blending (the slides' shaders write alpha 1)",
        ));
    }
    let (program, parameters) = match &o.shader {
        PreparedShader::Chromatic(s) => (
            Program::Chromatic,
            vec![
                ("EtaR", Uniform::Float(s.eta_r)),
                ("EtaG", Uniform::Float(s.eta_g)),
                ("EtaB", Uniform::Float(s.eta_b)),
                ("FresnelPower", Uniform::Float(s.fresnel_power)),
            ],
        ),
        PreparedShader::Fresnel(s) => (
            Program::Fresnel,
            vec![
                ("Eta", Uniform::Float(s.eta)),
                ("FresnelPower", Uniform::Float(s.fresnel_power)),
            ],
        ),
        other => return Err(refuse(&format!("the {} shader has no slide GLSL", other.name()))),
    };
    let mut uniforms = matrices(&o.transforms);
    uniforms.extend(parameters);
    uniforms.push(("Cubemap", Uniform::Int(0)));
    let vertex = |f: fn(&prism::mesh::Vertex) -> Vec3| o.mesh.vertices.iter().map(|v| f(v).to_array()).collect();
    Ok(Draw {
        program,
        positions: vertex(|v| v.position),
        normals: vertex(|v| v.normal),
        indices: o.mesh.indices.clone(),
        uniforms,
        state: draw_state(&o.state),
        object_id: Some(o.state.object_id),
    })
}

/// The slides' four matrices by their names, GL conventions unchanged.
fn matrices(t: &Transforms) -> Vec<(&'static str, Uniform)> {
    vec![
        ("MVMatrix", Uniform::Mat4(t.model_view)),
        ("MVPMatrix", Uniform::Mat4(t.mvp())),
        ("NormalMatrix", Uniform::Mat3(t.normal_matrix)),
        ("TextureMatrix", Uniform::Mat4(t.texture_matrix)),
    ]
}

/// `glCullFace`, `glFrontFace`, `glDepthFunc`/`glDepthMask` of a prepared state.
fn draw_state(s: &State) -> DrawState {
    DrawState {
        cull: match s.cull {
            CullMode::None => None,
            CullMode::Front => Some(glow::FRONT),
            CullMode::Back => Some(glow::BACK),
        },
        front_face: match s.front_face {
            FrontFace::Ccw => glow::CCW,
            FrontFace::Cw => glow::CW,
        },
        depth: s.depth.test.then_some((depth_func(s.depth.func), s.depth.write)),
    }
}

fn depth_func(f: CompareFunc) -> u32 {
    match f {
        CompareFunc::Never => glow::NEVER,
        CompareFunc::Less => glow::LESS,
        CompareFunc::Equal => glow::EQUAL,
        CompareFunc::LessEqual => glow::LEQUAL,
        CompareFunc::Greater => glow::GREATER,
        CompareFunc::NotEqual => glow::NOTEQUAL,
        CompareFunc::GreaterEqual => glow::GEQUAL,
        CompareFunc::Always => glow::ALWAYS,
    }
}
