//! `prism render --view NAME`: a debug view of the scene ([`prism_scene::views`]: each a fragment
//! closure over the same pipeline), coloured and framed with its key by `prism-figures`
//! (a colour bar for a quantity, swatches for categories), to PNG, written atomically.
//!
//! Pixels no geometry covers are white; pixels whose shader has no such quantity (the Fresnel
//! ratio of a `plain` object) are light grey.

use std::path::Path;

use glam::Vec4;
use prism::output::write_atomically;
use prism_figures::canvas::Rgb;
use prism_figures::key::{Bar, Key, framed, ramp, refraction_to_reflection};
use prism_scene::render::PreparedScene;
use prism_scene::views::{View, ViewImage, render_view};

use crate::CliResult;

/// No geometry.
const BACKGROUND: Rgb = Rgb(255, 255, 255);
/// The shader has no such quantity.
const NO_QUANTITY: Rgb = Rgb(200, 200, 200);
/// Flagged values: `Ratio` above 1, total internal reflection, back faces.
const FLAG: Rgb = Rgb(230, 0, 160);
/// The edges of the rasterizer's tiles.
const TILE_EDGE: Rgb = Rgb(60, 60, 60);
/// The six cube faces, `+X -X +Y -Y +Z -Z`.
const FACE_COLOURS: [Rgb; 6] = [
    Rgb(214, 39, 40),
    Rgb(255, 152, 150),
    Rgb(44, 160, 44),
    Rgb(152, 223, 138),
    Rgb(31, 119, 180),
    Rgb(174, 199, 232),
];
/// The faces' names, in layer order.
const FACE_NAMES: [&str; 6] = ["+X", "-X", "+Y", "-Y", "+Z", "-Z"];

/// Renders `view`, colours it and writes it to `out`.
pub fn write_view(p: &PreparedScene, view: View, out: &Path) -> CliResult<()> {
    let image = render_view(p, view)?;
    let canvas = coloured(&image, &p.scene.name);
    let png = canvas
        .png()
        .map_err(|e| format!("cannot encode the {view} view: {e}"))?;
    write_atomically(out, |tmp| std::fs::write(tmp, &png))
        .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    eprintln!("prism: wrote {} ({view} view, {}x{})", out.display(), p.width, p.height);
    Ok(())
}

/// The smallest and largest `x` of the covered pixels (alpha 1 or more), or `(0, 1)` when none is.
fn range(values: &[Vec4]) -> (f64, f64) {
    let xs = values.iter().filter(|v| v.w >= 1.0).map(|v| f64::from(v.x));
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
    if lo <= hi { (lo, hi) } else { (0.0, 1.0) }
}

/// `x` scaled from `lo..hi` to `0..1` (0 when the range is empty).
fn unit(x: f32, (lo, hi): (f64, f64)) -> f64 {
    if hi > lo { (f64::from(x) - lo) / (hi - lo) } else { 0.0 }
}

/// A colour for triangle `k` of object `o`: a hash of both to a bright hue.
fn triangle_colour(k: f32, o: f32) -> Rgb {
    let mut h = (k as u32).wrapping_mul(0x9E37_79B1) ^ (o as u32).wrapping_mul(0x85EB_CA77);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2C1B_3C6D);
    let c = |shift: u32| 60 + ((h >> shift) & 0xFF) as u8 % 180;
    Rgb(c(0), c(8), c(16))
}

/// The colour of one covered pixel's value; `range` is the covered pixels' smallest and largest `x`.
fn colour_of(view: View, v: Vec4, range: (f64, f64)) -> Rgb {
    match view {
        View::Depth => ramp(unit(v.x, range)),
        View::Normals => {
            let c = |x: f32| ((x * 0.5 + 0.5).clamp(0.0, 1.0) * 255.0).round() as u8;
            Rgb(c(v.x), c(v.y), c(v.z))
        }
        View::Facing => {
            if v.x == 1.0 {
                Rgb::GREEN
            } else {
                FLAG
            }
        }
        View::Triangles => triangle_colour(v.x, v.y),
        View::Overdraw | View::VertexError => ramp(unit(v.x, (0.0, range.1))),
        View::Tiles => {
            let c = ramp(unit(v.x, (0.0, range.1)));
            if v.z == 1.0 {
                TILE_EDGE
            } else if v.y == 1.0 {
                Rgb(c.0 / 4 * 3, c.1 / 4 * 3, c.2 / 4 * 3) // the geometry, a shade darker
            } else {
                c
            }
        }
        View::Faces(_) if v.x >= 6.0 => FLAG,
        View::Faces(_) => {
            let base = FACE_COLOURS[(v.x as usize).min(5)];
            // A grid of eighths in s and t, so the face coordinates show.
            let line = |u: f32| (u * 8.0).fract() < 0.08;
            if line(v.y) || line(v.z) {
                Rgb(base.0 / 2, base.1 / 2, base.2 / 2)
            } else {
                base
            }
        }
        View::Ratio => {
            if v.x > 1.0 {
                FLAG
            } else {
                ramp(f64::from(v.x))
            }
        }
        View::Weights => refraction_to_reflection(f64::from(v.x)),
        View::Tir | View::Clipped => {
            if v.x == 1.0 {
                FLAG
            } else {
                Rgb::PALE_BLUE
            }
        }
    }
}

/// The view's values in colour, framed with the title and the key.
fn coloured(image: &ViewImage, scene: &str) -> prism_figures::canvas::Canvas {
    let view = image.view;
    let range = range(&image.values);
    let rgb: Vec<u8> = image
        .values
        .iter()
        .flat_map(|&v| {
            let c = if v.w == 0.0 {
                BACKGROUND
            } else if v.w == 0.5 {
                NO_QUANTITY
            } else {
                colour_of(view, v, range)
            };
            [c.0, c.1, c.2]
        })
        .collect();
    let key = key(view, range);
    let title = format!("{scene}: {view}");
    framed(&title, &rgb, image.width, image.height, &key)
}

/// What the colours of `view` mean.
fn key(view: View, range: (f64, f64)) -> Key<'static> {
    let swatch = |s: &str, c: Rgb| (s.to_string(), c);
    let bar = |title, (min, max): (f64, f64), decimals, ramp| {
        Some(Bar {
            title,
            min,
            max,
            decimals,
            ramp,
        })
    };
    let mut swatches = vec![swatch("no geometry", BACKGROUND)];
    let bar = match view {
        View::Depth => bar("window depth gl_FragCoord.z", range, 4, ramp as fn(f64) -> Rgb),
        View::Overdraw => bar("fragments per pixel", (0.0, range.1), 0, ramp),
        View::Tiles => {
            swatches = vec![
                swatch("tile edges (128 x 128)", TILE_EDGE),
                swatch("geometry: a shade darker", Rgb(96, 96, 96)),
            ];
            bar("triangles binned per tile", (0.0, range.1), 0, ramp)
        }
        View::VertexError => bar("|per-vertex - per-fragment|", (0.0, range.1), 3, ramp),
        View::Ratio => {
            swatches.push(swatch("Ratio > 1", FLAG));
            bar("Ratio (Schlick)", (0.0, 1.0), 2, ramp)
        }
        View::Weights => bar("0 refraction .. 1 reflection", (0.0, 1.0), 2, refraction_to_reflection),
        View::Normals => {
            swatches.push(swatch("+x (right)", Rgb(255, 128, 128)));
            swatches.push(swatch("+y (up)", Rgb(128, 255, 128)));
            swatches.push(swatch("+z (toward the eye)", Rgb(128, 128, 255)));
            None
        }
        View::Facing => {
            swatches.push(swatch("front facing", Rgb::GREEN));
            swatches.push(swatch("back facing", FLAG));
            None
        }
        View::Triangles => {
            swatches.push(swatch("one colour per triangle", triangle_colour(0.0, 0.0)));
            None
        }
        View::Faces(lookup) => {
            for (name, c) in FACE_NAMES.iter().zip(FACE_COLOURS) {
                swatches.push(swatch(&format!("{name} face (grid: s, t in eighths)"), c));
            }
            if lookup.is_some() {
                swatches.push(swatch("zero direction (TIR): no face", FLAG));
            }
            None
        }
        View::Clipped => {
            swatches.push(swatch("cut by clipping (pieces)", FLAG));
            swatches.push(swatch("drawn whole", Rgb::PALE_BLUE));
            None
        }
        View::Tir => {
            swatches.push(swatch("total internal reflection", FLAG));
            swatches.push(swatch("refracts", Rgb::PALE_BLUE));
            None
        }
    };
    if matches!(view, View::Faces(_) | View::Ratio | View::Weights | View::Tir) {
        swatches.push(swatch("shader without it", NO_QUANTITY));
    }
    Key { bar, swatches }
}
