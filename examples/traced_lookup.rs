//! A cube-map lookup traced: a mirror sphere in the default environment, and one pixel followed
//! through the pipeline (`Pipeline::draw_traced`): each fragment that reached it (nothing is
//! culled, so the far side of the sphere and then the near side), the triangle, its
//! barycentrics, the interpolated varyings, the depth test; then the shader's lookup by hand: the reflected
//! direction, the face GL's table picks, `s, t`, the 2×2 texels and their bilinear weights, and
//! the filtered colour, which is the colour the pixel got.
//!
//! `cargo run --release --example traced_lookup [OUT.png]` (docs/examples.md); the traced pixel
//! is marked in the picture.

mod common;

use glam::{Mat4, Vec3, Vec4};
use prism::mesh::{Mesh, Vertex};
use prism::texture::environment::default_environment;
use prism::texture::{CubeMap, CubeSampler, Filter, TexelLocation};
use prism::trace::FragmentRecord;
use prism::{ColorFormat, Draw, Framebuffer, Pipeline, State};
use prism_shaders::glsl::{SamplerCube, normalize, reflect};

/// The traced pixel, in window coordinates (origin lower left).
const PIXEL: (u32, u32) = (150, 150);

/// Eye-space position and normal, the varyings of the mirror.
type Surface = (Vec3, Vec3);

/// The mirror's reflected direction at a fragment (eye space, as the environment is fixed to
/// the eye here).
fn reflected((position, normal): &Surface) -> Vec3 {
    reflect(normalize(*position), normalize(*normal))
}

/// The frame, and the traced pixel's fragments.
fn render(map: &CubeMap) -> (Framebuffer, Vec<FragmentRecord<Surface>>) {
    let sphere = Mesh::uv_sphere(1.0, 24, 48);
    let model_view = Mat4::from_translation(Vec3::new(0.0, 0.0, -3.0));
    let projection = Mat4::perspective_rh_gl(45f32.to_radians(), 1.0, 0.1, 10.0);
    let env = CubeSampler::new(map, Filter::Linear, true);
    let mut fb = Framebuffer::new(256, 256, ColorFormat::Rgba8Unorm).expect("a small framebuffer");
    fb.clear_color(Vec4::new(0.0, 0.0, 0.0, 1.0));
    let draw = Draw::new(
        &sphere.vertices,
        &sphere.indices,
        |v: &Vertex| {
            let eye = model_view * v.position.extend(1.0);
            (
                projection * eye,
                (eye.truncate(), model_view.transform_vector3(v.normal)),
            )
        },
        |_, s: &Surface| env.texture(reflected(s)),
    );
    let (_, trace) = Pipeline::new()
        .draw_traced(&mut fb, &State::default(), &draw, PIXEL)
        .expect("a valid draw");
    (fb, trace.fragments)
}

/// The lookup by hand: where the direction lands and the four texels' bilinear blend, lerped
/// across `s` then `t`.
fn by_hand(map: &CubeMap, at: &TexelLocation) -> ([Vec4; 4], Vec4) {
    let texel = |di: i32, dj: i32| {
        map.texel(at.face, (at.i0 + di) as u32, (at.j0 + dj) as u32)
            .expect("inside the face")
    };
    let quad = [texel(0, 0), texel(1, 0), texel(0, 1), texel(1, 1)];
    let top = quad[0].lerp(quad[1], at.alpha);
    let bottom = quad[2].lerp(quad[3], at.alpha);
    (quad, top.lerp(bottom, at.beta))
}

/// The frame with four magenta ticks around the traced pixel.
fn picture(fb: &Framebuffer) -> image::RgbaImage {
    let mut image = fb.to_image();
    let (x, row) = (PIXEL.0, fb.height() - 1 - PIXEL.1);
    for (x, row) in [(x - 4, row), (x + 4, row), (x, row - 4), (x, row + 4)] {
        image.put_pixel(x, row, image::Rgba([255, 0, 255, 255]));
    }
    image
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let map = default_environment(64);
    let (fb, fragments) = render(&map);
    println!("pixel ({}, {}): {} fragment(s)", PIXEL.0, PIXEL.1, fragments.len());
    for f in &fragments {
        println!(
            "  triangle {}, window barycentrics {:?}, perspective {:?}",
            f.primitive, f.barycentrics.window, f.barycentrics.perspective
        );
        println!("  eye-space position {}, normal {}", f.varyings.0, f.varyings.1);
        println!("  depth {} against {}: {:?}", f.depth, f.stored_depth, f.depth_test);
        let dir = reflected(&f.varyings);
        let env = CubeSampler::new(&map, Filter::Linear, true);
        let at = env.locate(dir).expect("a direction");
        let (quad, blended) = by_hand(&map, &at);
        println!(
            "  reflect(i, n) = {dir}: face {:?}, s = {}, t = {}",
            at.face, at.s, at.t
        );
        println!(
            "  texels ({}, {}) to ({}, {}), weights alpha = {}, beta = {}",
            at.i0,
            at.j0,
            at.i0 + 1,
            at.j0 + 1,
            at.alpha,
            at.beta
        );
        for (k, t) in quad.iter().enumerate() {
            println!("    texel {k}: {t}");
        }
        println!(
            "  blended {blended}; the shader returned {:?}, stored {:?}",
            f.shader_output, f.written
        );
    }
    common::write(&picture(&fb), &common::output("traced-lookup"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lookup_by_hand_is_the_pixels_colour() {
        let map = default_environment(64);
        let (fb, fragments) = render(&map);
        common::assert_is_the_picture(&picture(&fb), "traced-lookup");
        // Nothing is culled: the far side of the sphere comes first, then the near side, which
        // passes the depth test over it and is the colour stored.
        let [back, front] = fragments.as_slice() else {
            panic!("{} fragments", fragments.len())
        };
        assert!(front.depth < back.depth && front.stored_depth == back.depth);
        for f in [back, front] {
            assert_eq!(f.depth_test, prism::trace::DepthOutcome::Passed);
            let at = CubeSampler::new(&map, Filter::Linear, true)
                .locate(reflected(&f.varyings))
                .unwrap();
            assert!(
                at.i0 >= 0 && at.j0 >= 0 && at.i0 + 1 < 64 && at.j0 + 1 < 64,
                "the footprint is inside one face"
            );
            let (_, blended) = by_hand(&map, &at);
            let shaded = f.shader_output.unwrap();
            assert!(
                (blended - shaded).abs().max_element() < 1e-6,
                "{blended} against {shaded}"
            );
        }
        let stored = (front.shader_output.unwrap() * 255.0).round() / 255.0;
        assert!((fb.color_at(PIXEL.0, PIXEL.1) - stored).abs().max_element() < 1e-6);
    }
}
