//! The `prism` command line: `render`, `info`, `materials`, `compare`, `bench`.
//!
//! Every failure is one line on stderr (`prism: error: FILE:LINE:COL: KEY: fault`) and exit
//! status 1; clap's own usage errors exit with status 2. Nothing panics on bad input.

use crate::args;

use std::error::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use glam::Mat4;
use prism::framebuffer::ColorFormat;
use prism::output::write_atomically;
use prism_scene::render::{self, PreparedScene, PreparedShader, RenderOptions, Rendered};
use prism_scene::{EnvironmentSource, LightKind, MeshSource, Object, Scene};
use prism_shaders::materials::{AIR, MATERIALS};
use prism_shaders::optics::{critical_angle, normal_incidence_reflectance};

use args::{Command, InfoArgs, Overrides, RenderArgs};

/// A failure, already worded for the user.
pub type CliResult<T> = Result<T, Box<dyn Error>>;

/// Runs a parsed command line.
pub fn run(cli: args::Cli) -> CliResult<()> {
    match cli.command {
        Command::Render(a) => render_command(a),
        Command::Info(a) => info_command(a),
        Command::Materials => {
            print!("{}", materials_table());
            Ok(())
        }
        Command::Compare(a) => compare_command(a),
        Command::Bench(a) => bench_command(a),
    }
}

/// `prism bench`: per-stage times over many frames (minimum and median, as ratios between runs
/// of one process are what is comparable on a shared machine), then the same scene shaded per
/// vertex and per fragment: the time of each and the per-vertex image's error against the
/// per-fragment one (the exact evaluation of the slide's formulas at every pixel).
fn bench_command(a: args::BenchArgs) -> CliResult<()> {
    let mut scene = load_scene(a.scene.as_deref())?;
    apply_overrides(&mut scene, &a.overrides)?;
    let prepared = render::prepare(&scene)?;
    warn(&prepared);
    let pipeline = render::pipeline(
        a.overrides
            .threads
            .map(|t| t as usize)
            .or(prepared.scene.settings.threads),
    )?;
    let options = RenderOptions::default();
    let timed = |p: &PreparedScene| -> CliResult<(Vec<f64>, [f64; 5], Rendered)> {
        let mut frames = Vec::new();
        let mut stages = [f64::INFINITY; 5];
        let mut last = None;
        for _ in 0..a.frames {
            let r = render::render_with(&pipeline, p, &options)?;
            let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
            let t = &r.total.times;
            for (m, v) in stages
                .iter_mut()
                .zip([ms(t.vertex), ms(t.setup), ms(t.binning), ms(t.raster), ms(r.elapsed)])
            {
                *m = m.min(v);
            }
            frames.push(ms(r.elapsed));
            last = Some(r);
        }
        frames.sort_by(f64::total_cmp);
        Ok((frames, stages, last.ok_or("no frame")?))
    };
    let (frames, stages, first) = timed(&prepared)?;
    println!(
        "scene {} · {}x{} · {} frames · {} threads",
        prepared.scene.name,
        prepared.width,
        prepared.height,
        a.frames,
        rayon::current_num_threads()
    );
    println!(
        "frame       min {:.3} ms  median {:.3} ms",
        frames[0],
        frames[frames.len() / 2]
    );
    println!(
        "stages      (minimum over frames, summed over draws) vertex {:.3} ms  setup {:.3} ms  binning {:.3} ms  raster+shading {:.3} ms",
        stages[0], stages[1], stages[2], stages[3]
    );
    println!(
        "fragments   {} shaded, {} covered",
        first.total.stats.fragments_shaded, first.total.stats.fragments_covered
    );

    // Run time against error: the same scene per vertex and per fragment.
    let with = |per_fragment: bool| {
        let mut p = prepared.clone();
        for o in &mut p.objects {
            o.per_fragment = per_fragment;
        }
        p
    };
    let (vertex_frames, _, per_vertex) = timed(&with(false))?;
    let (fragment_frames, _, per_fragment) = timed(&with(true))?;
    let image = |r: &Rendered| prism_oracle::Rgba8Image {
        width: r.framebuffer.width(),
        height: r.framebuffer.height(),
        data: r.framebuffer.to_rgba8(),
    };
    let e = prism_oracle::compare(
        &image(&per_fragment),
        &image(&per_vertex),
        &prism_oracle::Tolerance::new(Vec::new()),
    )?;
    println!("\nrun time against error (per-fragment shading is the reference)");
    println!("  shading        median ms   max diff (r,g,b)   mean diff (r,g,b)        FLIP mean");
    println!(
        "  per fragment   {:9.3}   0, 0, 0            0, 0, 0                  0",
        fragment_frames[fragment_frames.len() / 2]
    );
    let c = &e.channels;
    println!(
        "  per vertex     {:9.3}   {}, {}, {}    {:.3}, {:.3}, {:.3}    {:.5}",
        vertex_frames[vertex_frames.len() / 2],
        c.r.max,
        c.g.max,
        c.b.max,
        c.r.mean,
        c.g.mean,
        c.b.mean,
        e.flip.mean
    );
    Ok(())
}

/// `prism compare`: exit status 1 when a tolerance of the scene is exceeded.
fn compare_command(a: args::CompareArgs) -> CliResult<()> {
    let mut scene = load_scene(a.scene.as_deref())?;
    apply_overrides(&mut scene, &a.overrides)?;
    let prepared = render::prepare(&scene)?;
    warn(&prepared);
    let gpu = prism_gpu::GpuRenderer::new(a.backend)?;
    let options = prism_gpu::compare::CompareOptions {
        fill_rule: a.cpu_fill_rule,
        explain: a.explain,
        threads: a.overrides.threads.map(|t| t as usize),
    };
    let c = prism_gpu::compare::compare_scene(&prepared, &gpu, &scene.tolerance, &options)?;
    print!("{c}");
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        for path in c.write_images(dir)? {
            println!("wrote {}", path.display());
        }
    }
    if let Some(path) = &a.json {
        write_atomically(path, |tmp| std::fs::write(tmp, c.to_json()))
            .map_err(|e: std::io::Error| format!("{}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    if c.report.passed() {
        Ok(())
    } else {
        Err(format!(
            "{}: the CPU and GPU images differ beyond the scene's tolerance",
            c.scene
        )
        .into())
    }
}

/// The scene file, or the built-in one.
fn load_scene(path: Option<&Path>) -> CliResult<Scene> {
    Ok(match path {
        Some(p) => Scene::load(p)?,
        None => Scene::builtin(),
    })
}

/// Applies the command line's overrides to a scene.
pub fn apply_overrides(scene: &mut Scene, o: &Overrides) -> CliResult<()> {
    if let Some(path) = &o.mesh {
        let first = scene.objects[0].clone();
        let name = path
            .file_stem()
            .map_or("mesh".into(), |s| s.to_string_lossy().into_owned());
        scene.objects = vec![Object {
            name,
            mesh: MeshSource::Obj(path.clone()),
            model: Mat4::IDENTITY,
            opacity: 1.0,
            ..first
        }];
    }
    if let Some(path) = &o.env {
        scene.environment = if path.is_dir() {
            EnvironmentSource::Dir(path.clone())
        } else {
            EnvironmentSource::Image {
                path: path.clone(),
                layout: None,
                size: None,
            }
        };
    }
    if let Some((w, h)) = o.size {
        scene.width = w;
        scene.height = h;
    }
    let c = &mut scene.camera;
    c.eye = o.eye.unwrap_or(c.eye);
    c.target = o.target.unwrap_or(c.target);
    c.up = o.up.unwrap_or(c.up);
    c.fovy = o.fovy.unwrap_or(c.fovy);
    c.near = o.near.unwrap_or(c.near);
    c.far = o.far.unwrap_or(c.far);
    c.check()
        .map_err(|m| format!("camera (after the command line's changes): {m}"))?;
    for obj in &mut scene.objects {
        if let Some(s) = o.shader {
            obj.shader = s;
        }
        if o.eta.is_some() {
            obj.optics.eta = o.eta;
        }
        if o.eta_rgb.is_some() {
            obj.optics.eta_rgb = o.eta_rgb;
        }
        if o.fresnel_power.is_some() {
            obj.optics.fresnel_power = o.fresnel_power;
        }
        if o.per_fragment {
            obj.per_fragment = true;
        }
        if let Some(cull) = o.cull {
            obj.cull = Some(cull);
        }
    }
    let s = &mut scene.settings;
    s.seamless = o.seamless.unwrap_or(s.seamless);
    s.fill_rule = o.fill_rule.unwrap_or(s.fill_rule);
    if let Some(cull) = o.cull {
        s.cull = cull;
    }
    if let Some(t) = o.threads {
        s.threads = Some(t as usize);
    }
    if let Some(clear) = o.clear {
        scene.background.clear = clear;
        scene.background.sky = false;
    }
    Ok(())
}

fn warn(prepared: &PreparedScene) {
    for w in &prepared.warnings {
        eprintln!("prism: warning: {w}");
    }
}

/// The name of turntable frame `i` of `n`: `OUT_007.png`.
pub fn frame_path(out: &Path, i: u32, n: u32) -> PathBuf {
    let digits = (n.saturating_sub(1)).to_string().len().max(3);
    let stem = out
        .file_stem()
        .map_or("frame".into(), |s| s.to_string_lossy().into_owned());
    let ext = out
        .extension()
        .map_or("png".into(), |e| e.to_string_lossy().into_owned());
    out.with_file_name(format!("{stem}_{i:0digits$}.{ext}"))
}

fn write_png(r: &Rendered, path: &Path) -> CliResult<()> {
    r.framebuffer
        .write_png(path)
        .map_err(|e| format!("cannot write {}: {e}", path.display()).into())
}

fn write_exr(r: &Rendered, path: &Path) -> CliResult<()> {
    let fb = &r.framebuffer;
    let image =
        image::Rgba32FImage::from_raw(fb.width(), fb.height(), fb.to_rgba32f()).ok_or("framebuffer size mismatch")?;
    write_atomically(path, |tmp| image.save_with_format(tmp, image::ImageFormat::OpenExr))
        .map_err(|e: image::ImageError| format!("cannot write {}: {e}", path.display()).into())
}

fn render_command(a: RenderArgs) -> CliResult<()> {
    let mut scene = load_scene(a.scene.as_deref())?;
    apply_overrides(&mut scene, &a.overrides)?;
    let mut prepared = render::prepare(&scene)?;
    warn(&prepared);
    let options = RenderOptions {
        format: if a.float.is_some() {
            ColorFormat::Rgba32Float
        } else {
            ColorFormat::Rgba8Unorm
        },
        ..RenderOptions::default()
    };
    let pipeline = render::pipeline(scene.settings.threads)?;
    match a.turntable {
        None => {
            let r = render::render_with(&pipeline, &prepared, &options)?;
            write_png(&r, &a.output)?;
            if let Some(exr) = &a.float {
                write_exr(&r, exr)?;
            }
            eprintln!(
                "prism: wrote {} ({}x{}, {:.1} ms)",
                a.output.display(),
                prepared.width,
                prepared.height,
                r.elapsed.as_secs_f64() * 1e3
            );
        }
        Some(n) => {
            let bar = indicatif::ProgressBar::new(n as u64);
            bar.set_style(
                indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} frames, {eta} left")
                    .map_err(|e| e.to_string())?
                    .progress_chars("=> "),
            );
            bar.set_message("turntable");
            let camera = scene.camera;
            for i in 0..n {
                prepared.set_camera(camera.orbited(std::f32::consts::TAU * i as f32 / n as f32))?;
                let r = render::render_with(&pipeline, &prepared, &options)?;
                write_png(&r, &frame_path(&a.output, i, n))?;
                if let Some(exr) = &a.float {
                    write_exr(&r, &frame_path(exr, i, n))?;
                }
                bar.inc(1);
            }
            bar.finish();
            eprintln!(
                "prism: wrote {} .. {}",
                frame_path(&a.output, 0, n).display(),
                frame_path(&a.output, n - 1, n).display()
            );
        }
    }
    Ok(())
}

fn info_command(a: InfoArgs) -> CliResult<()> {
    let mut scene = load_scene(a.scene.as_deref())?;
    apply_overrides(&mut scene, &a.overrides)?;
    let prepared = render::prepare(&scene)?;
    warn(&prepared);
    let r = render::render_prepared(&prepared, &RenderOptions::default())?;
    print!("{}", describe(&prepared));
    print!("{}", report(&r));
    Ok(())
}

fn v3(v: glam::Vec3) -> String {
    format!("({}, {}, {})", v.x, v.y, v.z)
}

/// What a prepared scene contains, as text.
pub fn describe(p: &PreparedScene) -> String {
    let s = &p.scene;
    let mut o = String::new();
    let _ = writeln!(o, "scene       {} ({})", s.name, s.file);
    if !s.description.is_empty() {
        let _ = writeln!(o, "            {}", s.description);
    }
    let _ = writeln!(o, "size        {}x{}", p.width, p.height);
    let c = &s.camera;
    let _ = writeln!(
        o,
        "camera      eye {} target {} up {}, fovy {}°, near {}, far {}",
        v3(c.eye),
        v3(c.target),
        v3(c.up),
        c.fovy,
        c.near,
        c.far
    );
    let env = match &s.environment {
        EnvironmentSource::Procedural { size } => {
            format!("procedural default, {size}x{size} per face")
        }
        EnvironmentSource::Dir(d) => format!(
            "{} ({}x{} per face)",
            d.display(),
            p.environment.size(),
            p.environment.size()
        ),
        EnvironmentSource::Faces(f) => format!(
            "{} ... ({}x{} per face)",
            f[0].display(),
            p.environment.size(),
            p.environment.size()
        ),
        EnvironmentSource::Image { path, layout, .. } => format!(
            "{} ({}, {}x{} per face)",
            path.display(),
            layout.map_or("layout from its aspect ratio", |l| l.name()),
            p.environment.size(),
            p.environment.size()
        ),
    };
    let _ = writeln!(o, "environment {env}");
    let bg = if s.background.sky {
        "sky box (the environment along each eye-space ray)".to_string()
    } else {
        format!("clear {}", s.background.clear)
    };
    let _ = writeln!(o, "background  {bg}");
    let st = &s.settings;
    let threads = st.threads.map_or("default".to_string(), |t| t.to_string());
    let _ = writeln!(
        o,
        "pipeline    fill rule {:?}, seamless {}, filter {:?}, cull {:?}, depth test {}, blend {:?}, threads {threads}",
        st.fill_rule, st.seamless, st.filter, st.cull, st.depth_test, st.blend
    );
    let _ = writeln!(o, "lights      {}", s.lights.len());
    for (i, l) in s.lights.iter().enumerate() {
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
        let _ = writeln!(o, "  {}. {what}, colour {}", i + 1, v3(l.color));
    }
    let _ = writeln!(o, "objects     {} (in draw order)", p.objects.len());
    for obj in &p.objects {
        let params = match &obj.shader {
            PreparedShader::Fresnel(f) => {
                format!("Eta {:.4}, FresnelPower {}", f.eta, f.fresnel_power)
            }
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
        };
        let mesh = match &s.objects[obj.index].mesh {
            MeshSource::Obj(path) => path.display().to_string(),
            other => format!("{other:?}"),
        };
        let _ = writeln!(
            o,
            "  {}. {}: {mesh}, {} triangles; {} ({}), {params}; {}",
            obj.index + 1,
            obj.name,
            obj.mesh.triangle_count(),
            obj.shader.name(),
            if obj.per_fragment { "per fragment" } else { "per vertex" },
            if obj.translucent {
                format!("translucent (opacity {})", obj.opacity)
            } else {
                "opaque".into()
            }
        );
    }
    let checks: Vec<String> = s
        .tolerance
        .checks
        .iter()
        .map(|c| format!("{c} <= {}", c.allowed() as f32))
        .collect();
    let _ = writeln!(
        o,
        "tolerance   {} (CPU vs GPU)",
        if checks.is_empty() {
            "none".into()
        } else {
            checks.join(", ")
        }
    );
    o
}

/// The pipeline's counts and times per stage for one rendered frame, as text.
pub fn report(r: &Rendered) -> String {
    let mut o = String::new();
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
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

/// The index table with critical angles (from the material into air) and the normal-incidence
/// reflectance against air.
pub fn materials_table() -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{:<20} {:>8} {:>12} {:>16} {:>14}",
        "material", "n", "eta (air/n)", "critical angle", "R0 vs air"
    );
    for m in MATERIALS {
        let critical = match critical_angle(m.index, AIR.index) {
            Some(a) => format!("{:.2}°", a.to_degrees()),
            None => "none".to_string(),
        };
        let r0 = normal_incidence_reflectance(AIR.index, m.index);
        let _ = writeln!(
            o,
            "{:<20} {:>8.4} {:>12.4} {:>16} {:>13.4}%",
            m.name,
            m.index,
            AIR.index / m.index,
            critical,
            r0 * 100.0
        );
    }
    let _ = writeln!(
        o,
        "\ncritical angle: light inside the material meeting air beyond it is totally reflected;"
    );
    let _ = writeln!(
        o,
        "\"none\" where the material is not denser than air. R0 = ((n_air - n)/(n_air + n))²."
    );
    o
}
