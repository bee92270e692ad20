//! # Debug views: what the pipeline computed, per pixel, instead of the colour
//!
//! A view draws the prepared scene's objects through the same [`Pipeline`], with each object's
//! transforms, culling and fill rule, but with a *view fragment closure* in place of the shader's
//! colour: the closure returns the quantity the view shows, into a float framebuffer. The vertex
//! stage is the one every shader opens with ([`SurfaceVaryings::vertex`]: the same
//! `gl_Position`), plus the triangle's number as a flat varying. No view is a special path
//! through the pipeline: clipping, culling, rasterization and the depth test are the frame's.
//! Views draw on the reference per-pixel path into their float framebuffer
//! ([`Pipeline::draw_reference_float`]): the path traces describe, which gives the same image as
//! the fast paths, and only it, for that one framebuffer kind, is compiled for the views'
//! closures.
//!
//! Each pixel's value is a `Vec4` ([`ViewImage::values`]); alpha 0 means no geometry covers the
//! pixel (the sky is not drawn), alpha ½ that the object's shader has no such quantity (`plain`
//! and `phong-refract` have no Fresnel ratio). Colouring the values is left to the caller.
//!
//! | view | value (`x, y, z, w`) |
//! |---|---|
//! | `depth` | window depth `gl_FragCoord.z`, eye distance, –, 1 |
//! | `normals` | the renormalized eye-space normal, 1 |
//! | `facing` | 1 for `gl_FrontFacing`, 0 for back faces, –, –, 1 |
//! | `triangles` | the triangle's number in its mesh (first triangle 0), the object's index, –, 1 |
//! | `overdraw` | fragments rasterized at the pixel, all draws, depth test off (additive blending) |
//! | `tiles` | the triangles binned to the pixel's 128×128 tile, all draws ([`Pipeline::bin_counts`]); 1 where geometry covers the pixel, else 0; 1 on the tile's first row and column, else 0; 1 (every pixel) |
//! | `faces` | the cube face (0..5 = `+X -X +Y -Y +Z -Z`) the refraction lookup hits (`RefractG` for `chromatic`; `Reflect` where the refraction is total internal reflection), `s`, `t`, 1 |
//! | `faces-refract`, `faces-refract-r`, `-g`, `-b`, `faces-reflect` | the same for the lookup of that varying (`Refract`, `RefractR`, `RefractG`, `RefractB`, `Reflect`); face 6 where its direction is zero (GL leaves the face undefined) |
//! | `ratio` | the shader's `Ratio` (Schlick), –, –, 1 |
//! | `weights` | `Ratio` clamped to 0..1 (reflection's weight; refraction's is `1 - Ratio`), –, –, 1 |
//! | `tir` | 1 where `refract` returns `vec3(0)` (total internal reflection), else 0, –, –, 1 |
//! | `clipped` | 1 on the pieces of triangles that clipping cut, 0 on triangles drawn whole, the triangle's number, –, 1 |
//! | `vertex-error` | the largest channel of `|per-vertex colour - per-fragment colour|`, –, –, 1 |
//!
//! `ratio`, `weights` and `tir` evaluate the object's shader per fragment, with its own
//! parameters (its `varyings(i, n)`, the function its per-fragment variant calls), from the
//! interpolated eye-space position and normal.
//!
//! The `faces` views show the lookups the object's shader makes as it is drawn: per fragment,
//! the directions `varyings(i, n)` computes; per vertex, the vertex shader's directions as the
//! pipeline interpolates them (not renormalized, as the shader hands them to `texture`). The
//! face is chosen by the scene's sampler, with its tie rule.
//!
//! `vertex-error` runs both of the object's shader variants in one draw: the vertex closure
//! hands the fragment closure the per-vertex shader's varyings and the surface varyings, and
//! the fragment closure shades both ways and returns how far apart they are.
//!
//! Every mesh is drawn as separate triangles (three vertices each, no sharing), so the triangle
//! number is the same at its three vertices; the image is the same as with shared vertices. A
//! triangle's vertices also carry whether clipping will cut it, found as the clipping stage
//! finds it: the outcodes of its clip-space corners against the draw's [`ClipVolume`] (near,
//! far, `w > 0` and the guard band), some corner outside a plane and not all outside one.

use core::fmt;
use core::str::FromStr;

use glam::{Vec3, Vec4};
use prism::clip::ClipVolume;
use prism::draw::Draw;
use prism::fragment::FragmentIn;
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::mesh::Vertex;
use prism::pipeline::Pipeline;
use prism::raster::TILE;
use prism::setup::GUARD_BAND_PIXELS;
use prism::state::{BlendState, DepthState, State, Viewport};
use prism_shaders::{SurfaceVaryings, Transforms};

mod shaders;

use crate::limits;
use crate::render::{self, PreparedObject, PreparedScene, PreparedShader, RenderError};

/// The debug views, by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum View {
    /// Window depth.
    Depth,
    /// Eye-space normals.
    Normals,
    /// Front or back facing.
    Facing,
    /// Triangle numbers.
    Triangles,
    /// Fragments per pixel.
    Overdraw,
    /// Triangles binned per tile.
    Tiles,
    /// The cube face and `s, t` of a lookup: the one named, or (`None`) the refraction, the
    /// reflection on total internal reflection.
    Faces(Option<Lookup>),
    /// The Fresnel ratio.
    Ratio,
    /// Reflection against refraction weight.
    Weights,
    /// Total internal reflection.
    Tir,
    /// Triangles cut by clipping.
    Clipped,
    /// Per-vertex against per-fragment shading.
    VertexError,
}

impl View {
    /// Every view.
    pub const ALL: [View; 17] = [
        View::Depth,
        View::Normals,
        View::Facing,
        View::Triangles,
        View::Overdraw,
        View::Tiles,
        View::Faces(None),
        View::Faces(Some(Lookup::Refract)),
        View::Faces(Some(Lookup::RefractR)),
        View::Faces(Some(Lookup::RefractG)),
        View::Faces(Some(Lookup::RefractB)),
        View::Faces(Some(Lookup::Reflect)),
        View::Ratio,
        View::Weights,
        View::Tir,
        View::Clipped,
        View::VertexError,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            View::Depth => "depth",
            View::Normals => "normals",
            View::Facing => "facing",
            View::Triangles => "triangles",
            View::Overdraw => "overdraw",
            View::Tiles => "tiles",
            View::Faces(None) => "faces",
            View::Faces(Some(Lookup::Refract)) => "faces-refract",
            View::Faces(Some(Lookup::RefractR)) => "faces-refract-r",
            View::Faces(Some(Lookup::RefractG)) => "faces-refract-g",
            View::Faces(Some(Lookup::RefractB)) => "faces-refract-b",
            View::Faces(Some(Lookup::Reflect)) => "faces-reflect",
            View::Ratio => "ratio",
            View::Weights => "weights",
            View::Tir => "tir",
            View::Clipped => "clipped",
            View::VertexError => "vertex-error",
        }
    }
}

impl fmt::Display for View {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for View {
    type Err = String;

    /// The view named `s` (case ignored); the error lists the known names.
    fn from_str(s: &str) -> Result<View, String> {
        let wanted = s.trim().to_ascii_lowercase();
        View::ALL.into_iter().find(|v| v.name() == wanted).ok_or_else(|| {
            let known: Vec<&str> = View::ALL.iter().map(|v| v.name()).collect();
            format!("unknown view {s:?} (known: {})", known.join(", "))
        })
    }
}

/// A cube-map lookup of the slide shaders, by the varying that holds its direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Lookup {
    /// `Refract` (`fresnel`).
    Refract,
    /// `RefractR` (`chromatic`).
    RefractR,
    /// `RefractG` (`chromatic`).
    RefractG,
    /// `RefractB` (`chromatic`).
    RefractB,
    /// `Reflect` (both).
    Reflect,
}

/// A rendered view: one value per pixel, top row first (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct ViewImage {
    /// The view.
    pub view: View,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The values, `width × height`, top row first.
    pub values: Vec<Vec4>,
}

/// A vertex of a mesh drawn as separate triangles: the vertex, its triangle's number, and 1 if
/// clipping cuts that triangle (else 0).
#[derive(Clone, Copy, Debug)]
struct Numbered {
    vertex: Vertex,
    triangle: f32,
    clipped: f32,
}

/// The clip volume of a draw with `state` on a `width`×`height` framebuffer, as the pipeline
/// builds it: the depth convention and the guard band around the viewport.
fn clip_volume(state: &State, width: u32, height: u32) -> ClipVolume {
    let vp = state.viewport.unwrap_or(Viewport::full(width, height));
    let half = (f64::from(vp.width) / 2.0, f64::from(vp.height) / 2.0);
    ClipVolume {
        depth: state.clip_depth,
        guard_x: GUARD_BAND_PIXELS / 2.0 / half.0,
        guard_y: GUARD_BAND_PIXELS / 2.0 / half.1,
    }
}

/// The mesh's triangles as separate vertices, each with its triangle's number (exact in f32 up
/// to 2^24 triangles, beyond the scene limits) and whether clipping against `volume` cuts it.
fn numbered(o: &PreparedObject, volume: &ClipVolume) -> Vec<Numbered> {
    let (vertices, indices) = (&o.mesh.vertices, &o.mesh.indices);
    let mvp = o.transforms.mvp();
    let mut out = Vec::with_capacity(indices.len());
    for (k, tri) in indices.chunks_exact(3).enumerate() {
        let corners: Option<Vec<Vertex>> = tri.iter().map(|&i| vertices.get(i as usize).copied()).collect();
        let Some(corners) = corners else { continue };
        // The clipping stage's test: some corner outside a plane, not all outside the same one.
        let codes: Vec<u8> = corners
            .iter()
            .map(|v| volume.outcode((mvp * v.position.extend(1.0)).as_dvec4()))
            .collect();
        let cut = (codes[0] | codes[1] | codes[2]) != 0 && (codes[0] & codes[1] & codes[2]) == 0;
        out.extend(corners.into_iter().map(|vertex| Numbered {
            vertex,
            triangle: k as f32,
            clipped: if cut { 1.0 } else { 0.0 },
        }));
    }
    out
}

/// The shader's `Ratio` and refraction direction at one fragment, per fragment; `None` for
/// shaders without them.
fn optics(shader: &PreparedShader, t: &Transforms, i: Vec3, n: Vec3) -> Option<(f32, Vec3)> {
    match shader {
        PreparedShader::Fresnel(s) => {
            let v = s.varyings(t, i, n);
            Some((v.ratio, v.refract))
        }
        PreparedShader::Chromatic(s) => {
            let v = s.varyings(t, i, n);
            Some((v.ratio, v.refract_g))
        }
        PreparedShader::PhongRefract(_) | PreparedShader::Plain(_) => None,
    }
}

/// The shader has no such quantity.
const NONE: Vec4 = Vec4::new(0.0, 0.0, 0.0, 0.5);

/// The view's value at one fragment of object `o`.
fn value(view: View, o: &PreparedObject, f: &FragmentIn, s: &SurfaceVaryings, numbers: [f32; 2]) -> Vec4 {
    let [triangle, clipped] = numbers;
    let (i, n) = s.view_and_normal();
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    match view {
        View::Depth => Vec4::new(f.frag_coord.z, s.ec_position.length(), 0.0, 1.0),
        View::Normals => n.extend(1.0),
        View::Facing => Vec4::new(flag(f.front_facing), 0.0, 0.0, 1.0),
        View::Triangles => Vec4::new(triangle.round(), o.index as f32, 0.0, 1.0),
        View::Overdraw => Vec4::new(1.0, 0.0, 0.0, 1.0),
        View::Tiles => Vec4::new(0.0, 1.0, 0.0, 1.0), // covered; the counts are added by `tiles`
        View::Clipped => Vec4::new(clipped.round(), triangle.round(), 0.0, 1.0),
        View::VertexError => NONE, // drawn by `vertex_error`
        View::Faces(_) => NONE,    // drawn by `faces`
        View::Ratio | View::Weights | View::Tir => {
            let Some((ratio, refract)) = optics(&o.shader, &o.transforms, i, n) else {
                return NONE;
            };
            match view {
                View::Ratio => Vec4::new(ratio, 0.0, 0.0, 1.0),
                View::Weights => Vec4::new(ratio.clamp(0.0, 1.0), 0.0, 0.0, 1.0),
                _ => Vec4::new(flag(refract == Vec3::ZERO), 0.0, 0.0, 1.0),
            }
        }
    }
}

/// One object's draw in a view: the object, its state in the view, and its triangles as
/// separate numbered vertices.
struct ViewDraw<'a> {
    object: &'a PreparedObject,
    state: State,
    vertices: Vec<Numbered>,
    indices: Vec<u32>,
}

/// The object's state in a view: opaque, depth-tested and written (overdraw: no depth test,
/// every fragment added), its culling, fill rule and viewport kept.
fn view_state(view: View, o: &PreparedObject) -> State {
    let mut state = o.state;
    if view == View::Overdraw {
        state.depth = DepthState::DISABLED;
        state.blend = Some(BlendState::ADDITIVE);
    } else {
        state.depth = DepthState::LESS_WRITE;
        state.blend = None;
    }
    state
}

/// The `tiles` view's values (module docs) from the covered pixels (`y = 1`) and each tile's
/// binned triangles; `values` is top row first, the tile grid from the lower left.
fn tiles(values: &mut [Vec4], fb: &Framebuffer, binned: &[u32]) {
    let (w, h) = (fb.width() as usize, fb.height() as usize);
    let grid = fb.grid();
    let cols = w.div_ceil(TILE);
    for (k, v) in values.iter_mut().enumerate() {
        let (x, y) = (k % w, h - 1 - k / w); // window coordinates
        let t = (y / TILE) * cols + x / TILE;
        debug_assert_eq!(grid.rect(t)[..2], [(x - x % TILE) as i32, (y - y % TILE) as i32]);
        let edge = x % TILE == 0 || y % TILE == 0;
        *v = Vec4::new(binned[t] as f32, v.y, if edge { 1.0 } else { 0.0 }, 1.0);
    }
}

/// How many of the object's triangles the `clipped` view flags on a `width`×`height`
/// framebuffer: those that clipping cuts, by the view's own test of each triangle against the
/// clip volume (the frame's `triangles_clipped` count checks it).
pub fn clipped_triangles(o: &PreparedObject, width: u32, height: u32) -> u64 {
    let flagged = numbered(o, &clip_volume(&o.state, width, height))
        .iter()
        .filter(|v| v.clipped == 1.0)
        .count();
    flagged as u64 / 3
}

/// Renders `view` of the prepared scene at its size.
pub fn render_view(p: &PreparedScene, view: View) -> Result<ViewImage, RenderError> {
    // The float framebuffer, and as much again for the values handed back and their colouring.
    let framebuffer = limits::framebuffer_bytes(p.width, p.height, ColorFormat::Rgba32Float, false, 1);
    p.memory
        .check(&p.scene, framebuffer.saturating_mul(2))
        .map_err(RenderError::Limit)?;
    let pipeline: Pipeline = render::pipeline(p.scene.settings.threads)?;
    let env = p.sampler();
    let mut fb = Framebuffer::new(p.width, p.height, ColorFormat::Rgba32Float).map_err(RenderError::Size)?;
    fb.clear_color(Vec4::ZERO);
    fb.clear_depth(1.0);
    let mut binned = vec![0u32; fb.grid().len()];
    for o in &p.objects {
        let vertices = numbered(o, &clip_volume(&o.state, p.width, p.height));
        let d = ViewDraw {
            object: o,
            state: view_state(view, o),
            indices: (0..vertices.len() as u32).collect(),
            vertices,
        };
        let (t, state, vertices, indices) = (&o.transforms, &d.state, &d.vertices, &d.indices);
        let drawn = if view == View::VertexError {
            shaders::vertex_error(&pipeline, &mut fb, &d, &env)
        } else if let View::Faces(lookup) = view {
            shaders::faces(&pipeline, &mut fb, &d, lookup, env.tie)
        } else {
            let draw = Draw::new(
                vertices,
                indices,
                |a: &Numbered| {
                    let (position, s) = SurfaceVaryings::vertex(t, &render::attributes(&a.vertex));
                    (position, (s, [a.triangle, a.clipped]))
                },
                |f: &FragmentIn, (s, numbers): &(SurfaceVaryings, [f32; 2])| value(view, o, f, s, *numbers),
            );
            if view == View::Tiles {
                let counts = pipeline
                    .bin_counts(&fb, state, &draw)
                    .map_err(|error| RenderError::Draw {
                        object: o.name.clone(),
                        error,
                    })?;
                binned.iter_mut().zip(counts.1).for_each(|(a, b)| *a += b);
            }
            pipeline.draw_reference_float(&mut fb, state, &draw)
        };
        drawn.map_err(|error| RenderError::Draw {
            object: o.name.clone(),
            error,
        })?;
    }
    let mut values: Vec<Vec4> = fb.to_rgba32f().chunks_exact(4).map(Vec4::from_slice).collect();
    if view == View::Tiles {
        tiles(&mut values, &fb, &binned);
    }
    Ok(ViewImage {
        view,
        width: p.width,
        height: p.height,
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for v in View::ALL {
            assert_eq!(v.name().parse::<View>(), Ok(v));
        }
        let err = "zbuffer".parse::<View>().unwrap_err();
        assert!(
            err.starts_with("unknown view \"zbuffer\" (known: depth, normals"),
            "{err}"
        );
    }
}
