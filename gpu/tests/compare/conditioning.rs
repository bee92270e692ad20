//! The conditioning `compare` gives each explained pixel, against a peer that is prism itself
//! with every vertex's varyings one ulp up ([`State::varyings_ulps`]): no GPU is opened.
//!
//! [`State::varyings_ulps`]: prism::state::State::varyings_ulps

use prism::ColorFormat;
use prism::state::{BlendArithmetic, FillRule, Interpolation};
use prism::texture::FilterModel;
use prism_gpu::compare::{CompareOptions, CompareSceneError, Peer, compare_with_peer};
use prism_oracle::{CoverageImage, Rgba8Image, Tolerance};
use prism_scene::Scene;
use prism_scene::render::{PreparedScene, RenderOptions, prepare, render_with};

/// prism's own pipeline, every vertex's varyings moved `ulps` ulps.
struct Nudged {
    ulps: i32,
}

impl Peer for Nudged {
    fn name(&self) -> &'static str {
        "prism, nudged"
    }
    fn adapter_info(&self) -> String {
        format!("prism's CPU pipeline, varyings {} ulp", self.ulps)
    }
    fn fill_rule(&self) -> FillRule {
        FillRule::Vulkan
    }
    fn seamless(&self, scene_seamless: bool) -> bool {
        scene_seamless
    }
    fn filter_model(&self, _: bool) -> FilterModel {
        FilterModel::Exact
    }
    fn blend_arithmetic(&self) -> BlendArithmetic {
        BlendArithmetic::Float
    }
    fn interpolation(&self) -> Interpolation {
        Interpolation::Exact
    }
    fn render(&self, p: &PreparedScene) -> Result<(Rgba8Image, CoverageImage), CompareSceneError> {
        let mut p = p.clone();
        for state in p.states_mut() {
            state.varyings_ulps = self.ulps;
        }
        let pipeline = prism_scene::render::pipeline(None).map_err(CompareSceneError::Render)?;
        let options = RenderOptions {
            format: ColorFormat::Rgba8Unorm,
            coverage: true,
            ..RenderOptions::default()
        };
        let frame = render_with(&pipeline, &p, &options).map_err(CompareSceneError::Render)?;
        Ok(frame.oracle_images())
    }
}

/// Every pixel the nudged peer draws differently is explained as moving by exactly that
/// difference one ulp up, and called ill-conditioned; the Fresnel torus's silhouette has such
/// pixels.
#[test]
fn a_pixel_the_vertex_stages_last_bit_moves_is_called_ill_conditioned() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenes/fresnel.toml");
    let mut scene = Scene::load(std::path::Path::new(path)).unwrap_or_else(|e| panic!("{e}"));
    (scene.width, scene.height) = (256, 256);
    let prepared = prepare(&scene).unwrap_or_else(|e| panic!("{e}"));
    let options = CompareOptions {
        explain: 4,
        ..CompareOptions::default()
    };
    let c = compare_with_peer(&prepared, &Nudged { ulps: 1 }, &Tolerance::exact(), &options)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(!c.explanations.is_empty(), "one ulp moved no pixel:\n{c}");
    for e in &c.explanations {
        let apart = e.cpu.iter().zip(e.gpu).map(|(&a, b)| a.abs_diff(b)).max().unwrap();
        assert_eq!(e.conditioning[0], apart, "{e}");
        let text = e.conditioning_text();
        assert!(text.contains(": ill-conditioned"), "{text}");
    }
    // Against itself one ulp down, the same pixels move by the down figure.
    let c = compare_with_peer(&prepared, &Nudged { ulps: -1 }, &Tolerance::exact(), &options)
        .unwrap_or_else(|e| panic!("{e}"));
    for e in &c.explanations {
        let apart = e.cpu.iter().zip(e.gpu).map(|(&a, b)| a.abs_diff(b)).max().unwrap();
        assert_eq!(e.conditioning[1], apart, "{e}");
    }
}
