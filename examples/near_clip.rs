//! Clipping through the near plane: a floor that runs from behind the eye to the horizon. Its
//! corners behind the eye have `w < 0`; dividing by `w` there would fling them to the other side
//! of the screen, so the pipeline cuts each triangle at the near plane first (in f64, GL §13.7)
//! and draws only the part in front. The picture is the same as a floor that starts at the near
//! plane, drawn without any clipping.
//!
//! `cargo run --release --example near_clip [OUT.png]` (docs/examples.md).

mod common;

use glam::{Mat4, Vec3, Vec4};
use prism::{ColorFormat, Draw, DrawReport, Framebuffer, Pipeline, State};

/// The near plane's distance.
const NEAR: f32 = 0.5;

/// A floor at `y = -1` from `z = z0` to `z = -30`, checkered in metres.
fn floor(z0: f32) -> [Vec3; 4] {
    [
        Vec3::new(-8.0, -1.0, z0),
        Vec3::new(8.0, -1.0, z0),
        Vec3::new(8.0, -1.0, -30.0),
        Vec3::new(-8.0, -1.0, -30.0),
    ]
}

/// Draws the floor from `z0`; the report says what clipping did.
fn render(z0: f32) -> (Framebuffer, DrawReport) {
    let mvp = Mat4::perspective_rh_gl(70f32.to_radians(), 1.5, NEAR, 50.0);
    let corners = floor(z0);
    let mut fb = Framebuffer::new(384, 256, ColorFormat::Rgba8Unorm).expect("a small framebuffer");
    fb.clear_color(Vec4::new(0.55, 0.7, 0.9, 1.0));
    let draw = Draw::new(
        &corners,
        &[0, 1, 2, 0, 2, 3],
        |p: &Vec3| (mvp * p.extend(1.0), *p), // the varying: the floor point itself
        |_, p: &Vec3| {
            let odd = (p.x.floor() + p.z.floor()).rem_euclid(2.0) == 1.0;
            if odd {
                Vec4::new(0.85, 0.85, 0.8, 1.0)
            } else {
                Vec4::new(0.3, 0.2, 0.15, 1.0)
            }
        },
    );
    let report = Pipeline::new()
        .draw(&mut fb, &State::default(), &draw)
        .expect("a valid draw");
    (fb, report)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (fb, report) = render(5.0);
    let s = report.stats;
    println!(
        "{} triangles in, {} cut by clipping into {} pieces, {} fragments written",
        s.triangles_in, s.triangles_clipped, s.clip_pieces, s.fragments_written
    );
    common::write(&fb.to_image(), &common::output("near-clip"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_draws_the_part_in_front_of_the_near_plane() {
        let (fb, report) = render(5.0);
        common::assert_is_the_picture(&fb.to_image(), "near-clip");
        assert_eq!(report.stats.triangles_clipped, 2, "both triangles reach behind the eye");
        assert!(report.stats.clip_pieces >= 2);
        // The floor cut by hand at the near plane, which needs no clipping, covers the same
        // pixels; colours differ only where the interpolated point rounds across a check's edge.
        let (cut, cut_report) = render(-NEAR);
        assert_eq!(cut_report.stats.triangles_clipped, 0);
        let (a, b) = (fb.to_rgba8(), cut.to_rgba8());
        let sky = |p: &[u8]| p == [140, 179, 230, 255];
        let mut differ = 0;
        for (p, q) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
            assert_eq!(sky(p), sky(q), "coverage differs");
            differ += usize::from(p != q);
        }
        assert!(differ < a.len() / 4 / 1000, "{differ} pixels differ");
    }
}
