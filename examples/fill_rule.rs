//! The fill rule on a fan: twelve triangles around one centre, each its own colour, drawn with
//! additive blending so that a pixel shaded twice would show as the sum of two colours (and
//! alpha, which counts the hits, twice as high). The centre and the spokes along the
//! axes pass exactly through pixel centres; the top-left rule gives each such pixel to exactly
//! one triangle, so every pixel of the fan is shaded once: no gap, no double hit.
//!
//! `cargo run --release --example fill_rule [OUT.png]` (docs/examples.md); the picture is the
//! 64×64 framebuffer enlarged 4 times.

mod common;

use glam::Vec4;
use prism::state::{BlendState, DepthState};
use prism::{ColorFormat, Draw, FragmentIn, Framebuffer, Pipeline, State};

/// The framebuffer's side, and the fan's centre and radius in pixels.
const SIDE: u32 = 64;
const CENTRE: (f64, f64) = (32.5, 32.5);
const RADIUS: f64 = 27.3;
const SPOKES: usize = 12;

/// Window pixel `(x, y)` to clip space (`w = 1`).
fn clip((x, y): (f64, f64)) -> Vec4 {
    let n = |v: f64| (v / f64::from(SIDE) * 2.0 - 1.0) as f32;
    Vec4::new(n(x), n(y), 0.0, 1.0)
}

/// The fan's corners, the centre first; spoke `k` at `k·30°`.
fn corners() -> Vec<(f64, f64)> {
    let mut c = vec![CENTRE];
    c.extend((0..SPOKES).map(|k| {
        let a = (k as f64 * 30.0).to_radians();
        (CENTRE.0 + RADIUS * a.cos(), CENTRE.1 + RADIUS * a.sin())
    }));
    c
}

fn render() -> Framebuffer {
    let positions: Vec<Vec4> = corners().into_iter().map(clip).collect();
    let indices: Vec<u32> = (0..SPOKES as u32)
        .flat_map(|k| [0, k + 1, (k + 1) % SPOKES as u32 + 1])
        .collect();
    let mut fb = Framebuffer::new(SIDE, SIDE, ColorFormat::Rgba8Unorm).expect("a small framebuffer");
    fb.clear_color(Vec4::ZERO);
    // Every fragment adds its triangle's colour and 0.4 to alpha: one hit is 0.4, two would be 0.8.
    let state = State {
        depth: DepthState::DISABLED,
        blend: Some(BlendState::ADDITIVE),
        ..State::default()
    };
    let draw = Draw::new(
        &positions,
        &indices,
        |p: &Vec4| (*p, ()),
        |f: &FragmentIn, _: &()| {
            let hue = f.primitive_id as f32 / SPOKES as f32 * std::f32::consts::TAU;
            let c = |phase: f32| 0.3 + 0.25 * (hue + phase).cos();
            Vec4::new(c(0.0), c(2.1), c(4.2), 0.4)
        },
    );
    Pipeline::new().draw(&mut fb, &state, &draw).expect("a valid draw");
    fb
}

/// How many pixels were shaded once, and how many more than once.
fn hits(fb: &Framebuffer) -> (usize, usize) {
    let (mut once, mut more) = (0, 0);
    for y in 0..SIDE {
        for x in 0..SIDE {
            let hits = fb.color_at(x, y).w;
            once += usize::from((hits - 0.4).abs() < 0.01);
            more += usize::from(hits > 0.5);
        }
    }
    (once, more)
}

/// The framebuffer enlarged 4 times, opaque (alpha holds the hit count).
fn picture(fb: &Framebuffer) -> image::RgbaImage {
    let mut image = common::enlarged(&fb.to_image(), 4);
    image.pixels_mut().for_each(|p| p.0[3] = 255);
    image
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fb = render();
    let (once, more) = hits(&fb);
    println!("{once} pixels shaded once, {more} shaded more than once");
    common::write(&picture(&fb), &common::output("fill-rule"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_pixel_of_the_fan_is_shaded_once() {
        let fb = render();
        common::assert_is_the_picture(&picture(&fb), "fill-rule");
        // The pixels whose centres lie inside the fan's outline (none lies on it), in f64.
        let outline = corners()[1..].to_vec();
        let side = |p: (f64, f64), k: usize| {
            let (a, b) = (outline[k], outline[(k + 1) % SPOKES]);
            (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0)
        };
        let mut inside = 0;
        for y in 0..SIDE {
            for x in 0..SIDE {
                let p = (f64::from(x) + 0.5, f64::from(y) + 0.5);
                let s: Vec<f64> = (0..SPOKES).map(|k| side(p, k)).collect();
                assert!(s.iter().all(|v| v.abs() > 1e-9), "({x}, {y}) is on the outline");
                inside += usize::from(s.iter().all(|&v| v > 0.0));
            }
        }
        assert_eq!(hits(&fb), (inside, 0));
        // The spokes along the axes run through pixel centres (row 32 and column 32, centres at
        // 32.5): the rule gave each of those pixels to one of the two triangles beside it.
        for k in 1..27 {
            for (x, y) in [(32 + k, 32), (32 - k, 32), (32, 32 + k), (32, 32 - k)] {
                assert!((fb.color_at(x, y).w - 0.4).abs() < 0.01, "({x}, {y})");
            }
        }
    }
}
