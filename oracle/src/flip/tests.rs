//! FLIP against the numbers NVIDIA's reference implementation gives for the same images (its
//! C++ through the `nv-flip` 0.1.2 bindings, on x86-64 Linux with glibc), and against the
//! properties and closed forms the metric has.

use super::{DEFAULT_PIXELS_PER_DEGREE, WeightedPercentiles, error_map, filters, magma_rgb8};

/// lowbias32, an integer hash: the test images' noise.
fn hash(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    x
}

/// `w`×`h` RGB noise, every byte from `hash`.
fn noise(w: usize, h: usize, seed: u32) -> Vec<u8> {
    (0..w * h * 3)
        .map(|i| hash(i as u32 ^ seed.wrapping_mul(0x9e37_79b9)) as u8)
        .collect()
}

/// A smooth `w`×`h` gradient: red along x, green along y, blue along the diagonal.
fn gradient(w: usize, h: usize) -> Vec<u8> {
    let mut rgb = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        for x in 0..w {
            rgb.extend([x * 255 / (w - 1), y * 255 / (h - 1), (x + y) * 255 / (w + h - 2)].map(|v| v as u8));
        }
    }
    rgb
}

/// `rgb` with every byte moved by up to `amount` either way.
fn perturbed(rgb: &[u8], seed: u32, amount: u32) -> Vec<u8> {
    let offset = |i: usize| (hash(i as u32 ^ seed) % (2 * amount + 1)) as i32 - amount as i32;
    rgb.iter()
        .enumerate()
        .map(|(i, &v)| (v as i32 + offset(i)).clamp(0, 255) as u8)
        .collect()
}

fn flip(reference: &[u8], test: &[u8], w: usize, h: usize) -> Vec<f32> {
    error_map(reference, test, w, h, DEFAULT_PIXELS_PER_DEGREE)
}

/// The mean (summed in `f64`, as the oracle reports it), the weighted percentiles 50, 90, 95
/// and 99, and the max.
fn stats(map: &[f32]) -> [f32; 6] {
    let mean = (map.iter().map(|&e| e as f64).sum::<f64>() / map.len() as f64) as f32;
    let p = WeightedPercentiles::new(map);
    let max = map.iter().copied().fold(0.0, f32::max);
    [mean, p.get(0.5), p.get(0.9), p.get(0.95), p.get(0.99), max]
}

/// An FNV-style hash of every error's bit pattern, in order: pins a whole map.
fn checksum(map: &[f32]) -> u64 {
    map.iter().fold(0xcbf2_9ce4_8422_2325, |h, e| {
        (h ^ e.to_bits() as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// `map` at the first, the middle and the last pixel.
fn probes(map: &[f32]) -> [f32; 3] {
    [map[0], map[map.len() / 2], map[map.len() - 1]]
}

#[test]
fn noise_pair_gives_the_reference_numbers() {
    let map = flip(&noise(13, 11, 1), &noise(13, 11, 2), 13, 11);
    assert_eq!(
        stats(&map),
        [0.50179774, 0.5315546, 0.69258845, 0.76426655, 0.9452953, 0.9452953]
    );
    assert_eq!(probes(&map), [0.41006604, 0.37796733, 0.81716335]);
    assert_eq!(checksum(&map), 0xb215_1408_7120_8da3);
}

#[test]
fn perturbed_gradient_gives_the_reference_numbers() {
    let a = gradient(32, 24);
    let map = flip(&a, &perturbed(&a, 7, 4), 32, 24);
    assert_eq!(
        stats(&map),
        [0.033842966, 0.038650587, 0.07211231, 0.08553182, 0.10261597, 0.10748752]
    );
    assert_eq!(probes(&map), [0.014819952, 0.056391276, 0.075890265]);
    assert_eq!(checksum(&map), 0x75fc_97e3_941c_644f);
}

#[test]
fn tiny_perturbed_noise_gives_the_reference_numbers() {
    let a = noise(7, 5, 3);
    let map = flip(&a, &perturbed(&a, 9, 20), 7, 5);
    assert_eq!(
        stats(&map),
        [0.16710588, 0.16757227, 0.3061468, 0.30996427, 0.30996427, 0.30996427]
    );
    assert_eq!(probes(&map), [0.17123604, 0.14446138, 0.14333281]);
    assert_eq!(checksum(&map), 0x71b8_64e5_15ac_3a58);
}

/// A pair with one pixel whose feature difference `powf(x, 0.5)` rounds differently from
/// `sqrt(x)`: the whole map pins that the C library's `powf` is used.
#[test]
fn noise_pair_where_powf_is_not_sqrt_gives_the_reference_map() {
    let map = flip(&noise(8, 24, 1216), &noise(8, 24, 1217), 8, 24);
    assert_eq!(probes(&map), [0.7411193, 0.45448324, 0.9689395]);
    assert_eq!(checksum(&map), 0x98ae_281d_e7d9_faa3);
}

#[test]
fn single_pixels_give_the_reference_numbers() {
    let one = |a: [u8; 3], b: [u8; 3]| flip(&a, &b, 1, 1)[0];
    assert_eq!(one([0; 3], [255; 3]), 0.96739185);
    assert_eq!(one([255, 0, 0], [0, 255, 0]), 0.9866658);
    assert_eq!(one([128; 3], [129; 3]), 0.029868808);
}

#[test]
fn identical_images_have_no_error() {
    let cases = [
        (1, 1, noise(1, 1, 5)),
        (2, 3, noise(2, 3, 5)),
        (7, 5, gradient(7, 5)),
        (40, 30, noise(40, 30, 5)),
    ];
    for (w, h, image) in cases {
        let map = flip(&image, &image, w, h);
        assert!(map.iter().all(|&e| e.to_bits() == 0), "{w}x{h}");
        assert_eq!(stats(&map), [0.0; 6]);
    }
}

#[test]
fn errors_lie_in_0_to_1() {
    let map = flip(&noise(40, 30, 11), &noise(40, 30, 12), 40, 30);
    assert!(map.iter().all(|e| (0.0..=1.0).contains(e)));
}

/// Every step treats the two images alike and compares them through |Δ| or Δ², so FLIP is
/// exactly symmetric.
#[test]
fn swapping_reference_and_test_changes_nothing() {
    let (a, b) = (gradient(32, 24), noise(32, 24, 4));
    let forward = flip(&a, &b, 32, 24);
    let backward = flip(&b, &a, 32, 24);
    assert!(forward.iter().zip(&backward).all(|(f, b)| f.to_bits() == b.to_bits()));
}

/// The kernels are symmetric, so mirroring or transposing both images mirrors or transposes
/// the map, but only to rounding: the convolutions sum their taps in kernel order, which a
/// mirror reverses, and the passes run rows before columns.
#[test]
fn mirroring_and_transposing_agree_to_rounding() {
    let (w, h) = (13, 11);
    let a = gradient(w, h);
    let b = perturbed(&a, 3, 30);
    let map = flip(&a, &b, w, h);
    let remap = |image: &[u8], to: &dyn Fn(usize, usize) -> usize| {
        let mut out = vec![0; image.len()];
        for (i, p) in image.chunks_exact(3).enumerate() {
            let j = to(i % w, i / w);
            out[j * 3..j * 3 + 3].copy_from_slice(p);
        }
        out
    };
    let mirror = |x: usize, y: usize| y * w + (w - 1 - x);
    let transpose = |x: usize, y: usize| x * h + y;
    let mirrored = flip(&remap(&a, &mirror), &remap(&b, &mirror), w, h);
    let transposed = flip(&remap(&a, &transpose), &remap(&b, &transpose), h, w);
    for (i, &e) in map.iter().enumerate() {
        let (x, y) = (i % w, i / w);
        assert!((mirrored[mirror(x, y)] - e).abs() < 1e-5, "mirror at {x},{y}");
        assert!((transposed[transpose(x, y)] - e).abs() < 1e-5, "transpose at {x},{y}");
    }
}

/// Uniform images stay uniform through the normalised filters: the map is the single pixel's
/// error everywhere.
#[test]
fn uniform_images_give_the_single_pixel_error() {
    for (a, b) in [([0u8; 3], [255u8; 3]), ([200, 30, 90], [10, 220, 140])] {
        let single = flip(&a, &b, 1, 1)[0];
        let map = flip(&a.repeat(6 * 4), &b.repeat(6 * 4), 6, 4);
        assert!(map.iter().all(|&e| e == single), "{a:?} against {b:?}");
    }
}

/// CIELab of sRGB green and blue (D65) with the Hunt adjustment (a\*, b\* scaled by 0.01 L\*).
fn green_blue_hunt_lab() -> ([f64; 3], [f64; 3]) {
    let hunt = |[l, a, b]: [f64; 3]| [l, 0.01 * l * a, 0.01 * l * b];
    (hunt([87.7347, -86.1827, 83.1793]), hunt([32.2970, 79.1875, -107.8602]))
}

/// `cmax`: the HyAB distance of green and blue, raised to `qc` = 0.7.
fn cmax() -> f64 {
    let (g, b) = green_blue_hunt_lab();
    ((g[0] - b[0]).abs() + (g[1] - b[1]).hypot(g[2] - b[2])).powf(0.7)
}

/// Green against blue is `cmax` itself, which the remapping sends to exactly 1.
#[test]
fn green_against_blue_is_the_largest_error() {
    assert!((super::color::max_distance(0.7) as f64 - cmax()).abs() < 1e-3);
    assert_eq!(flip(&[0, 255, 0], &[0, 0, 255], 1, 1), [1.0]);
}

/// Black against white: HyAB distance 100 (L\* only), raised to 0.7, beyond `pc · cmax`, so
/// `pt + (d - pc·cmax) / (cmax - pc·cmax) · (1 - pt)`. The feature difference of a uniform
/// image is not quite 0 (the derivative kernels' weights sum to ±1 only to rounding), which
/// raises the error by about 1e-5.
#[test]
fn black_against_white_follows_the_colour_remapping() {
    let (cmax, d) = (cmax(), 100f64.powf(0.7));
    let pccmax = 0.4 * cmax;
    assert!(d > pccmax);
    let expected = 0.95 + (d - pccmax) / (cmax - pccmax) * 0.05;
    let error = flip(&[0; 3], &[255; 3], 1, 1)[0] as f64;
    assert!((error - expected).abs() < 5e-5, "{error} against {expected}");
}

/// At 67 pixels per degree the CSF kernels have radius 10 and the feature kernels radius 9;
/// the Gaussians sum to 1 and each derivative's weights to 0.
#[test]
fn kernel_sizes_and_sums() {
    let sum = |k: &[f32]| k.iter().map(|&w| w as f64).sum::<f64>();
    let csf = filters::spatial_filters(DEFAULT_PIXELS_PER_DEGREE);
    let cz = (sum(&csf.cz.0), sum(&csf.cz.1));
    assert_eq!([csf.y.len(), csf.cx.len(), csf.cz.0.len(), csf.cz.1.len()], [21; 4]);
    assert!((sum(&csf.y) - 1.0).abs() < 1e-6 && (sum(&csf.cx) - 1.0).abs() < 1e-6);
    assert!((cz.0 * cz.0 + cz.1 * cz.1 - 1.0).abs() < 1e-6);
    let feature = filters::feature_filter(DEFAULT_PIXELS_PER_DEGREE);
    assert_eq!([feature.g.len(), feature.dg.len(), feature.ddg.len()], [19; 3]);
    assert!((sum(&feature.g) - 1.0).abs() < 1e-6);
    assert!(sum(&feature.dg).abs() < 1e-6 && sum(&feature.ddg).abs() < 1e-6);
}

#[test]
fn weighted_percentiles_pick_where_the_running_sum_passes() {
    let p = WeightedPercentiles::new(&[0.4, 0.1, 0.3, 0.2]);
    // Sorted 0.1, 0.2, 0.3, 0.4; running sums 0.1, 0.3, 0.6, 1.0.
    assert_eq!([p.get(0.0), p.get(0.25), p.get(0.5), p.get(0.7)], [0.1, 0.2, 0.3, 0.4]);
    // Clamped to 1 - 1/4.
    assert_eq!(p.get(1.0), 0.4);
    assert_eq!(WeightedPercentiles::new(&[]).get(0.5), 0.0);
    assert_eq!(WeightedPercentiles::new(&[0.0; 3]).get(0.5), 0.0);
}

/// The reference's magma map read back as RGB8, at its ends and its middle; an error past
/// 1 + 0.5/255 wraps to the first entry.
#[test]
fn magma_endpoints() {
    let rgb = magma_rgb8(&[0.0, 0.5, 1.0, 1.002, 2.0]);
    assert_eq!(rgb, [0, 0, 4, 183, 55, 121, 252, 253, 191, 0, 0, 4, 252, 251, 189]);
}
