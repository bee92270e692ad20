//! Perspective-correct against affine interpolation, side by side: a checkered floor drawn
//! twice, each half of the image a viewport. On the left the texture coordinates are
//! interpolated as GL interpolates every varying, perspective-correct (planes of `V/w`); on the
//! right affinely in screen space (GLSL's `noperspective`), so the checks bend along each
//! triangle's diagonal.
//!
//! The affine half uses the same pipeline: it hands the interpolator `uv·w` and multiplies the
//! result by `gl_FragCoord.w` (= 1/w, itself affine in screen space), which cancels the
//! perspective division: `Σλᵢ(uᵢwᵢ)/wᵢ / Σλᵢ/wᵢ · Σλᵢ/wᵢ = Σλᵢuᵢ`.
//!
//! `cargo run --release --example perspective [OUT.png]` (docs/examples.md).

mod common;

use glam::{Mat4, Vec3, Vec4};
use prism::state::Viewport;
use prism::{ColorFormat, Draw, FragmentIn, Framebuffer, Pipeline, State};

/// A corner of the floor: its position and texture coordinates.
#[derive(Clone, Copy)]
struct Corner {
    position: Vec3,
    uv: [f32; 2],
}

/// Eight checks a side: black or white by the parity of the cell.
fn checker(u: f32, v: f32) -> Vec4 {
    let odd = ((u * 8.0).floor() + (v * 8.0).floor()).rem_euclid(2.0) == 1.0;
    if odd {
        Vec4::new(0.9, 0.9, 0.9, 1.0)
    } else {
        Vec4::new(0.15, 0.15, 0.3, 1.0)
    }
}

fn render() -> Framebuffer {
    let floor = [
        (-3.0, -1.0, 0.0, 0.0),
        (3.0, -1.0, 1.0, 0.0),
        (3.0, -12.0, 1.0, 1.0),
        (-3.0, -12.0, 0.0, 1.0),
    ]
    .map(|(x, z, u, v)| Corner {
        position: Vec3::new(x, -1.0, z),
        uv: [u, v],
    });
    let indices = [0, 1, 2, 0, 2, 3];
    let mvp = Mat4::perspective_rh_gl(60f32.to_radians(), 1.0, 0.5, 20.0);
    let mut fb = Framebuffer::new(512, 256, ColorFormat::Rgba8Unorm).expect("a small framebuffer");
    fb.clear_color(Vec4::new(0.55, 0.7, 0.9, 1.0));
    let pipeline = Pipeline::new();
    let half = |x| State {
        viewport: Some(Viewport {
            x,
            y: 0,
            width: 256,
            height: 256,
        }),
        ..State::default()
    };
    let clip = |c: &Corner| mvp * c.position.extend(1.0);

    // Left: perspective-correct, as GL does by default.
    let correct = Draw::new(
        &floor,
        &indices,
        |c: &Corner| (clip(c), Vec3::new(c.uv[0], c.uv[1], 0.0)),
        |_, uv: &Vec3| checker(uv.x, uv.y),
    );
    pipeline.draw(&mut fb, &half(0), &correct).expect("a valid draw");

    // Right: affine, `uv·w` interpolated then multiplied by gl_FragCoord.w.
    let affine = Draw::new(
        &floor,
        &indices,
        |c: &Corner| {
            let p = clip(c);
            (p, Vec3::new(c.uv[0] * p.w, c.uv[1] * p.w, 0.0))
        },
        |f: &FragmentIn, uvw: &Vec3| checker(uvw.x * f.frag_coord.w, uvw.y * f.frag_coord.w),
    );
    pipeline.draw(&mut fb, &half(256), &affine).expect("a valid draw");
    fb
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    common::write(&render().to_image(), &common::output("perspective"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_its_picture() {
        let fb = render();
        common::assert_is_the_picture(&fb.to_image(), "perspective");
        // The two halves agree on the floor's outline but not inside it.
        let (mut floor, mut differ) = (0, 0);
        for y in 0..256 {
            for x in 0..256 {
                let (l, r) = (fb.color_at(x, y), fb.color_at(x + 256, y));
                let sky = |c: Vec4| (c.z - 0.9).abs() < 0.01 && (c.x - 0.55).abs() < 0.01;
                assert_eq!(sky(l), sky(r), "({x}, {y}): the outlines differ");
                if !sky(l) {
                    floor += 1;
                    differ += usize::from(l != r);
                }
            }
        }
        assert!(
            floor > 10_000 && differ * 5 > floor,
            "{differ} of {floor} floor pixels differ"
        );
    }
}
