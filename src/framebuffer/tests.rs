//! The framebuffer's own invariants: row order on readback, deferred clears, size checks.

use super::*;

#[test]
fn readback_flips_rows_once() {
    let mut fb = Framebuffer::new(70, 3, ColorFormat::Rgba32Float).unwrap();
    let i = fb.offset(69, 0);
    if let ColorBuffer::Rgba32F(b) = &mut fb.color {
        b[i] = Vec4::new(1.0, 0.0, 0.0, 1.0); // bottom-right in GL
    }
    let img = fb.to_rgba8();
    let last_row = 2 * 70 * 4;
    assert_eq!(&img[last_row + 69 * 4..last_row + 70 * 4], &[255, 0, 0, 255]);
}

/// A deferred clear reads back as written, on tiles drawn since and on tiles never touched,
/// and a tile's old contents never show through.
#[test]
fn deferred_clears_read_back_as_clears() {
    // Two tiles across, two up; the right and top ones partly outside the image.
    let t = TILE as u32;
    let (w, h) = (t + 36, t + 6);
    let mut fb = Framebuffer::new(w, h, ColorFormat::Rgba8Unorm).unwrap().with_coverage();
    assert_eq!(fb.depth_at(w - 1, h - 1), 1.0);
    // Scribble on every tile, then clear: nothing of the scribble may be seen.
    for mut t in fb.tiles_mut() {
        t.apply_clears();
        t.depth.fill(0.25);
        t.coverage.as_mut().unwrap().fill(Coverage {
            object: 7,
            primitive: 3,
        });
        if let ColorTile::Rgba8(c) = t.color {
            c.fill([9; 4]);
        }
    }
    fb.clear_color(Vec4::new(0.2, 0.4, 0.6, 1.0));
    fb.clear_depth(0.75);
    // Draw one pixel into tile 1 only (its bottom-left pixel, at x = TILE, y = 0).
    for mut t in fb.tiles_mut().into_iter().filter(|t| t.index == 1) {
        t.apply_clears();
        t.depth[0] = 0.5;
        if let ColorTile::Rgba8(c) = t.color {
            c[0] = [255, 0, 0, 255];
        }
    }
    let clear = quantize_unorm8(Vec4::new(0.2, 0.4, 0.6, 1.0));
    assert_eq!(
        (fb.color_at(t, 0), fb.depth_at(t, 0)),
        (Vec4::new(1.0, 0.0, 0.0, 1.0), 0.5)
    );
    for (x, y) in [(t + 1, 0), (0, 0), (w - 1, h - 1), (10, t + 1)] {
        assert_eq!(
            (fb.color_at(x, y), fb.depth_at(x, y), fb.coverage_at(x, y)),
            (clear, 0.75, Some(0)),
            "pixel {x},{y}"
        );
    }
    let rgba = fb.to_rgba8();
    assert_eq!(&rgba[..4], &pack_unorm8(clear));
    // Row 0 is the image's last row.
    assert_eq!(&rgba[(((h - 1) * w + t) * 4) as usize..][..4], &[255, 0, 0, 255]);
}

/// What is drawn with the coverage set aside writes none, and the buffer comes back as it was,
/// with the reset of a colour clear its tiles were still waiting for.
#[test]
fn coverage_set_aside_is_kept_as_it_was() {
    let t = TILE as u32;
    let mut fb = Framebuffer::new(2 * t, t, ColorFormat::Rgba8Unorm)
        .unwrap()
        .with_coverage();
    let mark = Coverage {
        object: 7,
        primitive: 3,
    };
    for mut tile in fb.tiles_mut() {
        tile.apply_clears();
        tile.coverage.as_mut().unwrap().fill(mark);
    }
    // Nothing pending: set aside and back, unchanged.
    fb.without_coverage(|_| ());
    assert_eq!(fb.coverage_record_at(0, 0), Some(mark));
    // A clear tile 0 is still waiting for when the buffer is set aside; tile 1 drawn since.
    fb.clear_color(Vec4::ZERO);
    for mut tile in fb.tiles_mut().into_iter().filter(|t| t.index == 1) {
        tile.apply_clears();
        tile.coverage.as_mut().unwrap().fill(mark);
    }
    fb.without_coverage(|fb| {
        for mut tile in fb.tiles_mut() {
            assert!(tile.coverage.is_none());
            tile.apply_clears();
        }
        assert_eq!(fb.coverage_at(0, 0), None);
    });
    assert_eq!(fb.coverage_at(0, 0), Some(0), "the clear's reset");
    assert_eq!(fb.coverage_record_at(t, 0), Some(mark));
}

#[test]
fn sizes_are_checked() {
    assert!(Framebuffer::new(0, 5, ColorFormat::default()).is_err());
    assert!(Framebuffer::new(MAX_SIDE + 1, 5, ColorFormat::default()).is_err());
    assert!(Framebuffer::new(MAX_SIDE, 1, ColorFormat::default()).is_ok());
}

/// The single-sampled RGBA8 readback copies tile rows; it must give the bytes that reading
/// each pixel gives, on partial tiles at the right and top and on tiles still waiting for
/// their clear.
#[test]
fn row_readback_is_the_pixel_readback() {
    let t = TILE as u32;
    for (w, h) in [(1, 1), (t, t), (2 * t + 5, t + 3), (t - 1, 2 * t + 1)] {
        let mut fb = Framebuffer::new(w, h, ColorFormat::Rgba8Unorm).unwrap();
        fb.clear_color(Vec4::new(0.1, 0.2, 0.3, 0.4));
        // Draw into every other tile; the rest keep their pending clear.
        for mut tile in fb.tiles_mut().into_iter().filter(|t| t.index % 2 == 0) {
            tile.apply_clears();
            if let ColorTile::Rgba8(c) = tile.color {
                for (k, px) in c.iter_mut().enumerate() {
                    *px = [k as u8, (k >> 8) as u8, tile.index as u8, 255];
                }
            }
        }
        let mut expected = Vec::new();
        for y in (0..h).rev() {
            for x in 0..w {
                expected.extend_from_slice(&fb.resolved_rgba8(x, y));
            }
        }
        assert_eq!(fb.to_rgba8(), expected, "{w}x{h}");
    }
}

/// A recycled framebuffer, and one given its own sample count again, reads back as a new one
/// (colour 0, depth 1, the recycled one without coverage), whatever was drawn and cleared in it.
#[test]
fn recycled_buffers_read_back_as_new_ones() {
    let t = TILE as u32;
    let (w, h) = (t + 3, 2 * t - 1);
    for samples in [1, 4] {
        for format in [ColorFormat::Rgba8Unorm, ColorFormat::Rgba32Float] {
            let new = Framebuffer::new(w, h, format).unwrap().with_samples(samples).unwrap();
            let dirty = || {
                let mut fb = Framebuffer::new(w, h, format)
                    .unwrap()
                    .with_coverage()
                    .with_samples(samples)
                    .unwrap();
                fb.clear_color(Vec4::new(1.0, 0.0, 1.0, 1.0));
                fb.clear_depth(0.25);
                // Draw into every other tile; the rest keep their pending clears.
                for mut tile in fb.tiles_mut().into_iter().filter(|t| t.index % 2 == 0) {
                    tile.apply_clears();
                    tile.depth.fill(0.5);
                    if let Some(c) = tile.coverage {
                        c.fill(Coverage {
                            object: 7,
                            primitive: 3,
                        });
                    }
                }
                fb
            };
            let at = format!("{samples} samples, {format:?}");
            let recycled = dirty().recycled();
            assert!(recycled.coverage.is_none(), "{at}");
            let again = dirty().with_samples(samples).unwrap();
            assert_eq!(again.coverage_top_down(), Some(vec![0; (w * h) as usize]), "{at}");
            for fb in [recycled, again] {
                assert_eq!(fb.to_rgba8(), new.to_rgba8(), "{at}");
                for (x, y) in (0..w).flat_map(|x| (0..h).map(move |y| (x, y))) {
                    assert_eq!(fb.depth_at(x, y), 1.0, "{at}: depth at ({x}, {y})");
                }
            }
        }
    }
}
