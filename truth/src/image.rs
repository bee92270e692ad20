//! The reference image: f64 RGBA per pixel (top row first) and which pixels straddle a
//! silhouette (their samples saw different objects); its 8-bit form (GL's unorm conversion,
//! `round(clamp(c)·255)`), PNG and EXR files written atomically, and the PSNR between two.

use std::path::Path;

use glam::DVec4;
use prism::output::write_atomically;

/// The reference image.
#[derive(Clone, Debug, PartialEq)]
pub struct TruthImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA, top row first.
    pub pixels: Vec<DVec4>,
    /// Whether the pixel is on a silhouette: its samples saw more than one object (or an object
    /// and the background), or its first sample saw another than a neighbour's did.
    pub silhouette: Vec<bool>,
}

/// How far apart two images are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Difference {
    /// PSNR over R, G, B with peak 1 (infinite when identical).
    pub psnr_db: f64,
    /// The largest difference of any R, G, B channel.
    pub max_abs: f64,
    /// The pixels compared.
    pub pixels: usize,
}

/// GL's conversion of a float to an 8-bit unorm: `round(clamp(c, 0, 1)·255)`.
pub fn unorm8(c: f64) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

impl TruthImage {
    /// A black, transparent image.
    pub fn new(width: u32, height: u32) -> TruthImage {
        let n = width as usize * height as usize;
        TruthImage {
            width,
            height,
            pixels: vec![DVec4::ZERO; n],
            silhouette: vec![false; n],
        }
    }

    /// An 8-bit RGBA image (top row first) as unorm values `byte / 255`, no silhouettes.
    pub fn from_rgba8(width: u32, height: u32, rgba: &[u8]) -> TruthImage {
        let pixels: Vec<DVec4> = rgba
            .chunks_exact(4)
            .map(|p| DVec4::new(p[0] as f64, p[1] as f64, p[2] as f64, p[3] as f64) / 255.0)
            .collect();
        TruthImage {
            width,
            height,
            silhouette: vec![false; pixels.len()],
            pixels,
        }
    }

    /// Whether each pixel is within one pixel (its 8 neighbours) of a silhouette pixel: the band
    /// that "away from silhouettes" leaves out, wide enough for a tessellated silhouette too.
    pub fn near_silhouette(&self) -> Vec<bool> {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut near = vec![false; w * h];
        for (k, _) in self.silhouette.iter().enumerate().filter(|(_, s)| **s) {
            let (x, y) = (k % w, k / w);
            for ny in y.saturating_sub(1)..(y + 2).min(h) {
                for nx in x.saturating_sub(1)..(x + 2).min(w) {
                    near[ny * w + nx] = true;
                }
            }
        }
        near
    }

    /// 8-bit RGBA, top row first.
    pub fn to_rgba8(&self) -> Vec<u8> {
        self.pixels.iter().flat_map(|p| p.to_array().map(unorm8)).collect()
    }

    /// Writes the 8-bit PNG atomically.
    pub fn write_png(&self, path: &Path) -> Result<(), String> {
        let image =
            image::RgbaImage::from_raw(self.width, self.height, self.to_rgba8()).ok_or("image size mismatch")?;
        write_atomically(path, |tmp| image.save_with_format(tmp, image::ImageFormat::Png))
            .map_err(|e: image::ImageError| format!("cannot write {}: {e}", path.display()))
    }

    /// Writes the 32-bit float EXR atomically.
    pub fn write_exr(&self, path: &Path) -> Result<(), String> {
        let data: Vec<f32> = self.pixels.iter().flat_map(|p| p.as_vec4().to_array()).collect();
        let image = image::Rgba32FImage::from_raw(self.width, self.height, data).ok_or("image size mismatch")?;
        write_atomically(path, |tmp| image.save_with_format(tmp, image::ImageFormat::OpenExr))
            .map_err(|e: image::ImageError| format!("cannot write {}: {e}", path.display()))
    }

    /// The difference from `other` (same size) over the pixels where `keep` says so.
    pub fn difference(&self, other: &TruthImage, keep: impl Fn(usize) -> bool) -> Difference {
        let (mut sum, mut max_abs, mut pixels) = (0.0, 0.0f64, 0);
        for (k, (a, b)) in self.pixels.iter().zip(&other.pixels).enumerate() {
            if !keep(k) {
                continue;
            }
            let d = (*a - *b).truncate();
            sum += d.length_squared();
            max_abs = max_abs.max(d.abs().max_element());
            pixels += 1;
        }
        let mse = sum / (3 * pixels.max(1)) as f64;
        Difference {
            psnr_db: 10.0 * (1.0 / mse).log10(),
            max_abs,
            pixels,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unorm_conversion_rounds_and_clamps() {
        assert_eq!(unorm8(0.5), 128);
        assert_eq!(unorm8(127.49 / 255.0), 127);
        assert_eq!(unorm8(-0.2), 0);
        assert_eq!(unorm8(1.7), 255);
    }

    #[test]
    fn psnr_of_a_known_error() {
        let a = TruthImage::new(2, 2);
        let mut b = a.clone();
        b.pixels[0] = DVec4::new(0.1, 0.1, 0.1, 0.0);
        // mse = 3·0.01 / 12 = 0.0025: 26.02 dB.
        let d = a.difference(&b, |_| true);
        assert!((d.psnr_db - 10.0 * 400f64.log10()).abs() < 1e-9, "{d:?}");
        assert!((d.max_abs - 0.1).abs() < 1e-15);
        assert_eq!(a.difference(&b, |k| k != 0).psnr_db, f64::INFINITY);
    }

    #[test]
    fn the_silhouette_band_is_one_pixel_wide() {
        let mut a = TruthImage::new(4, 3);
        a.silhouette[4] = true; // (0, 1)
        let near = a.near_silhouette();
        let expect = [
            true, true, false, false, true, true, false, false, true, true, false, false,
        ];
        assert_eq!(near, expect);
    }
}
