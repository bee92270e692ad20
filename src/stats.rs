//! What each stage did during a draw: counts, and time per stage.

use std::ops::AddAssign;
use std::time::Duration;

/// Counts per stage of one draw (or, summed, of a frame).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DrawStats {
    /// Vertices run through the vertex closure.
    pub vertices_shaded: u64,
    /// Triangles assembled from the index list.
    pub triangles_in: u64,
    /// Indices left over after the last whole triangle (ignored, as in GL).
    pub indices_ignored: u64,
    /// Triangles dropped because a vertex position was NaN or infinite.
    pub triangles_nonfinite: u64,
    /// Triangles entirely outside the clip volume.
    pub triangles_outside: u64,
    /// Triangles that crossed a clip plane and were cut.
    pub triangles_clipped: u64,
    /// Triangles that clipping produced (the pieces of the cut ones).
    pub clip_pieces: u64,
    /// Triangles (after clipping) with zero area once snapped.
    pub triangles_zero_area: u64,
    /// Triangles removed by face culling.
    pub triangles_culled: u64,
    /// Triangles that setup finds to cover no pixel centre of the scissor rectangle (see
    /// [`Rejected::NoPixels`](crate::setup::Rejected::NoPixels)).
    pub triangles_no_pixels: u64,
    /// Triangles handed to the rasterizer.
    pub triangles_rasterized: u64,
    /// Pixel centres covered (fragments generated).
    pub fragments_covered: u64,
    /// Fragments killed by the depth test.
    pub fragments_depth_failed: u64,
    /// Fragments that ran the fragment closure.
    pub fragments_shaded: u64,
    /// Fragments the closure discarded.
    pub fragments_discarded: u64,
    /// Fragments written to the framebuffer.
    pub fragments_written: u64,
}

impl AddAssign for DrawStats {
    fn add_assign(&mut self, o: DrawStats) {
        self.vertices_shaded += o.vertices_shaded;
        self.triangles_in += o.triangles_in;
        self.indices_ignored += o.indices_ignored;
        self.triangles_nonfinite += o.triangles_nonfinite;
        self.triangles_outside += o.triangles_outside;
        self.triangles_clipped += o.triangles_clipped;
        self.clip_pieces += o.clip_pieces;
        self.triangles_zero_area += o.triangles_zero_area;
        self.triangles_culled += o.triangles_culled;
        self.triangles_no_pixels += o.triangles_no_pixels;
        self.triangles_rasterized += o.triangles_rasterized;
        self.fragments_covered += o.fragments_covered;
        self.fragments_depth_failed += o.fragments_depth_failed;
        self.fragments_shaded += o.fragments_shaded;
        self.fragments_discarded += o.fragments_discarded;
        self.fragments_written += o.fragments_written;
    }
}

impl DrawStats {
    /// The counts as (name, value) rows, in pipeline order, for reports.
    pub fn rows(&self) -> [(&'static str, u64); 16] {
        [
            ("vertices shaded", self.vertices_shaded),
            ("triangles in", self.triangles_in),
            ("indices ignored", self.indices_ignored),
            ("triangles non-finite (dropped)", self.triangles_nonfinite),
            ("triangles outside (clipped away)", self.triangles_outside),
            ("triangles clipped", self.triangles_clipped),
            ("clip pieces", self.clip_pieces),
            ("triangles zero area", self.triangles_zero_area),
            ("triangles culled", self.triangles_culled),
            ("triangles covering no centre", self.triangles_no_pixels),
            ("triangles rasterized", self.triangles_rasterized),
            ("fragments covered", self.fragments_covered),
            ("fragments killed by depth", self.fragments_depth_failed),
            ("fragments shaded", self.fragments_shaded),
            ("fragments discarded", self.fragments_discarded),
            ("fragments written", self.fragments_written),
        ]
    }
}

/// Wall time per stage of one draw.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StageTimes {
    /// Vertex shading.
    pub vertex: Duration,
    /// Assembly, clipping and triangle setup.
    pub setup: Duration,
    /// Finding the tiles with triangles (the binning itself runs in the setup jobs, and is
    /// counted in `setup`).
    pub binning: Duration,
    /// Rasterization, interpolation, fragment shading and per-fragment operations, per tile.
    pub raster: Duration,
}

impl AddAssign for StageTimes {
    fn add_assign(&mut self, o: StageTimes) {
        self.vertex += o.vertex;
        self.setup += o.setup;
        self.binning += o.binning;
        self.raster += o.raster;
    }
}
