//! Loading errors of one-image environments: each an error, never a panic, in one line that
//! names the file and the fault, the size and the layout, or the limit.

use image::{Rgba32FImage, RgbaImage};
use prism::texture::layout::{MAX_IMAGE_SIDE, MAX_RESAMPLED_SIZE};
use prism::texture::{CubeMap, CubeMapError, ImageFault, Layout};

use super::temp_dir;

/// Asserts that `result` is an error whose one line names `file` and holds every one of `words`.
fn expect_error(result: Result<CubeMap, CubeMapError>, file: &str, words: &[&str]) {
    let text = result.expect_err(file).to_string();
    assert!(!text.contains('\n'), "{text:?} is not one line");
    assert!(text.contains(file), "{text:?} lacks {file:?}");
    for w in words {
        assert!(text.contains(w), "{text:?} lacks {w:?}");
    }
}

/// A blank PNG of `w`×`h` in `dir`.
fn blank_png(dir: &std::path::Path, name: &str, w: u32, h: u32) -> std::path::PathBuf {
    let path = dir.join(name);
    RgbaImage::new(w, h).save(&path).unwrap();
    path
}

/// A missing, garbled or truncated file is an error, never a panic, whose one line names the
/// file and the fault.
#[test]
fn unreadable_files_name_the_file_and_the_fault() {
    let dir = temp_dir("errors-files");
    expect_error(
        CubeMap::from_image(dir.join("absent.hdr"), None, None),
        "absent.hdr",
        &["does not exist"],
    );
    std::fs::write(dir.join("garbage.png"), b"this is not a png").unwrap();
    expect_error(
        CubeMap::from_image(dir.join("garbage.png"), None, None),
        "garbage.png",
        &["cannot decode"],
    );
    let truncated = std::fs::read(blank_png(&dir, "whole.png", 40, 30)).unwrap();
    std::fs::write(dir.join("truncated.png"), &truncated[..truncated.len() / 2]).unwrap();
    expect_error(
        CubeMap::from_image(dir.join("truncated.png"), None, None),
        "truncated.png",
        &["cannot decode"],
    );
}

/// An image of no layout's shape, or not the shape of the layout named, is an error that says
/// its size and what was expected.
#[test]
fn wrong_shapes_name_the_size_and_the_layout() {
    let dir = temp_dir("errors-shapes");
    let odd = blank_png(&dir, "odd.png", 10, 7);
    expect_error(
        CubeMap::from_image(&odd, None, None),
        "odd.png",
        &["10x7", "4:3", "3:4", "2:1"],
    );
    expect_error(
        CubeMap::from_image(&odd, Some(Layout::CrossHorizontal), None),
        "odd.png",
        &["10x7", "square faces", "cross-horizontal"],
    );
    let wide = blank_png(&dir, "wide.png", 40, 30);
    expect_error(
        CubeMap::from_image(&wide, Some(Layout::CrossVertical), None),
        "wide.png",
        &["3x4 square faces"],
    );
    expect_error(
        CubeMap::from_image(&wide, None, Some(8)),
        "wide.png",
        &["face size", "equirect"],
    );
    // An explicit equirect reads any aspect.
    assert_eq!(
        CubeMap::from_image(&odd, Some(Layout::Equirect), Some(2))
            .unwrap()
            .size(),
        2
    );
    let err = CubeMap::from_equirect(&Rgba32FImage::new(0, 0), 4).unwrap_err();
    assert!(
        matches!(
            err,
            CubeMapError::Image {
                fault: ImageFault::Empty,
                ..
            }
        ),
        "{err}"
    );
    let err = CubeMap::from_cross(&RgbaImage::new(8, 6), Layout::Equirect).unwrap_err();
    assert!(
        matches!(
            err,
            CubeMapError::Image {
                fault: ImageFault::NotACross,
                ..
            }
        ),
        "{err}"
    );
}

/// Face sizes out of range and images past the decoding limit are refused, naming the limit.
#[test]
fn sizes_past_the_limits_name_the_limit() {
    let dir = temp_dir("errors-limits");
    let panorama = blank_png(&dir, "panorama.png", 16, 8);
    let limit = MAX_RESAMPLED_SIZE.to_string();
    for size in [0, MAX_RESAMPLED_SIZE + 1, u32::MAX] {
        let what = size.to_string();
        expect_error(
            CubeMap::from_image(&panorama, None, Some(size)),
            "panorama.png",
            &[&what, &limit],
        );
    }
    let huge = blank_png(&dir, "huge.png", MAX_IMAGE_SIDE + 1, 1);
    expect_error(
        CubeMap::from_image(&huge, Some(Layout::Equirect), None),
        "huge.png",
        &["too large", "16384"],
    );
}
