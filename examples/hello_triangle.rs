//! Hello, triangle: one draw, two closures. The vertex closure returns `gl_Position` and the
//! varyings (here a colour per corner); the pipeline clips, sets up, rasterizes and interpolates;
//! the fragment closure returns the colour of each pixel the triangle covers.
//!
//! `cargo run --release --example hello_triangle [OUT.png]` (docs/examples.md).

mod common;

use glam::{Vec3, Vec4};
use prism::{ColorFormat, Draw, DrawReport, Framebuffer, Pipeline, State};

/// A corner: a position already in clip space (`w = 1`: no perspective) and a colour.
struct Corner {
    position: Vec4,
    color: Vec3,
}

fn render() -> (Framebuffer, DrawReport) {
    let corners = [
        Corner {
            position: Vec4::new(-0.8, -0.7, 0.0, 1.0),
            color: Vec3::new(1.0, 0.0, 0.0),
        },
        Corner {
            position: Vec4::new(0.8, -0.7, 0.0, 1.0),
            color: Vec3::new(0.0, 1.0, 0.0),
        },
        Corner {
            position: Vec4::new(0.0, 0.8, 0.0, 1.0),
            color: Vec3::new(0.0, 0.0, 1.0),
        },
    ];
    let mut fb = Framebuffer::new(256, 256, ColorFormat::Rgba8Unorm).expect("a small framebuffer");
    fb.clear_color(Vec4::new(0.1, 0.1, 0.1, 1.0));
    let draw = Draw::new(
        &corners,
        &[0, 1, 2],
        |c: &Corner| (c.position, c.color), // the vertex shader: gl_Position and a varying
        |_, color: &Vec3| color.extend(1.0), // the fragment shader: the interpolated colour
    );
    let report = Pipeline::new()
        .draw(&mut fb, &State::default(), &draw)
        .expect("a valid draw");
    (fb, report)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (fb, report) = render();
    let s = report.stats;
    println!(
        "{} vertices shaded, {} triangle rasterized, {} fragments written",
        s.vertices_shaded, s.triangles_rasterized, s.fragments_written
    );
    common::write(&fb.to_image(), &common::output("hello-triangle"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_its_picture() {
        let (fb, report) = render();
        common::assert_is_the_picture(&fb.to_image(), "hello-triangle");
        // The triangle's area in pixels: half of 1.6 × 1.5 in NDC, at 128 pixels per NDC unit.
        let area = 0.5 * (1.6 * 128.0) * (1.5 * 128.0);
        let written = report.stats.fragments_written as f64;
        assert!((written - area).abs() < 256.0, "{written} pixels for an area of {area}");
        // The corners' colours interpolate to a sum of 1 in every pixel (barycentrics add to 1).
        let c = fb.color_at(128, 90);
        assert!((c.x + c.y + c.z - 1.0).abs() < 3.0 / 255.0, "{c}");
    }
}
