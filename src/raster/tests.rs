use super::*;
use crate::setup::{Plane, SetupTriangle};

/// The triangle as setup makes it from its biased `edges` and snapped vertices `v`, within
/// `bbox`: the box cut to the centres inside the vertices, and its coverage (a mask for a
/// small one, else an index into the edge walks returned beside it).
fn tri(edges: [Edge; 3], v: [(i64, i64); 3], bbox: [i32; 4]) -> (SetupTriangle<()>, Vec<RowWalk>) {
    let (xs, ys) = (v.map(|v| v.0), v.map(|v| v.1));
    let first = |lo: i64| ((lo - HALF + ONE - 1) >> SUBPIXEL_BITS) as i32;
    let end = |hi: i64| ((hi - HALF) >> SUBPIXEL_BITS) as i32 + 1;
    let (min, max) = (
        |v: [i64; 3]| v[0].min(v[1]).min(v[2]),
        |v: [i64; 3]| v[0].max(v[1]).max(v[2]),
    );
    let centres = [
        first(min(xs)).max(bbox[0]),
        first(min(ys)).max(bbox[1]),
        end(max(xs)).min(bbox[2]),
        end(max(ys)).min(bbox[3]),
    ];
    let mut walks = Vec::new();
    let set_up = (centres[0] < centres[2] && centres[1] < centres[3])
        .then(|| Coverage::new(&edges, (xs, ys), centres, &mut walks))
        .flatten();
    let (coverage, bbox) = set_up.unwrap_or((Coverage::NONE, [bbox[0], bbox[1], bbox[0], bbox[1]]));
    (boxed(bbox, coverage), walks)
}

/// A triangle with box `bbox` and `coverage`, for the tests of spans and bins.
fn boxed(bbox: [i32; 4], coverage: Coverage) -> SetupTriangle<()> {
    SetupTriangle {
        bbox,
        coverage,
        z: Plane::default(),
        q: [Plane::default(); 3],
        w: [1.0; 3],
        inv_w: Plane::default(),
        planes: crate::interpolate::VaryingPlanes { c: (), dx: (), dy: () },
        front_facing: true,
        primitive: 0,
    }
}

/// The edges of the counter-clockwise triangle `v` (snapped units) as setup builds them,
/// with fill-rule biases `bias` (edge `k` runs from vertex `k+1` to `k+2`); of a clockwise one,
/// edges that enclose nothing.
pub(crate) fn edges_of(v: [(i64, i64); 3], bias: [i64; 3]) -> [Edge; 3] {
    std::array::from_fn(|k| {
        let (p, q) = (v[(k + 1) % 3], v[(k + 2) % 3]);
        let (a, b) = (p.1 - q.1, q.0 - p.0);
        Edge {
            a,
            b,
            c: -(a * p.0 + b * p.1) - bias[k],
        }
    })
}

/// Spans against testing every centre, on random triangles (thin slivers, vertices on pixel
/// centres, horizontal edges, every bias combination) and on tiles that start above the
/// first row, at the middle vertex's row or between (where walks are advanced, not stepped).
#[test]
fn span_bounds_match_per_pixel_tests() {
    let mut bits = crate::xorshift(0x9e37_79b9_7f4a_7c15);
    let mut next = move |n: i64| (bits() % (2 * n as u64 + 1)) as i64 - n;
    let (mut checked, mut masks) = (0, 0);
    for k in 0..4000 {
        // Vertices around the 64×64 block: anywhere, or on pixel centres (where the middle
        // vertex's row is a centre row), some pairs sharing a y (horizontal edges), some
        // nearly collinear.
        let mut v: [(i64, i64); 3] = std::array::from_fn(|_| (next(40 * ONE) + 32 * ONE, next(40 * ONE) + 32 * ONE));
        if k % 4 == 1 {
            // A small triangle (set up as a mask), within MASK_SIZE pixels each way.
            let r = (MASK_SIZE * ONE - 1) / 2;
            v = std::array::from_fn(|_| (v[0].0 + next(r), v[0].1 + next(r)));
        }
        if k % 3 == 0 {
            v = v.map(|(x, y)| ((x & !(ONE - 1)) + HALF, (y & !(ONE - 1)) + HALF));
        }
        if k % 7 == 0 {
            v[1].1 = v[0].1;
        }
        if k % 5 == 0 {
            // A sliver: the third vertex just off the line through the other two.
            let t = next(ONE) as f64 / ONE as f64;
            v[2] = (
                v[0].0 + ((v[1].0 - v[0].0) as f64 * t) as i64 + next(2),
                v[0].1 + ((v[1].1 - v[0].1) as f64 * t) as i64 + next(2),
            );
        }
        let area = (v[1].0 - v[0].0) * (v[2].1 - v[0].1) - (v[2].0 - v[0].0) * (v[1].1 - v[0].1);
        if area == 0 {
            continue;
        }
        if area < 0 {
            v.swap(1, 2);
        }
        let bias = [k & 1, (k >> 1) & 1, (k >> 2) & 1].map(|b| b as i64);
        let edges = edges_of(v, bias);
        let (t, walks) = tri(edges, v, [0, 0, 64, 64]);
        masks += usize::from(matches!(t.coverage, Coverage::Mask(_)));
        // Rows from the middle vertex's row (and one either side) up, and fixed cuts.
        let mut ys: Vec<i32> = v
            .iter()
            .flat_map(|&(_, y)| (-1..=1).map(move |d| ((y - HALF + ONE - 1) >> SUBPIXEL_BITS) as i32 + d))
            .filter(|y| (0..64).contains(y))
            .collect();
        ys.extend([0, 17, 40, 63]);
        for y0 in ys {
            // Small triangles also cut on the left near their first vertex.
            let left = if k % 4 == 1 {
                ((v[0].0 >> SUBPIXEL_BITS) as i32 - 1 + y0 % 3).clamp(0, 63)
            } else {
                (y0 % 7) * (k % 2)
            };
            let rect = [left, y0, 64 - (y0 % 5), 64];
            let mut covered = vec![false; 64 * 64];
            spans(&t, &walks, rect, |y, x0, x1| {
                for x in x0..x1 {
                    assert!(!covered[y as usize * 64 + x as usize], "pixel {x},{y} twice");
                    covered[y as usize * 64 + x as usize] = true;
                }
            });
            for y in 0..64 {
                for x in 0..64 {
                    let (cx, cy) = (x as i64 * ONE + HALF, y as i64 * ONE + HALF);
                    let in_rect =
                        x >= rect[0] as usize && x < rect[2] as usize && y >= rect[1] as usize && y < rect[3] as usize;
                    let inside = in_rect && edges.iter().all(|e| e.at(cx, cy) >= 0);
                    assert_eq!(
                        covered[y * 64 + x],
                        inside,
                        "pixel {x},{y} of {v:?} (bias {bias:?}) in {rect:?}"
                    );
                    checked += usize::from(inside);
                }
            }
        }
    }
    assert!(checked > 1_000_000, "{checked} covered pixels checked");
    assert!(masks > 500, "{masks} triangles set up as masks");
}

/// The case the split row exists for: a centre exactly on the middle vertex, which only
/// the lower edge's bias excludes.
#[test]
fn centre_on_the_middle_vertex_is_bounded_by_both_edges() {
    let c = |x: i64, y: i64| (x * ONE + HALF, y * ONE + HALF);
    // M = (0, 5) is the left vertex between (3, 10) above and (6, 0) below (pixel units).
    let v = [c(6, 0), c(3, 10), c(0, 5)];
    for bias in [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]] {
        let edges = edges_of(v, bias);
        let (t, walks) = tri(edges, v, [0, 0, 16, 16]);
        let mut hit = false;
        spans(&t, &walks, [0, 0, 16, 16], |y, x0, x1| {
            hit |= y == 5 && (x0..x1).contains(&0)
        });
        let inside = edges.iter().all(|e| e.at(HALF, 5 * ONE + HALF) >= 0);
        assert_eq!(hit, inside, "bias {bias:?}");
    }
}

#[test]
fn floor_div_is_exact() {
    for (n, d) in [
        (7, 2),
        (-7, 2),
        (0, 5),
        (-1, 5),
        (5, 5),
        (-5, 5),
        (1 << 60, 3),
        (-(1 << 60) - 7, 256 * 1000),
        (123_456_789_012, 256),
    ] {
        let (q, r) = floor_div(n, d);
        assert_eq!((q, r), (n.div_euclid(d), n.rem_euclid(d)), "{n} / {d}");
    }
}

#[test]
fn bins_keep_api_order_and_cover_the_bbox() {
    // Four tiles across, two up; a wide triangle over the first three of the bottom row and
    // a tall one over the edge between the first two columns, in both rows.
    let t = TILE as i32;
    let grid = TileGrid::new(3 * t as u32 + 8, t as u32 + 36);
    assert_eq!((grid.cols, grid.rows), (4, 2));
    let tris = vec![
        vec![boxed([10, 10, 2 * t + 22, 20], Coverage::NONE)],
        vec![boxed([t - 4, 0, t + 6, t + 36], Coverage::NONE)],
    ];
    let mut chunk_bins = [ChunkBins::default(), ChunkBins::default()];
    let mut counts = vec![0; grid.len()];
    for (c, b) in chunk_bins.iter_mut().enumerate() {
        bin_chunk(&grid, c, &tris[c], &mut counts, b);
    }
    let one = 1 << CHUNK_BITS;
    assert_eq!(binned(&tris, one).bbox, [t - 4, 0, t + 6, t + 36]);
    // Each tile's list: the chunks' lists in order, as ids of chunk 0 or 1.
    let mut gathered = TileBins::default();
    gathered.gather(grid.len(), &chunk_bins);
    let bins: Vec<Vec<u32>> = (0..grid.len())
        .map(|k| {
            gathered
                .list(k, &chunk_bins)
                .flatten()
                .map(|&id| u32::from(id >= one))
                .collect()
        })
        .collect();
    assert_eq!(bins[0], vec![0, 1]);
    assert_eq!(bins[1], vec![0, 1]);
    assert_eq!(bins[2], vec![0]);
    assert_eq!(bins[grid.cols + 1], vec![1]);
    assert!(bins[3].is_empty());
    assert!(gathered.is_empty(3) && !gathered.is_empty(0));
}

#[test]
fn bins_equal_a_filter_of_every_triangle_by_tile() {
    // Many chunks of random boxes, small and large, over a 9 × 7 grid with ragged edges:
    // each tile's list is exactly the triangles whose box touches it, in API order.
    let t = TILE as i32;
    let (w, h) = (8 * t + 5, 6 * t + 77);
    let grid = TileGrid::new(w as u32, h as u32);
    let mut bits = crate::xorshift(0x2545_f491_4f6c_dd1d);
    let mut next = move |n: i32| (bits() % n as u64) as i32;
    let chunks: Vec<Vec<SetupTriangle<()>>> = (0..37)
        .map(|_| {
            (0..next(60))
                .map(|_| {
                    let size = if next(8) == 0 { 4 * t } else { 40 };
                    let (x0, y0) = (next(w), next(h));
                    let (x1, y1) = ((x0 + 1 + next(size)).min(w), (y0 + 1 + next(size)).min(h));
                    boxed([x0, y0, x1, y1], Coverage::NONE)
                })
                .collect()
        })
        .collect();
    let mut bins: Vec<ChunkBins> = (0..chunks.len()).map(|_| ChunkBins::default()).collect();
    let mut counts = vec![0; grid.len()];
    let mut gathered = TileBins::default();
    // Twice, so reused buffers are checked too.
    for _ in 0..2 {
        for (c, b) in bins.iter_mut().enumerate() {
            bin_chunk(&grid, c, &chunks[c], &mut counts, b);
        }
        assert!(counts.iter().all(|&n| n == 0));
        gathered.gather(grid.len(), &bins);
        for k in 0..grid.len() {
            let [rx0, ry0, rx1, ry1] = grid.rect(k);
            let want: Vec<u32> = (0..chunks.len())
                .flat_map(|c| (0..chunks[c].len()).map(move |i| bin_id(c, i)))
                .filter(|&id| {
                    let [x0, y0, x1, y1] = binned(&chunks, id).bbox;
                    x0 < rx1 && rx0 < x1 && y0 < ry1 && ry0 < y1
                })
                .collect();
            assert_eq!(
                gathered.list(k, &bins).flatten().copied().collect::<Vec<_>>(),
                want,
                "tile {k}"
            );
            assert_eq!(gathered.is_empty(k), want.is_empty());
        }
    }
}
