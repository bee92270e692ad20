//! `prism truth`: the analytic reference image of a scene (crate prism-truth, docs/truth.md),
//! to PNG and with `--float` to EXR, both written atomically; `--converge` renders 8×8 and
//! 16×16 samples a pixel and prints how far apart they are; `--against IMAGE.png` (repeatable)
//! compares an image (prism's render of the same scene) with the reference through the oracle.

use std::path::Path;
use std::time::Instant;

use prism_oracle::{Rgba8Image, Tolerance};
use prism_truth::{Difference, TruthImage, TruthScene};

use crate::CliResult;
use crate::args::TruthArgs;
use crate::scene_input::load_with_overrides;

/// `prism truth`: the reference, then the convergence and the comparison when asked for.
pub fn truth_command(a: TruthArgs) -> CliResult<()> {
    let scene = load_with_overrides(a.scene.as_deref(), &a.overrides)?;
    let truth = TruthScene::new(&scene)?;
    let against: Vec<Rgba8Image> = a.against.iter().map(|p| read_png(p)).collect::<CliResult<_>>()?;
    let start = Instant::now();
    let (image, spp) = if a.converge {
        let c = prism_truth::converge(&truth)?;
        println!("{}: convergence, 8x8 against 16x16 samples a pixel:", scene.file);
        println!("  all pixels:              {}", describe(&c.all));
        println!("  away from silhouettes:   {}", describe(&c.interior));
        (c.image, 16)
    } else {
        (truth.render(a.spp)?, a.spp)
    };
    let seconds = start.elapsed().as_secs_f64();
    image.write_png(&a.output)?;
    if let Some(exr) = &a.float {
        image.write_exr(exr)?;
    }
    eprintln!(
        "prism: wrote {} ({}x{}, {spp}x{spp} samples a pixel, {seconds:.1} s)",
        a.output.display(),
        image.width,
        image.height
    );
    for (other, path) in against.iter().zip(&a.against) {
        compare(&image, other, path)?;
    }
    Ok(())
}

/// `PSNR 61.20 dB, max 0.0123 (3.1/255), 262144 pixels`.
fn describe(d: &Difference) -> String {
    format!(
        "PSNR {:.2} dB, max {:.4} ({:.1}/255), {} pixels",
        d.psnr_db,
        d.max_abs,
        d.max_abs * 255.0,
        d.pixels
    )
}

/// Reads an 8-bit RGBA PNG for `--against`.
fn read_png(path: &Path) -> CliResult<Rgba8Image> {
    let image = image::open(path)
        .map_err(|e| format!("--against: {}: {e}", path.display()))?
        .into_rgba8();
    let (width, height) = image.dimensions();
    Ok(Rgba8Image {
        width,
        height,
        data: image.into_raw(),
    })
}

/// `--against`: the image against the reference's 8-bit form, by the oracle's metrics.
fn compare(truth: &TruthImage, other: &Rgba8Image, path: &Path) -> CliResult<()> {
    let reference = Rgba8Image {
        width: truth.width,
        height: truth.height,
        data: truth.to_rgba8(),
    };
    let report = prism_oracle::compare(&reference, other, &Tolerance::exact())
        .map_err(|e| format!("--against: {}: {e}", path.display()))?;
    let psnr = report
        .psnr_db
        .map_or("infinite (identical)".to_string(), |p| format!("{p:.2} dB"));
    println!("{} against the reference:", path.display());
    println!(
        "  PSNR {psnr}   max {}/255   mean {:.3}/255   FLIP mean {:.4}   identical pixels {:.1} %",
        report.channels.max(),
        report.channels.max_mean(),
        report.flip.mean,
        100.0 * report.identical_fraction
    );
    let near = truth.near_silhouette();
    let (a, b) = (
        TruthImage::from_rgba8(truth.width, truth.height, &reference.data),
        TruthImage::from_rgba8(other.width, other.height, &other.data),
    );
    let interior = a.difference(&b, |k| !near[k]);
    println!("  away from silhouettes:   {}", describe(&interior));
    Ok(())
}
