//! `prism info`: what a scene contains, one line per part in the order of the scene file
//! (docs/scenes.md): camera, environment, background, pipeline, lights, objects in draw order,
//! tolerance; then one frame rendered and its counts and times per stage, summed and per draw.

use std::fmt::Write as _;

use prism_oracle::Tolerance;
use prism_scene::render::{self, PreparedObject, PreparedScene, PreparedShader, RenderOptions, Rendered};
use prism_scene::{Background, Camera, EnvironmentSource, LightKind, LightSpec, MeshSource, Settings};

use crate::CliResult;
use crate::args::InfoArgs;
use crate::ms;
use crate::scene_input::load_prepared;

/// `prism info`: the scene described, then one frame's report.
pub fn info_command(a: InfoArgs) -> CliResult<()> {
    let prepared = load_prepared(a.scene.as_deref(), &a.overrides)?;
    let r = render::render_prepared(&prepared, &RenderOptions::default())?;
    print!("{}", describe(&prepared));
    print!("{}", report(&r));
    Ok(())
}

/// What a prepared scene contains, as text: a label column, then the value.
fn describe(p: &PreparedScene) -> String {
    let s = &p.scene;
    let mut o = String::new();
    let _ = writeln!(o, "scene       {} ({})", s.name, s.file);
    if !s.description.is_empty() {
        let _ = writeln!(o, "            {}", s.description);
    }
    let _ = writeln!(o, "size        {}x{}", p.width, p.height);
    let _ = writeln!(o, "camera      {}", camera(&s.camera));
    let _ = writeln!(o, "environment {}", environment(p));
    let _ = writeln!(o, "background  {}", background(&s.background));
    let _ = writeln!(o, "pipeline    {}", pipeline(&s.settings));
    let _ = writeln!(o, "lights      {}", s.lights.len());
    for (i, l) in s.lights.iter().enumerate() {
        let _ = writeln!(o, "  {}. {}", i + 1, light(l));
    }
    let _ = writeln!(o, "objects     {} (in draw order)", p.objects.len());
    for obj in &p.objects {
        let _ = writeln!(o, "  {}. {}", obj.index + 1, object(p, obj));
    }
    let _ = writeln!(o, "tolerance   {} (CPU vs GPU)", tolerance(&s.tolerance));
    o
}

/// A vector as `(x, y, z)`.
fn v3(v: glam::Vec3) -> String {
    format!("({}, {}, {})", v.x, v.y, v.z)
}

/// GL's `lookAt` and `perspective`: eye, target, up, field of view, near and far planes.
fn camera(c: &Camera) -> String {
    format!(
        "eye {} target {} up {}, fovy {}°, near {}, far {}",
        v3(c.eye),
        v3(c.target),
        v3(c.up),
        c.fovy,
        c.near,
        c.far
    )
}

/// Where the cube map comes from, and its size per face once loaded.
fn environment(p: &PreparedScene) -> String {
    let face = p.environment.size();
    match &p.scene.environment {
        EnvironmentSource::Procedural { size } => format!("procedural default, {size}x{size} per face"),
        EnvironmentSource::Dir(d) => format!("{} ({face}x{face} per face)", d.display()),
        EnvironmentSource::Faces(f) => format!("{} ... ({face}x{face} per face)", f[0].display()),
        EnvironmentSource::Image { path, layout, .. } => format!(
            "{} ({}, {face}x{face} per face)",
            path.display(),
            layout.map_or("layout from its aspect ratio", |l| l.name())
        ),
    }
}

/// A sky box, or the clear colour.
fn background(b: &Background) -> String {
    if b.sky {
        "sky box (the environment along each eye-space ray)".to_string()
    } else {
        format!("clear {}", b.clear)
    }
}

/// The fixed-function state: fill rule, cube-map filtering, culling, depth test, blending, threads.
fn pipeline(st: &Settings) -> String {
    let threads = st.threads.map_or("default".to_string(), |t| t.to_string());
    format!(
        "fill rule {:?}, seamless {}, filter {:?}, cull {:?}, depth test {}, blend {:?}, threads {threads}",
        st.fill_rule, st.seamless, st.filter, st.cull, st.depth_test, st.blend
    )
}

/// One light: its kind, where it is or points, and its colour.
fn light(l: &LightSpec) -> String {
    let what = match l.kind {
        LightKind::Point { position } => format!("point at {}", v3(position)),
        LightKind::Directional { direction } => format!("directional along {}", v3(direction)),
        LightKind::Spot {
            position,
            direction,
            cutoff,
            exponent,
        } => format!(
            "spot at {} along {}, cutoff {cutoff}°, exponent {exponent}",
            v3(position),
            v3(direction)
        ),
    };
    format!("{what}, colour {}", v3(l.color))
}

/// One object: its mesh and triangle count, its shader with where it runs and its parameters,
/// and whether it is blended.
fn object(p: &PreparedScene, obj: &PreparedObject) -> String {
    let mesh = match &p.scene.objects[obj.index].mesh {
        MeshSource::Obj(path) => path.display().to_string(),
        other => format!("{other:?}"),
    };
    format!(
        "{}: {mesh}, {} triangles; {} ({}), {}; {}",
        obj.name,
        obj.mesh.triangle_count(),
        obj.shader.name(),
        if obj.per_fragment { "per fragment" } else { "per vertex" },
        shader_parameters(&obj.shader),
        if obj.translucent {
            format!("translucent (opacity {})", obj.opacity)
        } else {
            "opaque".into()
        }
    )
}

/// The uniforms a shader was resolved to, in the slide's names.
fn shader_parameters(shader: &PreparedShader) -> String {
    match shader {
        PreparedShader::Fresnel(f) => format!("Eta {:.4}, FresnelPower {}", f.eta, f.fresnel_power),
        PreparedShader::Chromatic(c) => format!(
            "EtaR/G/B {:.4}/{:.4}/{:.4}, FresnelPower {}",
            c.eta_r, c.eta_g, c.eta_b, c.fresnel_power
        ),
        PreparedShader::PhongRefract(m) => format!(
            "n_t {:.4}, n_i {:.4}, {} lights",
            m.material.index,
            m.outside_index,
            m.lights.len()
        ),
        PreparedShader::Plain(pl) => format!("colour {}", pl.color),
    }
}

/// The checks `prism compare` holds the CPU and GPU images to, or `none`.
fn tolerance(t: &Tolerance) -> String {
    let checks: Vec<String> = t
        .checks
        .iter()
        .map(|c| format!("{c} <= {}", c.allowed() as f32))
        .collect();
    if checks.is_empty() {
        "none".into()
    } else {
        checks.join(", ")
    }
}

/// The pipeline's counts and times per stage for one rendered frame, as text.
fn report(r: &Rendered) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "\nrender      one frame, {:.2} ms wall", ms(r.elapsed));
    let _ = writeln!(o, "\ncounts per stage (all draws)");
    for (name, value) in r.total.stats.rows() {
        let _ = writeln!(o, "  {name:<34} {value:>12}");
    }
    let t = &r.total.times;
    let _ = writeln!(o, "\ntime per stage (all draws)");
    for (name, d) in [
        ("vertex shading", t.vertex),
        ("assembly, clipping, setup", t.setup),
        ("binning", t.binning),
        ("raster, fragment, depth, blend", t.raster),
    ] {
        let _ = writeln!(o, "  {name:<34} {:>9.3} ms", ms(d));
    }
    o += &draw_table(r);
    o
}

/// One row per draw: vertices, triangles in, clipped, culled, fragments shaded, depth kills, time.
fn draw_table(r: &Rendered) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\nper draw      {:>10} {:>10} {:>8} {:>8} {:>12} {:>12} {:>9}",
        "vertices", "tris in", "clipped", "culled", "frag shaded", "depth kill", "ms"
    );
    for d in &r.draws {
        let (s, t) = (&d.report.stats, &d.report.times);
        let total = t.vertex + t.setup + t.binning + t.raster;
        let _ = writeln!(
            o,
            "  {:<12.12}{:>10} {:>10} {:>8} {:>8} {:>12} {:>12} {:>9.3}",
            d.name,
            s.vertices_shaded,
            s.triangles_in,
            s.triangles_clipped,
            s.triangles_culled,
            s.fragments_shaded,
            s.fragments_depth_failed,
            ms(total)
        );
    }
    o
}
