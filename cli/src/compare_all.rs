//! `prism compare --all [DIR]`: every scene of a folder (the lecture's, `assets/scenes`, by
//! default) against every peer (wgpu on Vulkan and GL, the slides' GLSL), as one Markdown
//! table: under every texture arithmetic model with the peer's interpolation, then under the
//! peer's texture model with prism's own (`exact`) interpolation. The models that `compare`
//! picks for the peer are starred; a peer that cannot open, or cannot draw a scene as written,
//! gets one row saying why.

use prism_shaders::arithmetic::VertexArithmetic;
use std::path::{Path, PathBuf};

use prism::state::Interpolation;
use prism::texture::FilterModel;
use prism_glsl::GlslRenderer;
use prism_gpu::compare::{CompareOptions, Peer, SceneComparison, compare_with_peer};

use crate::CliResult;
use crate::args::CompareArgs;
use crate::compare::{GlslPeer, options};
use crate::scene_input::load_prepared;

/// The folder `--all` reads when none is given.
const LECTURE_SCENES: &str = "assets/scenes";

/// `prism compare --all`: the table on standard output.
pub fn compare_all_command(a: &CompareArgs) -> CliResult<()> {
    let dir = a.scene.clone().unwrap_or_else(|| PathBuf::from(LECTURE_SCENES));
    let scenes = scene_files(&dir)?;
    let peers = peers();
    println!(
        "| scene | peer | CPU texture · interpolation · vertex | identical | max r,g,b | mean (largest) | coverage mismatches | other triangle |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for path in &scenes {
        let prepared = load_prepared(Some(path), &a.overrides)?;
        let name = path
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        for (peer_name, peer) in &peers {
            let peer = match peer {
                Ok(peer) => peer.as_ref(),
                Err(why) => {
                    println!("| {name} | {peer_name} | — | not available: {why} | | | | |");
                    continue;
                }
            };
            let matched = peer.filter_model(peer.seamless(prepared.seamless));
            let (own, own_vertex) = (peer.interpolation(), peer.vertex_arithmetic());
            let models = FilterModel::ALL.into_iter().map(|m| (m, own, own_vertex));
            // Then prism's own arithmetic of setup, interpolation and vertex stage.
            let exact = (matched, Interpolation::Exact, VertexArithmetic::Exact);
            for (model, interpolation, vertex) in models.chain([exact]) {
                let options = CompareOptions {
                    explain: 0,
                    filter_model: Some(model),
                    interpolation: Some(interpolation),
                    vertex_arithmetic: Some(vertex),
                    ..options(a)
                };
                let stars = (model == matched, interpolation == own, vertex == own_vertex);
                match compare_with_peer(&prepared, peer, &prepared.scene.tolerance, &options) {
                    Ok(c) => println!("{}", row(&name, peer_name, (model, interpolation, vertex), stars, &c)),
                    Err(e) => {
                        println!("| {name} | {peer_name} | — | not drawn: {e} | | | | |");
                        break;
                    }
                }
            }
        }
    }
    Ok(())
}

/// One table row.
fn row(
    scene: &str,
    peer: &str,
    (model, interpolation, vertex): (FilterModel, Interpolation, VertexArithmetic),
    matched: (bool, bool, bool),
    c: &SceneComparison,
) -> String {
    let r = &c.report;
    let ch = &r.channels;
    let star = |m: bool| if m { " *" } else { "" };
    let coverage = r.coverage.as_ref();
    let mismatches = coverage.map_or("—".to_owned(), |s| s.mismatches.to_string());
    let triangles = coverage
        .and_then(|s| s.triangles.as_ref())
        .map_or("—".to_owned(), |t| t.different.to_string());
    format!(
        "| {scene} | {peer} | {}{} · {}{} · {}{} | {:.2} % | {},{},{} | {:.4} | {mismatches} | {triangles} |",
        model.name(),
        star(matched.0),
        interpolation.name(),
        star(matched.1),
        vertex.name(),
        star(matched.2),
        100.0 * r.identical_fraction,
        ch.r.max,
        ch.g.max,
        ch.b.max,
        ch.max_mean(),
    )
}

/// The `.toml` files of `dir`, sorted; an error naming `dir` when there are none.
fn scene_files(dir: &Path) -> CliResult<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut scenes: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    scenes.sort();
    if scenes.is_empty() {
        return Err(format!("{}: no scene files (*.toml) to compare", dir.display()).into());
    }
    Ok(scenes)
}

/// A peer by name, or why it did not open.
type NamedPeer = (&'static str, Result<Box<dyn Peer>, String>);

/// Every peer, opened once: wgpu on Vulkan and on GL, and the GLSL backend; the reason where
/// one does not open.
fn peers() -> Vec<NamedPeer> {
    let wgpu = |backend| {
        prism_gpu::GpuRenderer::new(backend)
            .map(|r| Box::new(r) as Box<dyn Peer>)
            .map_err(|e| e.to_string())
    };
    let glsl = GlslRenderer::new()
        .map(|r| Box::new(GlslPeer(r)) as Box<dyn Peer>)
        .map_err(|e| e.to_string());
    vec![
        ("vulkan", wgpu(prism_gpu::Backend::Vulkan)),
        ("gl", wgpu(prism_gpu::Backend::Gl)),
        ("glsl", glsl),
    ]
}
