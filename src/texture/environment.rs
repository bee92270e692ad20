//! The default environment: a cube map generated in code, so prism renders with no files.
//!
//! Each face has its own hue, a smooth brightness ramp (where bilinear filtering matters), an
//! 8×8 checker with dark grid lines (crisp edges), and, drawn with a tiny built-in bitmap font,
//! its name (`+X`, `-Y`, ...) under an arrow pointing to the face's top (row 0, `t = 0`). A wrong
//! face shows the wrong label, a mirrored face a mirrored label, a rotated face a turned arrow.
//!
//! Only `+ - * /` and comparisons are used, so the bytes are the same on every platform; the
//! committed `assets/env/*.png` are checked against them byte for byte.

use std::path::Path;

use super::{CubeMap, CubeMapError, Face};

/// The face size of the committed `assets/env/*.png`.
pub const DEFAULT_SIZE: u32 = 256;

/// Smallest and largest face sizes [`default_environment`] generates (others are clamped).
pub const SIZE_RANGE: (u32, u32) = (16, 4096);

/// 5×7 glyphs, one row per byte, bit 4 = leftmost column: `+ - X Y Z`.
const GLYPHS: [(char, [u8; 7]); 5] = [
    ('+', [0b00000, 0b00100, 0b00100, 0b11111, 0b00100, 0b00100, 0b00000]),
    ('-', [0b00000, 0b00000, 0b00000, 0b11111, 0b00000, 0b00000, 0b00000]),
    ('X', [0b10001, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001, 0b10001]),
    ('Y', [0b10001, 0b10001, 0b01010, 0b00100, 0b00100, 0b00100, 0b00100]),
    ('Z', [0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b11111]),
];

/// The cube map of [`face_image`] faces of `size` (clamped to [`SIZE_RANGE`]).
pub fn default_environment(size: u32) -> CubeMap {
    let size = size.clamp(SIZE_RANGE.0, SIZE_RANGE.1);
    let rgba8 = Face::ALL.iter().flat_map(|&face| face_image(face, size)).collect();
    CubeMap::build(size, rgba8)
}

/// Writes the default environment's faces as `dir/{px,nx,py,ny,pz,nz}.png` (RGB, alpha is 255).
pub fn write_default_environment(dir: &Path, size: u32) -> Result<(), CubeMapError> {
    use image::ImageEncoder;
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let map = default_environment(size);
    for face in Face::ALL {
        let path = dir.join(format!("{}.png", face.name()));
        let encode = |source| CubeMapError::Encode {
            path: path.clone(),
            source,
        };
        let rgb: Vec<u8> = map
            .face_rgba8(face)
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        let file = std::fs::File::create(&path).map_err(|source| CubeMapError::Io {
            path: path.clone(),
            source,
        })?;
        PngEncoder::new_with_quality(file, CompressionType::Best, FilterType::Adaptive)
            .write_image(&rgb, map.size(), map.size(), image::ExtendedColorType::Rgb8)
            .map_err(encode)?;
    }
    Ok(())
}

/// The hue of a face: opposite faces have complementary hues.
fn hue(face: Face) -> [f32; 3] {
    match face {
        Face::PosX => [1.0, 0.32, 0.28],
        Face::NegX => [0.28, 0.9, 0.95],
        Face::PosY => [0.42, 0.95, 0.3],
        Face::NegY => [0.92, 0.36, 0.92],
        Face::PosZ => [0.3, 0.48, 1.0],
        Face::NegZ => [1.0, 0.88, 0.26],
    }
}

/// Whether font cell `(cx, cy)` of `text` (glyphs 5×7 with one blank column between) is set.
fn text_cell(text: &[char], cx: i32, cy: i32) -> bool {
    if cx < 0 || !(0..7).contains(&cy) || cx % 6 == 5 {
        return false;
    }
    let Some(&c) = text.get((cx / 6) as usize) else {
        return false;
    };
    GLYPHS
        .iter()
        .find(|(g, _)| *g == c)
        .is_some_and(|(_, rows)| rows[cy as usize] & (0b10000 >> (cx % 6)) != 0)
}

/// Coverage of the face's overlay at face coordinates `(s, t)`: 2 = white (label, arrow),
/// 1 = dark outline, 0 = none.
fn overlay(face: Face, s: f32, t: f32, size: u32) -> u8 {
    // The label: two glyphs, 11×7 font cells of `cell` texels, centred at (0.5, 0.62).
    let cell = (size / 32).max(1) as f32;
    let text = [
        if face.index().is_multiple_of(2) { '+' } else { '-' },
        ['X', 'Y', 'Z'][face.index() / 2],
    ];
    let (x0, y0) = (0.5 * size as f32 - 5.5 * cell, 0.62 * size as f32 - 3.5 * cell);
    let (fx, fy) = (s * size as f32 - x0, t * size as f32 - y0);
    let (cx, cy) = ((fx / cell + 8.0) as i32 - 8, (fy / cell + 8.0) as i32 - 8);
    if text_cell(&text, cx, cy) {
        return 2;
    }
    let near = (-1..=1).any(|dy| (-1..=1).any(|dx| text_cell(&text, cx + dx, cy + dy)));
    // The arrow: a triangle (tip at t = 0.1) on a stem, pointing to row 0.
    let arrow = |grow: f32| {
        let dx = (s - 0.5).abs();
        let head = t >= 0.1 - grow && t <= 0.3 + grow && dx <= 0.6 * (t - 0.1) + grow;
        let stem = t >= 0.3 && t <= 0.42 + grow && dx <= 0.04 + grow;
        head || stem
    };
    if arrow(0.0) {
        2
    } else if near || arrow(1.5 / size as f32) {
        1
    } else {
        0
    }
}

/// One face of the default environment, `size·size` RGBA8 texels, rows top first.
pub fn face_image(face: Face, size: u32) -> Vec<u8> {
    let n = size as f32;
    let line = (size / 128).max(1);
    let hue = hue(face);
    let mut out = Vec::with_capacity(size as usize * size as usize * 4);
    for y in 0..size {
        for x in 0..size {
            let (s, t) = ((x as f32 + 0.5) / n, (y as f32 + 0.5) / n);
            // Smooth: a ramp in s and a vignette; crisp: the checker and its grid lines.
            let (ds, dt) = (s - 0.5, t - 0.5);
            let mut level = (0.62 + 0.3 * s) * (1.0 - 0.9 * (ds * ds + dt * dt));
            let (cx, cy) = (x * 8 / size, y * 8 / size);
            if (cx + cy) % 2 == 1 {
                level *= 0.72;
            }
            if (x * 8) % size < 8 * line || (y * 8) % size < 8 * line {
                level *= 0.35;
            }
            let rgb = match overlay(face, s, t, size) {
                2 => [1.0; 3],
                1 => [0.05; 3],
                _ => hue.map(|h| h * level),
            };
            out.extend(rgb.map(|v| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8));
            out.push(255);
        }
    }
    out
}
