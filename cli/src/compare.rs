//! `prism compare`: the scene rendered on the CPU and on wgpu (lavapipe or llvmpipe without a
//! GPU), the report printed with the worst pixels explained stage by stage, and the images and
//! JSON report written when asked (docs/oracle.md). Exit status 1 when a tolerance of the scene
//! is exceeded.

use std::path::Path;

use prism::output::write_atomically;
use prism_gpu::compare::{CompareOptions, SceneComparison, compare_scene};

use crate::CliResult;
use crate::args::CompareArgs;
use crate::scene_input::load_prepared;

/// `prism compare`: exit status 1 when a tolerance of the scene is exceeded.
pub fn compare_command(a: CompareArgs) -> CliResult<()> {
    let prepared = load_prepared(a.scene.as_deref(), &a.overrides)?;
    let gpu = prism_gpu::GpuRenderer::new(a.backend)?;
    let options = CompareOptions {
        fill_rule: a.cpu_fill_rule,
        explain: a.explain as usize,
        threads: a.overrides.threads.map(|t| t as usize),
        filter_model: a.overrides.filter_model,
    };
    let c = compare_scene(&prepared, &gpu, &prepared.scene.tolerance, &options)?;
    print!("{c}");
    if let Some(dir) = &a.out {
        write_images(&c, dir)?;
    }
    if let Some(path) = &a.json {
        write_json(&c, path)?;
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

/// `--out DIR`: the CPU, GPU and difference images, into `DIR` (created if missing).
fn write_images(c: &SceneComparison, dir: &Path) -> CliResult<()> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for path in c.write_images(dir)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// `--json REPORT.json`: the report as JSON, written atomically.
fn write_json(c: &SceneComparison, path: &Path) -> CliResult<()> {
    write_atomically(path, |tmp| std::fs::write(tmp, c.to_json()))
        .map_err(|e: std::io::Error| format!("{}: {e}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}
