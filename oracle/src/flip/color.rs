//! The colour spaces FLIP works in: sRGB, linear RGB, CIE XYZ, YCxCz and CIELab, all with the
//! D65 white; and the colour metric: the Hunt adjustment and the HyAB distance.

use std::ops::Mul;

/// Three channels: RGB, XYZ, YCxCz or L\*a\*b\*, depending on the space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Color3 {
    pub x: f32,
    pub y: f32,
    pub z: f32,
}

impl Color3 {
    pub const fn new(x: f32, y: f32, z: f32) -> Self {
        Self { x, y, z }
    }
}

impl Mul for Color3 {
    type Output = Self;

    /// Channel by channel.
    fn mul(self, o: Self) -> Self {
        Self::new(self.x * o.x, self.y * o.y, self.z * o.z)
    }
}

/// The D65 reference white in XYZ, and its reciprocal (digits as the reference spells them).
#[allow(clippy::excessive_precision)]
const D65: Color3 = Color3::new(0.950428545, 1.0, 1.088900371);
#[allow(clippy::excessive_precision)]
const INV_D65: Color3 = Color3::new(1.052156925, 1.0, 0.918357670);

/// Linear RGB of an sRGB-encoded 8-bit image (3 bytes a pixel), then its YCxCz.
pub(super) fn srgb8_to_ycxcz(rgb: &[u8]) -> Vec<Color3> {
    let linear: [f32; 256] = std::array::from_fn(|v| srgb_to_linear(v as f32 / 255.0));
    rgb.chunks_exact(3)
        .map(|p| {
            let rgb = Color3::new(linear[p[0] as usize], linear[p[1] as usize], linear[p[2] as usize]);
            xyz_to_ycxcz(linear_rgb_to_xyz(rgb))
        })
        .collect()
}

/// The sRGB transfer function, decoding.
fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear (sRGB primaries) RGB to XYZ.
pub(super) fn linear_rgb_to_xyz(c: Color3) -> Color3 {
    const A11: f32 = 10135552.0 / 24577794.0;
    const A12: f32 = 8788810.0 / 24577794.0;
    const A13: f32 = 4435075.0 / 24577794.0;
    const A21: f32 = 2613072.0 / 12288897.0;
    const A22: f32 = 8788810.0 / 12288897.0;
    const A23: f32 = 887015.0 / 12288897.0;
    const A31: f32 = 1425312.0 / 73733382.0;
    const A32: f32 = 8788810.0 / 73733382.0;
    const A33: f32 = 70074185.0 / 73733382.0;
    Color3::new(
        A11 * c.x + A12 * c.y + A13 * c.z,
        A21 * c.x + A22 * c.y + A23 * c.z,
        A31 * c.x + A32 * c.y + A33 * c.z,
    )
}

/// XYZ to linear RGB (the inverse of [`linear_rgb_to_xyz`], to the reference's 10 digits).
#[allow(clippy::excessive_precision)]
pub(super) fn xyz_to_linear_rgb(c: Color3) -> Color3 {
    const A11: f32 = 3.241003275;
    const A12: f32 = -1.537398934;
    const A13: f32 = -0.498615861;
    const A21: f32 = -0.969224334;
    const A22: f32 = 1.875930071;
    const A23: f32 = 0.041554224;
    const A31: f32 = 0.055639423;
    const A32: f32 = -0.204011202;
    const A33: f32 = 1.057148933;
    Color3::new(
        A11 * c.x + A12 * c.y + A13 * c.z,
        A21 * c.x + A22 * c.y + A23 * c.z,
        A31 * c.x + A32 * c.y + A33 * c.z,
    )
}

/// XYZ to YCxCz, the linearised CIELab FLIP filters in: Y (achromatic), Cx (red-green),
/// Cz (blue-yellow).
fn xyz_to_ycxcz(c: Color3) -> Color3 {
    let c = c * INV_D65;
    Color3::new(116.0 * c.y - 16.0, 500.0 * (c.x - c.y), 200.0 * (c.y - c.z))
}

/// YCxCz back to XYZ.
pub(super) fn ycxcz_to_xyz(c: Color3) -> Color3 {
    let y = (c.x + 16.0) / 116.0;
    let cx = c.y / 500.0;
    let cz = c.z / 200.0;
    Color3::new(y + cx, y, y - cz) * D65
}

/// XYZ to CIELab: L\* in 0..=100, a\* and b\*.
pub(super) fn xyz_to_cielab(c: Color3) -> Color3 {
    const DELTA: f32 = 6.0 / 29.0;
    const DELTA_SQUARE: f32 = DELTA * DELTA;
    const DELTA_CUBE: f32 = DELTA * DELTA_SQUARE;
    const FACTOR: f32 = 1.0 / (3.0 * DELTA_SQUARE);
    const TERM: f32 = 4.0 / 29.0;
    let f = |t: f32| match t > DELTA_CUBE {
        true => t.powf(1.0 / 3.0),
        false => FACTOR * t + TERM,
    };
    let c = c * INV_D65;
    let (fx, fy, fz) = (f(c.x), f(c.y), f(c.z));
    Color3::new(116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz))
}

/// Each channel clamped to 0..=1 (NaN to 0).
pub(super) fn clamp01(c: Color3) -> Color3 {
    let clamp = |v: f32| {
        let v = if v > 0.0 { v } else { 0.0 };
        if v > 1.0 { 1.0 } else { v }
    };
    Color3::new(clamp(c.x), clamp(c.y), clamp(c.z))
}

/// The Hunt effect: chroma appears to fade as luminance falls, so a\* and b\* are scaled by
/// 0.01 L\*. Returns the adjusted L\*a\*b\*.
pub(super) fn hunt(lab: Color3) -> Color3 {
    let adjust = |chrominance: f32| 0.01 * lab.x * chrominance;
    Color3::new(lab.x, adjust(lab.y), adjust(lab.z))
}

/// HyAB: the city-block distance in L\* plus the Euclidean one in (a\*, b\*).
pub(super) fn hyab(a: Color3, b: Color3) -> f32 {
    let l = (a.x - b.x).abs();
    let ab = ((a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z)).sqrt();
    l + ab
}

/// `cmax`: the largest colour difference, the HyAB distance of Hunt-adjusted green and blue,
/// raised to `qc`.
pub(super) fn max_distance(qc: f32) -> f32 {
    let lab = |rgb| hunt(xyz_to_cielab(linear_rgb_to_xyz(rgb)));
    let green = lab(Color3::new(0.0, 1.0, 0.0));
    let blue = lab(Color3::new(0.0, 0.0, 1.0));
    hyab(green, blue).powf(qc)
}
