//! The framebuffer (GL 4.6 §9, §17.4): colour, depth and coverage, and reading them back.
//!
//! Storage is tiled: tile after tile (see [`crate::raster::TILE`]), each tile row-major, rows
//! bottom-up as in GL's window coordinates. A multisampled framebuffer (GL 4.6 §14.3.1,
//! [`Framebuffer::with_samples`]) keeps each tile's samples as planes one after the other: sample
//! `s` of a tile's pixel `k` is at `s·TILE² + k` in the tile's block; read-back resolves them
//! ([`crate::multisample::resolve_unorm8`]). Tiles are contiguous, so the parallel stages hand each
//! thread its own tiles as plain disjoint slices, and a tile's pixels share cache lines.
//! Read-back converts to an image with the top row first, the one place where rows are flipped.
//!
//! Colour is stored in the framebuffer's format: [`ColorFormat::Rgba8Unorm`] (GL's default
//! framebuffer, and what the wgpu backend renders into) keeps 4 bytes per pixel, converted on
//! every write with GL's float-to-unorm rule, so blending reads back the stored 8-bit value;
//! [`ColorFormat::Rgba32Float`] keeps an unclamped `Vec4`. Storing bytes rather than floats for
//! RGBA8 is also a measured speed decision: on the 20k-triangle benchmark sphere the colour
//! buffer's memory traffic was the largest single cost of the f32 store (docs/performance.md).

use glam::Vec4;

use crate::raster::{TILE, TileGrid};

mod readback;
mod unorm;

pub use unorm::{ColorStore, pack_unorm8, pack_unorm8x4, quantize_unorm8, store_kept, to_unorm8, unpack_unorm8};

/// How colour is stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ColorFormat {
    /// 8 bits per channel, unsigned normalized: clamped to [0, 1] and quantized on every write.
    #[default]
    Rgba8Unorm,
    /// 32-bit float per channel, unclamped.
    Rgba32Float,
}

/// The largest framebuffer side prism accepts.
pub const MAX_SIDE: u32 = 16384;

/// A framebuffer size prism refuses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BadSize {
    /// Requested width.
    pub width: u32,
    /// Requested height.
    pub height: u32,
}

impl std::fmt::Display for BadSize {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "framebuffer size {}x{} is not allowed: each side must be 1 to {MAX_SIDE}",
            self.width, self.height
        )
    }
}

impl std::error::Error for BadSize {}

/// The colour buffer, in its format.
#[derive(Clone, Debug)]
enum ColorBuffer {
    Rgba8(Vec<[u8; 4]>),
    Rgba32F(Vec<Vec4>),
}

/// One tile's colour, in the framebuffer's format.
pub enum ColorTile<'a> {
    /// RGBA8 unorm.
    Rgba8(&'a mut [[u8; 4]]),
    /// RGBA32F.
    Rgba32F(&'a mut [Vec4]),
}

/// Colour, depth and (optionally) coverage buffers of one image.
///
/// Clears are deferred, tile by tile, as tiled GPUs do: `clear_color` and `clear_depth` record
/// the value, and a tile is filled with it only when it is next drawn into (by the thread that
/// draws it, just before, so the tile is in that core's cache when drawing starts) or read (a
/// reader sees the clear value). A tile no draw touches is never written at all. Measured on
/// the benchmark sphere (1024², one thread): a full clear of depth and colour costs more than a
/// millisecond and leaves both buffers out of cache for the draw that follows.
#[derive(Clone, Debug)]
pub struct Framebuffer {
    width: u32,
    height: u32,
    grid: TileGrid,
    format: ColorFormat,
    /// Samples per pixel: 1, 4 or 8.
    samples: usize,
    color: ColorBuffer,
    depth: Vec<f32>,
    coverage: Option<Vec<Coverage>>,
    /// Per tile, the clears recorded and not yet written.
    pending: Vec<Pending>,
    /// The values of those clears.
    clear_value: ClearValue,
}

/// What the coverage buffer holds per pixel: the draw and the triangle of the last fragment
/// written there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Coverage {
    /// The draw's `object_id + 1`; 0 where nothing was drawn.
    pub object: u32,
    /// The triangle's `gl_PrimitiveID` in that draw (0 where nothing was drawn).
    pub primitive: u32,
}

/// The clears a tile is waiting for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Pending {
    /// Colour (and coverage, which a colour clear resets to 0).
    color: bool,
    depth: bool,
}

/// The last clear values.
#[derive(Clone, Copy, Debug)]
struct ClearValue {
    /// As the format stores it (an RGBA8 buffer holds the quantized colour).
    color: Vec4,
    depth: f32,
}

/// The mutable buffers of one tile, handed to one thread.
///
/// Call [`TileMut::apply_clears`] before reading or writing them: until then they may hold
/// what was there before the last clear.
pub struct TileMut<'a> {
    /// Tile index.
    pub index: usize,
    /// Colour, `TILE·TILE` per sample, row-major, bottom row first, sample after sample.
    pub color: ColorTile<'a>,
    /// Depth, same layout.
    pub depth: &'a mut [f32],
    /// Coverage (draw and triangle of the last fragment written), when the framebuffer keeps it.
    pub coverage: Option<&'a mut [Coverage]>,
    /// Samples per pixel.
    pub samples: usize,
    pending: &'a mut Pending,
    clear_value: ClearValue,
}

impl TileMut<'_> {
    /// Writes the clears the tile is waiting for.
    pub fn apply_clears(&mut self) {
        let (p, v) = (*self.pending, self.clear_value);
        if p.color {
            match &mut self.color {
                ColorTile::Rgba8(b) => b.fill(pack_unorm8(v.color)),
                ColorTile::Rgba32F(b) => b.fill(v.color),
            }
            if let Some(cov) = &mut self.coverage {
                cov.fill(Coverage::default());
            }
        }
        if p.depth {
            self.depth.fill(v.depth);
        }
        *self.pending = Pending::default();
    }
}

impl Framebuffer {
    /// A `width`×`height` framebuffer, colour cleared to transparent black and depth to 1.0.
    pub fn new(width: u32, height: u32, format: ColorFormat) -> Result<Self, BadSize> {
        if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
            return Err(BadSize { width, height });
        }
        let grid = TileGrid::new(width, height);
        let n = grid.len() * TILE * TILE;
        let color = match format {
            ColorFormat::Rgba8Unorm => ColorBuffer::Rgba8(vec![[0; 4]; n]),
            ColorFormat::Rgba32Float => ColorBuffer::Rgba32F(vec![Vec4::ZERO; n]),
        };
        // Zeroed memory comes from the allocator untouched; depth 1.0 is a pending clear.
        let pending = vec![
            Pending {
                color: false,
                depth: true
            };
            grid.len()
        ];
        let clear_value = ClearValue {
            color: Vec4::ZERO,
            depth: 1.0,
        };
        Ok(Framebuffer {
            width,
            height,
            grid,
            format,
            samples: 1,
            color,
            depth: vec![0.0; n],
            coverage: None,
            pending,
            clear_value,
        })
    }

    /// Also keep a coverage buffer: which draw (its `object_id + 1`) and which of its triangles
    /// wrote each pixel (each sample) last.
    pub fn with_coverage(mut self) -> Self {
        self.coverage = Some(vec![Coverage::default(); self.depth.len()]);
        self
    }

    /// This framebuffer with `samples` samples per pixel (1, 4 or 8, at the standard positions
    /// of [`crate::multisample::positions`]), its contents cleared as [`Framebuffer::new`]
    /// leaves them; `None` for another count.
    pub fn with_samples(mut self, samples: usize) -> Option<Self> {
        crate::multisample::positions(samples)?;
        if samples == self.samples {
            // The buffers already have the size: pending clears leave what new buffers would.
            return Some(self.cleared_as_new());
        }
        let n = self.grid.len() * TILE * TILE * samples;
        self.color = match self.format {
            ColorFormat::Rgba8Unorm => ColorBuffer::Rgba8(vec![[0; 4]; n]),
            ColorFormat::Rgba32Float => ColorBuffer::Rgba32F(vec![Vec4::ZERO; n]),
        };
        self.depth = vec![0.0; n];
        if self.coverage.is_some() {
            self.coverage = Some(vec![Coverage::default(); n]);
        }
        self.pending.iter_mut().for_each(|p| {
            *p = Pending {
                color: true,
                depth: true,
            }
        });
        self.clear_value = ClearValue {
            color: Vec4::ZERO,
            depth: 1.0,
        };
        self.samples = samples;
        Some(self)
    }

    /// This framebuffer ready for another frame of its size, format and sample count, without
    /// allocating: its coverage buffer dropped and its contents as [`Framebuffer::new`] leaves
    /// them (the clears pending, as the deferred clears of every tile). A frame loop that hands
    /// each frame its predecessor's buffers writes to memory already mapped, not to fresh pages.
    pub fn recycled(mut self) -> Self {
        self.coverage = None;
        self.cleared_as_new()
    }

    /// Colour 0 and depth 1 pending on every tile (and so coverage 0 where it is kept).
    fn cleared_as_new(mut self) -> Self {
        self.clear_value = ClearValue {
            color: Vec4::ZERO,
            depth: 1.0,
        };
        self.pending.iter_mut().for_each(|p| {
            *p = Pending {
                color: true,
                depth: true,
            }
        });
        self
    }

    /// Samples per pixel.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The colour format.
    pub fn format(&self) -> ColorFormat {
        self.format
    }

    /// The tile grid.
    pub fn grid(&self) -> TileGrid {
        self.grid
    }

    /// `glClearColor` + `glClear(GL_COLOR_BUFFER_BIT)`, with the format's conversion; also
    /// resets coverage to 0. Deferred: see [`Framebuffer`].
    pub fn clear_color(&mut self, c: Vec4) {
        self.clear_value.color = match self.color {
            ColorBuffer::Rgba8(_) => quantize_unorm8(c),
            ColorBuffer::Rgba32F(_) => c,
        };
        self.pending.iter_mut().for_each(|p| p.color = true);
    }

    /// Runs `f` with the coverage buffer set aside, so that what it draws writes no coverage (as
    /// if none were kept), then puts the buffer back. A colour clear the buffer's tiles are
    /// waiting for resets their coverage first, as it would have when they were drawn.
    pub fn without_coverage<R>(&mut self, f: impl FnOnce(&mut Framebuffer) -> R) -> R {
        let Some(mut kept) = self.coverage.take() else {
            return f(self);
        };
        let per_tile = TILE * TILE * self.samples;
        for (tile, pending) in kept.chunks_mut(per_tile).zip(&self.pending) {
            if pending.color {
                tile.fill(Coverage::default());
            }
        }
        let out = f(self);
        self.coverage = Some(kept);
        out
    }

    /// `glClearDepth` + `glClear(GL_DEPTH_BUFFER_BIT)`; the value is clamped to [0, 1] as in GL.
    /// Deferred: see [`Framebuffer`].
    pub fn clear_depth(&mut self, d: f32) {
        self.clear_value.depth = if d.is_nan() { 0.0 } else { d.clamp(0.0, 1.0) };
        self.pending.iter_mut().for_each(|p| p.depth = true);
    }

    /// The clears pixel `i` of the tiled storage is waiting for.
    #[inline(always)]
    fn pending_at(&self, i: usize) -> Pending {
        self.pending[i / (TILE * TILE * self.samples)]
    }

    /// Index of sample 0 of window pixel `(x, y)` (origin lower left) in the tiled storage;
    /// sample `s` is `s·TILE²` further.
    #[inline(always)]
    fn offset(&self, x: u32, y: u32) -> usize {
        let (x, y) = (x as usize, y as usize);
        let tile = (y / TILE) * self.grid.cols + x / TILE;
        tile * TILE * TILE * self.samples + (y % TILE) * TILE + x % TILE
    }

    /// Index of sample `s` of window pixel `(x, y)`; panics for a sample the framebuffer does not
    /// have (it would read another tile's pixel).
    #[inline(always)]
    fn sample_offset(&self, x: u32, y: u32, s: usize) -> usize {
        assert!(
            s < self.samples,
            "sample {s} of a framebuffer with {} a pixel",
            self.samples
        );
        self.offset(x, y) + s * TILE * TILE
    }

    /// Colour of sample `s` at window pixel `(x, y)`, origin lower left.
    pub fn sample_color_at(&self, x: u32, y: u32, s: usize) -> Vec4 {
        let i = self.sample_offset(x, y, s);
        if self.pending_at(i).color {
            return self.clear_value.color;
        }
        match &self.color {
            ColorBuffer::Rgba8(b) => b.load(i),
            ColorBuffer::Rgba32F(b) => b.load(i),
        }
    }

    /// Colour at window pixel `(x, y)`, origin lower left; multisampled, its samples resolved
    /// (as [`Framebuffer::to_rgba8`] or [`Framebuffer::to_rgba32f`] does, by the format).
    pub fn color_at(&self, x: u32, y: u32) -> Vec4 {
        if self.samples == 1 {
            return self.sample_color_at(x, y, 0);
        }
        match &self.color {
            ColorBuffer::Rgba8(_) => unpack_unorm8(self.resolved_rgba8(x, y)),
            ColorBuffer::Rgba32F(_) => {
                crate::multisample::resolve_f32((0..self.samples).map(|s| self.sample_color_at(x, y, s)))
            }
        }
    }

    /// Pixel `(x, y)`'s samples resolved to 8 bits ([`crate::multisample::resolve_unorm8`]).
    fn resolved_rgba8(&self, x: u32, y: u32) -> [u8; 4] {
        let i = self.offset(x, y);
        match &self.color {
            _ if self.pending_at(i).color => pack_unorm8(self.clear_value.color),
            ColorBuffer::Rgba8(b) if self.samples == 1 => b[i],
            ColorBuffer::Rgba8(b) => {
                crate::multisample::resolve_unorm8((0..self.samples).map(|s| b[i + s * TILE * TILE]))
            }
            ColorBuffer::Rgba32F(_) => pack_unorm8(self.color_at(x, y)),
        }
    }

    /// Depth at window pixel `(x, y)`, origin lower left (multisampled: of sample 0).
    pub fn depth_at(&self, x: u32, y: u32) -> f32 {
        self.sample_depth_at(x, y, 0)
    }

    /// Depth of sample `s` at window pixel `(x, y)`.
    pub fn sample_depth_at(&self, x: u32, y: u32, s: usize) -> f32 {
        let i = self.sample_offset(x, y, s);
        if self.pending_at(i).depth {
            self.clear_value.depth
        } else {
            self.depth[i]
        }
    }

    /// Coverage at window pixel `(x, y)`: 0 for none, else `object_id + 1` (multisampled: of
    /// sample 0; [`Framebuffer::sample_coverage_top_down`] has every sample).
    pub fn coverage_at(&self, x: u32, y: u32) -> Option<u32> {
        self.coverage_record_at(x, y).map(|c| c.object)
    }

    /// The coverage record at window pixel `(x, y)`: draw and triangle (all 0 for none);
    /// multisampled, of sample 0.
    pub fn coverage_record_at(&self, x: u32, y: u32) -> Option<Coverage> {
        self.sample_coverage_record_at(x, y, 0)
    }

    /// The coverage record of sample `s` at window pixel `(x, y)`.
    pub fn sample_coverage_record_at(&self, x: u32, y: u32, s: usize) -> Option<Coverage> {
        let i = self.sample_offset(x, y, s);
        self.coverage.as_ref().map(|c| {
            if self.pending_at(i).color {
                Coverage::default()
            } else {
                c[i]
            }
        })
    }

    /// The buffers split into tiles, for parallel drawing. Each tile's pending clears are
    /// written by [`TileMut::apply_clears`], which drawing calls first.
    pub fn tiles_mut(&mut self) -> Vec<TileMut<'_>> {
        let n = TILE * TILE * self.samples;
        let colors: Box<dyn Iterator<Item = ColorTile<'_>>> = match &mut self.color {
            ColorBuffer::Rgba8(b) => Box::new(b.chunks_mut(n).map(ColorTile::Rgba8)),
            ColorBuffer::Rgba32F(b) => Box::new(b.chunks_mut(n).map(ColorTile::Rgba32F)),
        };
        let depths = self.depth.chunks_mut(n);
        let mut coverage: Box<dyn Iterator<Item = Option<&mut [Coverage]>>> = match &mut self.coverage {
            Some(c) => Box::new(c.chunks_mut(n).map(Some)),
            None => Box::new(std::iter::repeat_with(|| None)),
        };
        let (clear_value, samples) = (self.clear_value, self.samples);
        colors
            .zip(depths)
            .zip(self.pending.iter_mut())
            .enumerate()
            .map(|(index, ((color, depth), pending))| TileMut {
                index,
                color,
                depth,
                coverage: coverage.next().flatten(),
                samples,
                pending,
                clear_value,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests;
