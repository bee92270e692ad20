//! Binning: which tiles each set-up triangle may touch, gathered per tile in API order.

use crate::setup::SetupTriangle;

/// Tile side in pixels. A 128×128 tile keeps its colour (64 KiB as RGBA8, 256 KiB as f32) and
/// depth (64 KiB) in L2. Larger tiles split fewer triangles (and spans) at tile edges: on the
/// benchmark sphere at 1024² (constant colour, two threads, alternated), 64×64 tiles drew in
/// 1.07–1.10 ms a frame, 128×64 in 1.03, 128×128 in 0.98–0.99; 256×256 was no faster and leaves
/// too few tiles to share out.
pub const TILE: usize = 128;

/// The tiles of a framebuffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TileGrid {
    /// Tiles across.
    pub cols: usize,
    /// Tiles up.
    pub rows: usize,
}

impl TileGrid {
    /// The grid covering a `width`×`height` framebuffer.
    pub fn new(width: u32, height: u32) -> Self {
        TileGrid {
            cols: (width as usize).div_ceil(TILE),
            rows: (height as usize).div_ceil(TILE),
        }
    }

    /// Number of tiles.
    pub fn len(&self) -> usize {
        self.cols * self.rows
    }

    /// True when the framebuffer has no pixels.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The pixel rectangle `[x0, x1) × [y0, y1)` of tile `t` (not cut to the framebuffer).
    pub fn rect(&self, t: usize) -> [i32; 4] {
        let (tx, ty) = ((t % self.cols) as i32, (t / self.cols) as i32);
        let s = TILE as i32;
        [tx * s, ty * s, tx * s + s, ty * s + s]
    }
}

/// Bits of a binned triangle's id that index into its setup chunk; the rest name the chunk.
/// Setup produces triangles in chunks (one per parallel job); binning refers to them where they
/// are instead of first copying them into one array (that copy was ~2% of a frame).
pub const CHUNK_BITS: u32 = 13;

/// One setup chunk's triangles sorted into the tiles their bounding boxes touch: per tile it
/// touches, a run of ids (for [`binned`]) in API order. Built by [`bin_chunk`].
#[derive(Debug, Default)]
pub struct ChunkBins {
    /// Per touched tile, in the order first touched: the tile and where its run ends in `ids`
    /// (it starts where the previous one ends).
    runs: Vec<(u32, u32)>,
    ids: Vec<u32>,
}

/// Bins the triangles of setup chunk `c` (fewer than `2^CHUNK_BITS`) into `out`: a counting
/// sort by tile, stable, so each tile's run keeps API order. Done per chunk, in parallel,
/// where setup leaves the chunk. `counts` is scratch, one zero per tile, left all zeros.
pub fn bin_chunk<V>(grid: &TileGrid, c: usize, chunk: &[SetupTriangle<V>], counts: &mut [u32], out: &mut ChunkBins) {
    debug_assert!(chunk.len() < 1 << CHUNK_BITS);
    debug_assert!(counts.len() == grid.len() && counts.iter().all(|&n| n == 0));
    // Count per tile, noting each tile when first touched. Neighbouring triangles mostly
    // share a tile, so the count of the current tile is kept in a register until the tile
    // changes (an add to memory per pair would chain each on the last).
    let runs = &mut out.runs;
    runs.clear();
    let (mut last, mut n) = (usize::MAX, 0);
    each_pair(grid, c, chunk, |tile, _| {
        if tile == last {
            n += 1;
        } else {
            if last != usize::MAX {
                counts[last] += n;
            }
            if counts[tile] == 0 {
                runs.push((tile as u32, 0));
            }
            (last, n) = (tile, 1);
        }
    });
    if last != usize::MAX {
        counts[last] += n;
    }
    // Where each run ends; `counts` becomes each run's next free slot.
    let mut end = 0;
    for (tile, run_end) in runs.iter_mut() {
        let n = counts[*tile as usize];
        counts[*tile as usize] = end;
        end += n;
        *run_end = end;
    }
    // Place the ids, the current tile's slot in a register likewise.
    let ids = &mut out.ids;
    ids.clear();
    ids.resize(end as usize, 0);
    let (mut last, mut at) = (usize::MAX, 0);
    each_pair(grid, c, chunk, |tile, id| {
        if tile != last {
            if last != usize::MAX {
                counts[last] = at;
            }
            (last, at) = (tile, counts[tile]);
        }
        ids[at as usize] = id;
        at += 1;
    });
    for &(tile, _) in runs.iter() {
        counts[tile as usize] = 0;
    }
}

/// Calls `f(tile, id)` for each tile each triangle's bounding box touches, in API order.
#[inline(always)]
fn each_pair<V>(grid: &TileGrid, c: usize, chunk: &[SetupTriangle<V>], mut f: impl FnMut(usize, u32)) {
    const SHIFT: u32 = TILE.trailing_zeros();
    for (i, t) in chunk.iter().enumerate() {
        let id = bin_id(c, i);
        // Setup leaves a non-empty box inside the framebuffer: non-negative, x0 < x1, y0 < y1.
        debug_assert!(t.bbox[0] >= 0 && t.bbox[1] >= 0 && t.bbox[0] < t.bbox[2] && t.bbox[1] < t.bbox[3]);
        let [x0, y0, x1, y1] = t.bbox.map(|v| v as u32);
        let (tx0, tx1) = ((x0 >> SHIFT) as usize, ((x1 - 1) >> SHIFT) as usize + 1);
        let (ty0, ty1) = ((y0 >> SHIFT) as usize, ((y1 - 1) >> SHIFT) as usize + 1);
        if tx1 - tx0 == 1 && ty1 - ty0 == 1 {
            // Most triangles: one tile (without this path bin_chunk ran 12 % more instructions
            // on the benchmark sphere, callgrind).
            f(ty0 * grid.cols + tx0, id);
            continue;
        }
        for ty in ty0..ty1 {
            for tx in tx0..tx1 {
                f(ty * grid.cols + tx, id);
            }
        }
    }
}

/// Each tile's triangles in API order, as the runs the chunks' [`ChunkBins`] hold for it, in
/// chunk order. Memory and time are linear in the number of runs (at most the number of
/// `(tile, triangle)` pairs), whatever the number of chunks and tiles: per-chunk lists for
/// every tile cost chunks × tiles (2^22 copies of one triangle binned in 105 ms at 4096², in
/// 1958 ms with a 4.3 GB peak at 16384²; now under 1 ms: `benches/binning.rs`).
#[derive(Debug, Default)]
pub struct TileBins {
    /// Tile `t`'s runs are `runs[starts[t]..starts[t + 1]]`.
    starts: Vec<usize>,
    next: Vec<usize>,
    /// A run: its chunk and its `[start, end)` in that chunk's ids.
    runs: Vec<(u32, u32, u32)>,
}

impl TileBins {
    /// Gathers the chunks' runs by tile (a counting sort over the runs, stable: chunk order).
    pub fn gather(&mut self, tiles: usize, chunks: &[ChunkBins]) {
        self.starts.clear();
        self.starts.resize(tiles + 1, 0);
        for &(tile, _) in chunks.iter().flat_map(|c| &c.runs) {
            self.starts[tile as usize + 1] += 1;
        }
        for t in 0..tiles {
            self.starts[t + 1] += self.starts[t];
        }
        self.next.clear();
        self.next.extend_from_slice(&self.starts[..tiles]);
        self.runs.clear();
        self.runs.resize(self.starts[tiles], (0, 0, 0));
        for (c, chunk) in chunks.iter().enumerate() {
            let mut start = 0;
            for &(tile, end) in &chunk.runs {
                let at = &mut self.next[tile as usize];
                self.runs[*at] = (c as u32, start, end);
                *at += 1;
                start = end;
            }
        }
    }

    /// True when no triangle touches tile `t`.
    #[inline]
    pub fn is_empty(&self, t: usize) -> bool {
        self.starts[t] == self.starts[t + 1]
    }

    /// How many triangles tile `t` lists.
    pub fn count(&self, t: usize, chunks: &[ChunkBins]) -> usize {
        self.list(t, chunks).map(<[u32]>::len).sum()
    }

    /// Tile `t`'s triangles, as runs of ids for [`binned`], in API order.
    #[inline]
    pub fn list<'a>(&'a self, t: usize, chunks: &'a [ChunkBins]) -> impl Iterator<Item = &'a [u32]> + 'a {
        self.runs[self.starts[t]..self.starts[t + 1]]
            .iter()
            .map(move |&(c, start, end)| &chunks[c as usize].ids[start as usize..end as usize])
    }
}

/// The id of triangle `i` of setup chunk `c`, as bins hold it ([`binned`] reads it back).
#[inline(always)]
pub fn bin_id(c: usize, i: usize) -> u32 {
    ((c as u32) << CHUNK_BITS) | i as u32
}

/// The triangle a bin's id names.
#[inline(always)]
pub fn binned<V>(chunks: &[Vec<SetupTriangle<V>>], id: u32) -> &SetupTriangle<V> {
    binned_in(chunks, id)
}

/// The vector kept beside the triangles of a binned triangle's setup chunk (the chunk's edge
/// walks, which the triangle's coverage indexes).
#[inline(always)]
pub fn chunk_of<T>(chunks: &[Vec<T>], id: u32) -> &[T] {
    &chunks[(id >> CHUNK_BITS) as usize]
}

/// What a bin's id names in per-chunk vectors kept beside the triangles (a multisampled
/// draw's edges).
#[inline(always)]
pub fn binned_in<T>(chunks: &[Vec<T>], id: u32) -> &T {
    &chunk_of(chunks, id)[(id & ((1 << CHUNK_BITS) - 1)) as usize]
}
