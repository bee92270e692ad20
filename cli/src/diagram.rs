//! `prism diagram NAME`: one of the lecture's figures to PNG, drawn by `prism-figures` from the
//! shaders' optics (docs/figures.md). `pipeline` renders a scene once (the built-in chromatic
//! scene when `--scene` is left out) and annotates the stages with that frame's counts. The PNG
//! is written atomically.

use std::path::PathBuf;

use prism::output::write_atomically;
use prism::stats::DrawStats;
use prism_figures::{Diagram, Options, PipelineCounts};
use prism_scene::render::{self, RenderOptions};

use crate::CliResult;
use crate::args::{DiagramArgs, Overrides};
use crate::scene_input::load_prepared;

/// `prism diagram`: the figure named, to `-o` (default `NAME.png`).
pub fn diagram_command(a: DiagramArgs) -> CliResult<()> {
    let diagram: Diagram = a.name.parse()?;
    check_applies(diagram, &a)?;
    let defaults = Options::default();
    let mut options = Options {
        from: a.from.unwrap_or(defaults.from),
        to: a.to.unwrap_or(defaults.to),
        angle_deg: a.angle.unwrap_or(defaults.angle_deg),
        material: a.material,
        counts: PipelineCounts::default(),
    };
    if diagram == Diagram::Pipeline {
        options.counts = frame_counts(a.scene.as_deref())?;
    }
    let figure = prism_figures::draw(diagram, &options);
    let png = figure
        .canvas
        .png()
        .map_err(|e| format!("cannot encode {diagram}: {e}"))?;
    let out = a.output.unwrap_or_else(|| PathBuf::from(format!("{diagram}.png")));
    write_atomically(&out, |tmp| std::fs::write(tmp, &png))
        .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    eprintln!(
        "prism: wrote {} ({diagram}, {}x{})",
        out.display(),
        figure.canvas.width(),
        figure.canvas.height()
    );
    Ok(())
}

/// Each option names the figures it draws for; given to another, it is an error.
fn check_applies(d: Diagram, a: &DiagramArgs) -> Result<(), String> {
    use Diagram::*;
    let options: [(&str, bool, &[Diagram]); 5] = [
        ("--from", a.from.is_some(), &[Snell, RefractionVector, Fresnel]),
        ("--to", a.to.is_some(), &[Snell, RefractionVector]),
        ("--angle", a.angle.is_some(), &[Snell, RefractionVector]),
        ("--material", a.material.is_some(), &[Fresnel]),
        ("--scene", a.scene.is_some(), &[Pipeline]),
    ];
    for (option, given, figures) in options {
        if given && !figures.contains(&d) {
            let names: Vec<&str> = figures.iter().map(|f| f.name()).collect();
            return Err(format!(
                "command line: {option} does not apply to {d} (only to {})",
                names.join(", ")
            ));
        }
    }
    Ok(())
}

/// One frame of the scene rendered, its counts summed over the draws.
fn frame_counts(scene: Option<&std::path::Path>) -> CliResult<PipelineCounts> {
    let prepared = load_prepared(scene, &Overrides::default())?;
    let r = render::render_prepared(&prepared, &RenderOptions::default())?;
    let s: DrawStats = r.total.stats;
    Ok(PipelineCounts {
        scene: prepared.scene.name.clone(),
        size: (prepared.width, prepared.height),
        draws: r.draws.len() as u64,
        vertices_shaded: s.vertices_shaded,
        triangles_in: s.triangles_in,
        indices_ignored: s.indices_ignored,
        triangles_nonfinite: s.triangles_nonfinite,
        triangles_outside: s.triangles_outside,
        triangles_clipped: s.triangles_clipped,
        clip_pieces: s.clip_pieces,
        triangles_zero_area: s.triangles_zero_area,
        triangles_culled: s.triangles_culled,
        triangles_no_pixels: s.triangles_no_pixels,
        triangles_rasterized: s.triangles_rasterized,
        fragments_covered: s.fragments_covered,
        fragments_depth_failed: s.fragments_depth_failed,
        fragments_shaded: s.fragments_shaded,
        fragments_discarded: s.fragments_discarded,
        fragments_written: s.fragments_written,
    })
}
