//! Reading a framebuffer back: colour as 8-bit or float RGBA, the coverage records, an image
//! or a PNG, each with the top row first (the one place where rows are flipped); multisampled
//! buffers resolved.

use std::path::Path;

use super::{ColorBuffer, Coverage, Framebuffer, pack_unorm8};
use crate::raster::TILE;

impl Framebuffer {
    /// Colour as 8-bit RGBA, top row first (GL's conversion, then the one row flip);
    /// multisampled, resolved: an RGBA8 buffer's samples by
    /// [`crate::multisample::resolve_unorm8`], a float buffer's averaged, then converted.
    pub fn to_rgba8(&self) -> Vec<u8> {
        if let (ColorBuffer::Rgba8(b), 1) = (&self.color, self.samples) {
            return self.rows_rgba8(b);
        }
        let mut out = Vec::with_capacity(self.width as usize * self.height as usize * 4);
        for y in (0..self.height).rev() {
            for x in 0..self.width {
                out.extend_from_slice(&self.resolved_rgba8(x, y));
            }
        }
        out
    }

    /// [`Framebuffer::to_rgba8`] of a single-sampled RGBA8 buffer `b`: each tile's row copied
    /// whole (a tile waiting for its colour clear, filled with the clear value), the same bytes
    /// as reading pixel by pixel.
    fn rows_rgba8(&self, b: &[[u8; 4]]) -> Vec<u8> {
        let (w, h) = (self.width as usize, self.height as usize);
        let clear = pack_unorm8(self.clear_value.color);
        let mut out = vec![0; w * h * 4];
        for (row, y) in out.chunks_exact_mut(w * 4).zip((0..h).rev()) {
            for (x0, span) in (0..w).step_by(TILE).zip(row.chunks_mut(TILE * 4)) {
                let i = self.offset(x0 as u32, y as u32);
                let texels = &b[i..i + span.len() / 4];
                let pending = self.pending_at(i).color;
                for (out, texel) in span.chunks_exact_mut(4).zip(texels) {
                    out.copy_from_slice(if pending { &clear } else { texel });
                }
            }
        }
        out
    }

    /// Colour as f32 RGBA, top row first (multisampled: resolved, as [`Framebuffer::color_at`]).
    pub fn to_rgba32f(&self) -> Vec<f32> {
        let mut out = Vec::with_capacity(self.width as usize * self.height as usize * 4);
        for y in (0..self.height).rev() {
            for x in 0..self.width {
                out.extend_from_slice(&self.color_at(x, y).to_array());
            }
        }
        out
    }

    /// Coverage (`object_id + 1`, 0 for none), top row first, when kept.
    pub fn coverage_top_down(&self) -> Option<Vec<u32>> {
        Some(self.records_top_down()?.map(|c| c.object).collect())
    }

    /// The triangle (`gl_PrimitiveID`) that wrote each pixel last, top row first, when coverage
    /// is kept (0 where nothing was drawn).
    pub fn primitives_top_down(&self) -> Option<Vec<u32>> {
        Some(self.records_top_down()?.map(|c| c.primitive).collect())
    }

    /// Coverage of every sample (`object_id + 1`, 0 for none), top row first, each pixel's
    /// samples in order (`width·height·samples` values), when kept.
    pub fn sample_coverage_top_down(&self) -> Option<Vec<u32>> {
        self.coverage.as_ref()?;
        Some(
            (0..self.height)
                .rev()
                .flat_map(|y| (0..self.width).map(move |x| (x, y)))
                .flat_map(|(x, y)| (0..self.samples).map(move |s| (x, y, s)))
                .map(|(x, y, s)| self.sample_coverage_record_at(x, y, s).unwrap_or_default().object)
                .collect(),
        )
    }

    /// The coverage records (multisampled: of sample 0), top row first.
    fn records_top_down(&self) -> Option<impl Iterator<Item = Coverage> + '_> {
        self.coverage.as_ref()?;
        Some(
            (0..self.height)
                .rev()
                .flat_map(|y| (0..self.width).map(move |x| (x, y)))
                .map(|(x, y)| self.coverage_record_at(x, y).unwrap_or_default()),
        )
    }

    /// The colour as an `image` RGBA8 buffer, top row first.
    pub fn to_image(&self) -> image::RgbaImage {
        image::RgbaImage::from_raw(self.width, self.height, self.to_rgba8()).expect("buffer has width·height·4 bytes")
    }

    /// Writes the colour as a PNG, atomically: a temporary file beside `path`, then a rename, so
    /// a failed write never leaves a truncated image.
    pub fn write_png(&self, path: &Path) -> Result<(), image::ImageError> {
        crate::output::write_atomically(path, |tmp| {
            self.to_image().save_with_format(tmp, image::ImageFormat::Png)
        })
    }
}
