//! What the student examples share: where each writes its picture, and the test that the
//! picture in `docs/examples/` is the one the example draws.

// Each example uses the part it needs.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use image::RgbaImage;

/// The picture's path: the first argument, else `NAME.png` in the current folder.
pub fn output(name: &str) -> PathBuf {
    std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from(format!("{name}.png")), PathBuf::from)
}

/// Writes the picture as a PNG and says where.
pub fn write(picture: &RgbaImage, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    picture.save(path)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// `image` scaled up `k` times, each pixel a `k`×`k` block, so that single pixels show.
pub fn enlarged(image: &RgbaImage, k: u32) -> RgbaImage {
    RgbaImage::from_fn(image.width() * k, image.height() * k, |x, y| {
        *image.get_pixel(x / k, y / k)
    })
}

/// Asserts that `picture` is `docs/examples/NAME.png` pixel for pixel; `PRISM_BLESS=1` writes it.
#[cfg(test)]
pub fn assert_is_the_picture(picture: &RgbaImage, name: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("docs/examples/{name}.png"));
    if std::env::var("PRISM_BLESS").is_ok_and(|v| v == "1") {
        picture.save(&path).unwrap();
        return;
    }
    let golden = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (PRISM_BLESS=1 writes it)", path.display()))
        .to_rgba8();
    assert!(golden == *picture, "{name}: differs from {}", path.display());
}
