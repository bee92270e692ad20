//! Triangle setup (GL 4.6 §13.8, §14.6): from clip space to exact integer edge equations.
//!
//! Input: a clipped triangle's three clip-space positions, the viewport, depth range and fill
//! rule. Output: a [`SetupTriangle`], or the reason it draws nothing.
//!
//! Steps, in the words of the spec:
//! 1. perspective division: `(xd, yd, zd) = (x, y, z) / w`;
//! 2. viewport transformation: `xw = (xd+1)·W/2 + x0`, `yw = (yd+1)·H/2 + y0`, and
//!    `zw = (f-n)/2·zd + (n+f)/2` (GL) or `zw = n + (f-n)·zd` (Vulkan depth);
//! 3. snapping `xw, yw` to [`SUBPIXEL_BITS`] fractional bits, as Mesa's drivers and the dEQP
//!    reference rasterizer do;
//! 4. the signed area from the snapped vertices, exactly, in integers: zero area draws nothing,
//!    its sign decides facing (and culling);
//! 5. three edge functions `E(X, Y) = a·X + b·Y + c`, exact in `i64`, oriented so that the
//!    inside is `E ≥ 0`, with the fill rule folded into `c` as a bias of one unit;
//! 6. the planes the per-pixel stages evaluate: window depth (linear in window space) and
//!    `λi/wi` for perspective-correct interpolation (§14.6.1).
//!
//! The integer range: the clip stage keeps window coordinates within ±2^20 pixels, so snapped
//! coordinates fit in 29 bits and every product and sum below fits in an `i64`.

use crate::interpolate::driver::DriverSetup;
use crate::interpolate::{VaryingPlanes, Varyings};
use crate::raster::{Coverage, RowWalk};
use crate::state::{FillRule, FrontFace};
use glam::{DVec4, Vec4};

/// Fractional bits of snapped window coordinates.
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in snapped units.
pub const ONE: i64 = 1 << SUBPIXEL_BITS;
/// Half a pixel in snapped units: pixel centres sit at `ONE·i + HALF`.
pub const HALF: i64 = ONE / 2;
/// Window coordinates stay within this many pixels of the origin (see the clip stage).
pub const GUARD_BAND_PIXELS: f64 = (1 << 20) as f64;

/// The window-space transformation of one draw.
#[derive(Clone, Copy, Debug)]
pub struct WindowTransform {
    /// `W/2`, `H/2`.
    pub half_size: (f64, f64),
    /// `x0 + W/2`, `y0 + H/2`.
    pub centre: (f64, f64),
    /// `zw = depth_scale·zd + depth_offset`.
    pub depth_scale: f64,
    /// See `depth_scale`.
    pub depth_offset: f64,
}

/// An edge function `E(X, Y) = a·X + b·Y + c` over snapped coordinates, inside where `E ≥ 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    /// `∂E/∂X`.
    pub a: i64,
    /// `∂E/∂Y`.
    pub b: i64,
    /// The constant, with the fill-rule bias (0 or -1) folded in.
    pub c: i64,
}

impl Edge {
    /// The value at snapped point `(x, y)`.
    #[inline(always)]
    pub fn at(&self, x: i64, y: i64) -> i64 {
        self.a * x + self.b * y + self.c
    }
}

/// A plane `v(i, j) = c + dx·i + dy·j` over pixel offsets `(i, j)` from the triangle's origin
/// pixel, evaluated at pixel centres.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Plane {
    /// Change per pixel in x.
    pub dx: f32,
    /// Change per pixel in y.
    pub dy: f32,
    /// Value at the origin pixel's centre.
    pub c: f32,
}

impl Plane {
    /// The value at pixel offset `(i, j)`.
    #[inline(always)]
    pub fn at(&self, i: f32, j: f32) -> f32 {
        self.c + self.dx * i + self.dy * j
    }

    /// The value at the start of row offset `j`: `c + dy·j`.
    #[inline(always)]
    pub fn row_start(&self, j: f32) -> f32 {
        self.c + self.dy * j
    }

    /// The value at column offset `i` of a row, from the row's start: `dx·i + row_start`. The
    /// per-pixel stages evaluate planes this way (row first), on every path.
    #[inline(always)]
    pub fn along_row(&self, row_start: f32, i: f32) -> f32 {
        self.dx * i + row_start
    }

    /// Four lanes of the plane at offsets `(i, j)`: `dx·i + (c + dy·j)`, lane for lane
    /// [`Plane::along_row`] of [`Plane::row_start`].
    #[inline(always)]
    pub fn along_rows4(&self, i: Vec4, j: Vec4) -> Vec4 {
        Vec4::splat(self.dx) * i + (Vec4::splat(self.c) + Vec4::splat(self.dy) * j)
    }
}

/// A triangle ready for rasterization.
#[derive(Clone, Copy, Debug)]
pub struct SetupTriangle<V> {
    /// Pixel bounding box, `[x0, x1) × [y0, y1)`, already cut to the scissor rectangle and to
    /// the rows its horizontal edges allow.
    pub bbox: [i32; 4],
    /// Which centres it covers, as the rasterizer finds them ([`Coverage::NONE`] in a
    /// multisampled draw, whose samples are tested against the edges [`setup_multisampled`]
    /// returns).
    pub coverage: Coverage,
    /// Window depth, linear in window space.
    pub z: Plane,
    /// `λk / wk` for `k = 0, 1, 2`: their normalized values are the perspective weights.
    pub q: [Plane; 3],
    /// Clip `w` of the three vertices, counter-clockwise (the order of `q`).
    pub w: [f32; 3],
    /// `gl_FrontFacing`.
    pub front_facing: bool,
    /// `Σ λk/wk`, that is `1/w` (`gl_FragCoord.w`), linear in window space.
    pub inv_w: Plane,
    /// The varyings as planes of `Σ λk·Vk/wk` (see [`crate::interpolate`]).
    pub planes: VaryingPlanes<V>,
    /// Index of the API triangle this came from (clipping may split one into several).
    pub primitive: u32,
}

/// Why a triangle draws nothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rejected {
    /// Its snapped area is zero (collinear or coincident vertices).
    ZeroArea,
    /// Face culling removed it.
    Culled,
    /// It covers no pixel centre inside the scissor rectangle, as far as setup finds: none is
    /// in its bounding box, its horizontal edges leave no row, or (a small triangle, whose
    /// centres setup tests one by one) none is inside.
    NoPixels,
}

/// Per-draw inputs of setup.
#[derive(Clone, Copy, Debug)]
pub struct SetupParams {
    /// The viewport and depth-range transformation.
    pub window: WindowTransform,
    /// The fill rule.
    pub fill_rule: FillRule,
    /// Which winding is front.
    pub front_face: FrontFace,
    /// Cull front faces.
    pub cull_front: bool,
    /// Cull back faces.
    pub cull_back: bool,
    /// The pixel rectangle that can be written: viewport ∩ scissor ∩ framebuffer, `[x0, x1) × [y0, y1)`.
    pub scissor: [i32; 4],
    /// A driver's interpolation arithmetic, when the draw models one (its triangles' planes
    /// are then in the driver's form; [`crate::interpolate::driver`]).
    pub driver: Option<DriverSetup>,
}

/// A vertex in window coordinates: snapped `X, Y`, window depth, and clip `w`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowVertex {
    /// Window x in snapped units (`ONE` per pixel).
    pub x: i64,
    /// Window y in snapped units, origin at the bottom.
    pub y: i64,
    /// Window depth `zw`.
    pub z: f64,
    /// Clip-space `w`, for perspective correction.
    pub w: f64,
}

/// Steps 1–3: a clip-space position (inside the clip volume) to window coordinates.
///
/// Computed once per vertex for triangles that need no clipping, shared by all its triangles.
#[inline]
pub fn to_window(p: DVec4, t: &WindowTransform) -> WindowVertex {
    let inv_w = 1.0 / p.w;
    let (xd, yd, zd) = (p.x * inv_w, p.y * inv_w, p.z * inv_w);
    let xw = xd * t.half_size.0 + t.centre.0;
    let yw = yd * t.half_size.1 + t.centre.1;
    // Round half away from zero. `f64::round` is a library call on baseline x86-64 (no SSE4.1);
    // adding ±½ and truncating is one instruction and, for the guard band's range, the same.
    let snap = |v: f64| {
        let s = v * ONE as f64;
        (s + 0.5f64.copysign(s)) as i64
    };
    WindowVertex {
        x: snap(xw),
        y: snap(yw),
        z: zd * t.depth_scale + t.depth_offset,
        w: p.w,
    }
}

/// Sets up one triangle from its three clip-space positions and varyings; its edge walks, if
/// it is walked, go to `walks` (its setup chunk's), which its coverage then indexes.
///
/// Inlined into the caller so that the triangle is built where it is stored: returned through
/// a call, it was built on the stack and copied (a `memmove` of the whole struct per triangle).
#[inline(always)]
pub fn setup_triangle<V: Varyings>(
    window: [&WindowVertex; 3],
    varyings: [&V; 3],
    (primitive, walks): (u32, &mut Vec<RowWalk>),
    params: &SetupParams,
    driver: Option<[[f32; 4]; 3]>,
) -> Result<SetupTriangle<V>, Rejected> {
    let api = (window, varyings);
    // Step 4: facing and culling; every triangle goes on counter-clockwise.
    let (front_facing, v, w, varyings, area) = face(window, varyings, params)?;
    let bbox = centre_bbox(&v, params.scissor).ok_or(Rejected::NoPixels)?;
    let unbiased = edges(&v);
    let edges = unbiased.map(|e| with_fill_rule(e, params.fill_rule));
    let (coverage, bbox) =
        Coverage::new(&edges, (v.map(|v| v.0), v.map(|v| v.1)), bbox, walks).ok_or(Rejected::NoPixels)?;
    // Step 6: the planes the per-pixel stages evaluate.
    let (z, q, affine) = planes(&unbiased, &v, &w, bbox, area);
    let inv_w = inv_w_plane(&q, affine);
    let planes = VaryingPlanes::new(varyings, q.map(|q| (q.c, q.dx, q.dy)));
    let (z, inv_w, planes) = driver_planes(params, api, driver).unwrap_or((z, inv_w, planes));
    Ok(SetupTriangle {
        bbox,
        coverage,
        z,
        q,
        w: w.map(|w| w as f32),
        inv_w,
        planes,
        front_facing,
        primitive,
    })
}

/// Sets up one triangle of a multisampled draw: as [`setup_triangle`], but its box holds every
/// pixel whose square the triangle's bounding box overlaps (a sample anywhere inside it may be
/// covered), its coverage is [`Coverage::NONE`], and its fill-rule biased edges come back beside it
/// for the per-sample test ([`crate::multisample::covered`]).
#[inline(always)]
pub fn setup_multisampled<V: Varyings>(
    window: [&WindowVertex; 3],
    varyings: [&V; 3],
    primitive: u32,
    params: &SetupParams,
    driver: Option<[[f32; 4]; 3]>,
) -> Result<(SetupTriangle<V>, [Edge; 3]), Rejected> {
    let api = (window, varyings);
    let (front_facing, v, w, varyings, area) = face(window, varyings, params)?;
    let bbox = square_bbox(&v, params.scissor).ok_or(Rejected::NoPixels)?;
    let unbiased = edges(&v);
    let (z, q, affine) = planes(&unbiased, &v, &w, bbox, area);
    let inv_w = inv_w_plane(&q, affine);
    let planes = VaryingPlanes::new(varyings, q.map(|q| (q.c, q.dx, q.dy)));
    let (z, inv_w, planes) = driver_planes(params, api, driver).unwrap_or((z, inv_w, planes));
    let tri = SetupTriangle {
        bbox,
        coverage: Coverage::NONE,
        z,
        q,
        w: w.map(|w| w as f32),
        inv_w,
        planes,
        front_facing,
        primitive,
    };
    Ok((tri, unbiased.map(|e| with_fill_rule(e, params.fill_rule))))
}

/// The depth, `1/w` and varyings planes in the driver's form, for a draw that models one and
/// the triangle's driver window positions `driver` (API order, as `window` and `varyings`).
#[allow(clippy::type_complexity)]
#[inline(always)]
fn driver_planes<V: Varyings>(
    params: &SetupParams,
    (window, varyings): ([&WindowVertex; 3], [&V; 3]),
    driver: Option<[[f32; 4]; 3]>,
) -> Option<(Plane, Plane, VaryingPlanes<V>)> {
    let (p, setup) = (driver?, params.driver?);
    let [a, b, c] = window;
    let ccw = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y) > 0;
    setup.planes(p, varyings, ccw)
}

/// The pixels `[x0, y0, x1, y1)` whose squares overlap the snapped vertices' bounding box, cut
/// to the scissor; `None` when none is left.
#[inline(always)]
fn square_bbox(v: &Snapped, s: [i32; 4]) -> Option<[i32; 4]> {
    let (xmin, xmax) = (v[0].0.min(v[1].0).min(v[2].0), v[0].0.max(v[1].0).max(v[2].0));
    let (ymin, ymax) = (v[0].1.min(v[1].1).min(v[2].1), v[0].1.max(v[1].1).max(v[2].1));
    let bbox = [
        (xmin >> SUBPIXEL_BITS).max(s[0] as i64) as i32,
        (ymin >> SUBPIXEL_BITS).max(s[1] as i64) as i32,
        ((xmax + ONE - 1) >> SUBPIXEL_BITS).min(s[2] as i64) as i32,
        ((ymax + ONE - 1) >> SUBPIXEL_BITS).min(s[3] as i64) as i32,
    ];
    (bbox[0] < bbox[2] && bbox[1] < bbox[3]).then_some(bbox)
}

/// Step 5: edge `k` runs from vertex `k+1` to vertex `k+2`; the inside is on its left.
#[inline(always)]
fn edges(v: &Snapped) -> [Edge; 3] {
    std::array::from_fn(|k| {
        let (p, q) = (v[(k + 1) % 3], v[(k + 2) % 3]);
        let (a, b) = (p.1 - q.1, q.0 - p.0);
        Edge {
            a,
            b,
            c: -(a * p.0 + b * p.1),
        }
    })
}

/// `Σ λk/wk`, that is `1/w`, as a plane; with one `w` (affine) the constant `1/w`, exactly.
#[inline(always)]
fn inv_w_plane(q: &[Plane; 3], affine: Option<f64>) -> Plane {
    match affine {
        Some(w) => Plane {
            dx: 0.0,
            dy: 0.0,
            c: (1.0 / w) as f32,
        },
        None => Plane {
            dx: q[0].dx + q[1].dx + q[2].dx,
            dy: q[0].dy + q[1].dy + q[2].dy,
            c: q[0].c + q[1].c + q[2].c,
        },
    }
}

/// The largest clip `w` whose `1/w` goes into a triangle's planes as it is (see [`planes`]).
const W_SCALED: f64 = 18_446_744_073_709_551_616.0; // 2^64

/// The largest ratio of two clip `w` of one triangle that its planes keep (see [`planes`]).
const W_RATIO: f64 = 1_048_576.0; // 2^20

/// The vertices in window coordinates, snapped: `(x, y, z)`.
type Snapped = [(i64, i64, f64); 3];

/// Step 4: the doubled signed area (exact; positive is counter-clockwise in GL's y-up window),
/// `gl_FrontFacing`, culling, and the vertices reordered counter-clockwise (swapping two flips
/// the winding). Returns facing, positions, `w`s, varyings and `|area|`.
#[allow(clippy::type_complexity)]
#[inline(always)]
fn face<'v, V: Varyings>(
    [a, b, c]: [&WindowVertex; 3],
    varyings: [&'v V; 3],
    params: &SetupParams,
) -> Result<(bool, Snapped, [f64; 3], [&'v V; 3], i64), Rejected> {
    let area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if area == 0 {
        return Err(Rejected::ZeroArea);
    }
    let ccw = area > 0;
    let front_facing = ccw == (params.front_face == FrontFace::Ccw);
    if (front_facing && params.cull_front) || (!front_facing && params.cull_back) {
        return Err(Rejected::Culled);
    }
    let (order, varyings) = if ccw {
        ([a, b, c], varyings)
    } else {
        ([a, c, b], [varyings[0], varyings[2], varyings[1]])
    };
    Ok((
        front_facing,
        order.map(|v| (v.x, v.y, v.z)),
        order.map(|v| v.w),
        varyings,
        area.abs(),
    ))
}

/// The bounding box `[x0, y0, x1, y1)` of the pixel centres inside the snapped vertices, cut
/// to the scissor; `None` when it holds no centre.
#[inline(always)]
fn centre_bbox(v: &Snapped, s: [i32; 4]) -> Option<[i32; 4]> {
    let (xmin, xmax) = (v[0].0.min(v[1].0).min(v[2].0), v[0].0.max(v[1].0).max(v[2].0));
    let (ymin, ymax) = (v[0].1.min(v[1].1).min(v[2].1), v[0].1.max(v[1].1).max(v[2].1));
    // Arithmetic shifts are floor divisions by ONE: the first centre at or right of `lo` is
    // ceil((lo - HALF) / ONE), the last at or left of `hi` is floor((hi - HALF) / ONE).
    let first_centre = |lo: i64| (lo - HALF + ONE - 1) >> SUBPIXEL_BITS;
    let last_centre = |hi: i64| (hi - HALF) >> SUBPIXEL_BITS;
    let bbox = [
        first_centre(xmin).max(s[0] as i64) as i32,
        first_centre(ymin).max(s[1] as i64) as i32,
        (last_centre(xmax) + 1).min(s[2] as i64) as i32,
        (last_centre(ymax) + 1).min(s[3] as i64) as i32,
    ];
    (bbox[0] < bbox[2] && bbox[1] < bbox[3]).then_some(bbox)
}

/// The edge with the fill rule's bias: a centre exactly on it is inside only if the edge owns
/// it (the edge's direction is `(dx, dy) = (b, -a)`).
#[inline(always)]
fn with_fill_rule(e: Edge, rule: FillRule) -> Edge {
    let (dx, dy) = (e.b, -e.a);
    let owns_centres_on_it = match rule {
        FillRule::Vulkan => dy < 0 || (dy == 0 && dx < 0),
        FillRule::Gl => dy < 0 || (dy == 0 && dx > 0),
    };
    Edge {
        c: e.c - i64::from(!owns_centres_on_it),
        ..e
    }
}

/// Step 6: `λk = Ek / area` (without the bias) as planes over pixel offsets from the bbox
/// origin, in f64; from them window depth (linear) and the three `λk/wk` planes.
#[inline(always)]
fn planes(
    unbiased: &[Edge; 3],
    v: &Snapped,
    w: &[f64; 3],
    bbox: [i32; 4],
    area: i64,
) -> (Plane, [Plane; 3], Option<f64>) {
    let (ox, oy) = (bbox[0] as i64 * ONE + HALF, bbox[1] as i64 * ONE + HALF);
    let inv_area = 1.0 / area as f64;
    let plane = |e: &Edge| {
        (
            (e.a * ONE) as f64 * inv_area,
            (e.b * ONE) as f64 * inv_area,
            e.at(ox, oy) as f64 * inv_area,
        )
    };
    // Written out: as `unbiased.map(plane)` it was compiled out of line (~70 instructions a
    // triangle more, callgrind on the 1M-triangle sphere).
    let lambda = [plane(&unbiased[0]), plane(&unbiased[1]), plane(&unbiased[2])];
    let (mut dx, mut dy, mut c) = (0.0, 0.0, 0.0);
    for (k, l) in lambda.iter().enumerate() {
        let s = v[k].2;
        dx += l.0 * s;
        dy += l.1 * s;
        c += l.2 * s;
    }
    let z = Plane {
        dx: dx as f32,
        dy: dy as f32,
        c: c as f32,
    };
    // The f32 planes of λ/w hold the perspective weights; two extremes would break them.
    // - One vertex more than W_RATIO times farther than another (no projection with near and far
    //   planes makes one; clipping near the guard band can): the far end's 1/w sinks below the
    //   planes' rounding, 1/w evaluates to 0 or less there and the varyings to ∞. The nearer w
    //   are raised to w_max/W_RATIO, which moves the weights only within 1/W_RATIO of the far
    //   vertex.
    // - Every w beyond 2^64: 1/w underflows (at w = 1e38 to zero, the varyings to 0/0). The w
    //   are scaled by one power of two, which keeps the weights exact (only their ratios count)
    //   and scales gl_FragCoord.w with them.
    // - A sliver whose λ reach far beyond [0, 1] at its bounding box's corner, with w that differ:
    //   Σ λk/wk evaluated in f32 cancels there below its smallest true value, 1/w_max, and the
    //   varyings blow up. Such a triangle is interpolated affinely (every w the largest, as with
    //   GLSL's `noperspective`), which its planes evaluate to within their rounding.
    let w_max = w[0].max(w[1]).max(w[2]);
    let mut w = w.map(|w| w.max(w_max / W_RATIO));
    let (width, height) = (f64::from(bbox[2] - bbox[0]), f64::from(bbox[3] - bbox[1]));
    let spread: f64 = (0..3)
        .map(|m| (lambda[m].2.abs() + lambda[m].0.abs() * width + lambda[m].1.abs() * height) / w[m])
        .sum();
    let affine = (w[0] != w[1] || w[1] != w[2]) && 64.0 * f64::from(f32::EPSILON) * spread > 1.0 / w_max;
    if affine {
        w = [w_max; 3];
    }
    let scale = if w_max > W_SCALED {
        2f64.powi(w_max.log2() as i32 - 64)
    } else {
        1.0
    };
    let q = std::array::from_fn(|m| {
        let (l, inv_w) = (lambda[m], scale / w[m]);
        Plane {
            dx: (l.0 * inv_w) as f32,
            dy: (l.1 * inv_w) as f32,
            c: (l.2 * inv_w) as f32,
        }
    });
    (z, q, affine.then_some(w_max / scale))
}

mod at;
#[cfg(test)]
mod tests;

pub use at::TrianglePixel;
