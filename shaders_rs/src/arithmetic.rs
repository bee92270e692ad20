//! The arithmetic of the built-ins a vertex stage calls: prism's own ([`Exact`], what the
//! shaders compute unless told otherwise), or a model of a driver's ([`Lavapipe`],
//! [`LlvmpipeGl`]), so that
//! prism's vertex outputs are the driver's to the bit and a comparison sees only the later
//! stages.
//!
//! GLSL fixes what `normalize`, `pow`, `refract` and a matrix product compute, not how they
//! round. A driver compiles them its own way, and the glass shaders amplify the last bit of a
//! vertex output into whole steps of colour at a thin triangle (`prism compare --vertices`
//! measures how far apart two vertex stages are).

use glam::{Mat3, Mat4, Vec3, Vec4};

use crate::glsl;
use crate::transforms::{Transforms, gl_to_wgpu_depth};

/// Which arithmetic a frame's vertex stages compute in: the run-time choice between the
/// [`Arithmetic`] types (prism-scene's `PreparedScene::vertex_arithmetic`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum VertexArithmetic {
    /// [`Exact`]: prism's own.
    #[default]
    Exact,
    /// [`Lavapipe`]: Mesa's lavapipe, to compare with it.
    Lavapipe,
    /// [`LlvmpipeGl`]: Mesa's llvmpipe behind OpenGL (wgpu's GL backend), to compare with it.
    LlvmpipeGl,
}

impl VertexArithmetic {
    /// Its name in reports.
    pub const fn name(self) -> &'static str {
        match self {
            VertexArithmetic::Exact => "exact",
            VertexArithmetic::Lavapipe => "lavapipe",
            VertexArithmetic::LlvmpipeGl => "llvmpipe-gl",
        }
    }

    /// Every arithmetic, in the order of `--vertex-arithmetic`'s help.
    pub const ALL: [VertexArithmetic; 3] = [
        VertexArithmetic::Exact,
        VertexArithmetic::Lavapipe,
        VertexArithmetic::LlvmpipeGl,
    ];
}

/// The built-ins, as one arithmetic computes them.
pub trait Arithmetic {
    /// `dot(x, y)`.
    fn dot(x: Vec3, y: Vec3) -> f32;
    /// `normalize(v)`.
    fn normalize(v: Vec3) -> Vec3;
    /// `pow(x, y)`, 0 for a negative `x` (prism's rule, [`glsl::pow`]).
    fn pow(x: f32, y: f32) -> f32;
    /// `refract(i, n, eta)`.
    fn refract(i: Vec3, n: Vec3, eta: f32) -> Vec3;
    /// `reflect(i, n)`.
    fn reflect(i: Vec3, n: Vec3) -> Vec3;
    /// `m * v` for a `mat4`.
    fn mat4(m: &Mat4, v: Vec4) -> Vec4;
    /// `m * v` for a `mat3`.
    fn mat3(m: &Mat3, v: Vec3) -> Vec3;
    /// `gl_Position = MVPMatrix * MCVertex`, in GL's clip depth `−w ≤ z ≤ w`.
    #[inline(always)]
    fn clip_position(t: &Transforms, mc_vertex: Vec4) -> Vec4 {
        Self::mat4(&t.mvp(), mc_vertex)
    }
}

/// prism's arithmetic: [`glsl`]'s built-ins and glam's products (the columns summed first to
/// last).
#[derive(Clone, Copy, Debug, Default)]
pub struct Exact;

impl Arithmetic for Exact {
    #[inline(always)]
    fn dot(x: Vec3, y: Vec3) -> f32 {
        glsl::dot(x, y)
    }
    #[inline(always)]
    fn normalize(v: Vec3) -> Vec3 {
        glsl::normalize(v)
    }
    #[inline(always)]
    fn pow(x: f32, y: f32) -> f32 {
        glsl::pow(x, y)
    }
    #[inline(always)]
    fn refract(i: Vec3, n: Vec3, eta: f32) -> Vec3 {
        glsl::refract(i, n, eta)
    }
    #[inline(always)]
    fn reflect(i: Vec3, n: Vec3) -> Vec3 {
        glsl::reflect(i, n)
    }
    #[inline(always)]
    fn mat4(m: &Mat4, v: Vec4) -> Vec4 {
        *m * v
    }
    #[inline(always)]
    fn mat3(m: &Mat3, v: Vec3) -> Vec3 {
        *m * v
    }
}

/// Mesa 22.3's lavapipe: the WGSL twins as naga writes them in SPIR-V, lowered by Mesa's
/// `spirv_to_nir` (`vtn_glsl450.c`, `vtn_alu.c`) and compiled by gallivm
/// (`lp_bld_arit.c`). Measured against lavapipe's own outputs (`prism compare --vertices`):
/// every vertex output of the lecture's scenes bit for bit.
///
/// - a matrix product sums the columns **last to first**, `((c3·w + c2·z) + c1·y) + c0·x`
///   (`matrix_multiply` starts from the last column), unfused: lavapipe lowers the `ffma`s;
/// - `dot` is `(x·x' + y·y') + z·z'`, `normalize(v)` is `v / sqrt(dot(v, v))`;
/// - `refract` as `vtn_glsl450.c` writes it: `k = 1 − η·(η·(1 − d²))`, and
///   `η·i − (η·d + sqrt(k))·n`, `vec3(0)` where `k < 0`; `reflect` is `i − (2·d)·n`;
/// - `pow(x, y)` is gallivm's `exp2(log2(x)·y)` ([`gallivm_log2`], [`gallivm_exp2`]): minimax
///   polynomials evaluated with fused multiply-adds (`lp_build_mad` is LLVM's `fmuladd`, fused
///   on a CPU with FMA), and 0 where `x` is 0.
///
/// llvmpipe behind OpenGL is [`LlvmpipeGl`]: its GLSL is lowered otherwise.
#[derive(Clone, Copy, Debug, Default)]
pub struct Lavapipe;

impl Arithmetic for Lavapipe {
    #[inline]
    fn dot(x: Vec3, y: Vec3) -> f32 {
        (x.x * y.x + x.y * y.y) + x.z * y.z
    }
    #[inline]
    fn normalize(v: Vec3) -> Vec3 {
        v / Self::dot(v, v).sqrt()
    }
    #[inline]
    fn pow(x: f32, y: f32) -> f32 {
        gallivm_pow(x, y)
    }
    #[inline]
    fn refract(i: Vec3, n: Vec3, eta: f32) -> Vec3 {
        mesa_refract::<Self>(i, n, eta)
    }
    #[inline]
    fn reflect(i: Vec3, n: Vec3) -> Vec3 {
        mesa_reflect::<Self>(i, n)
    }
    #[inline]
    fn mat4(m: &Mat4, v: Vec4) -> Vec4 {
        ((m.w_axis * v.w + m.z_axis * v.z) + m.y_axis * v.y) + m.x_axis * v.x
    }
    #[inline]
    fn mat3(m: &Mat3, v: Vec3) -> Vec3 {
        (m.z_axis * v.z + m.y_axis * v.y) + m.x_axis * v.x
    }
}

/// Mesa 22.3's llvmpipe behind OpenGL, as wgpu's GL backend drives it: the WGSL twins as naga
/// writes them in GLSL, compiled by Mesa's GLSL compiler and gallivm. Found by trying
/// candidates against llvmpipe's own outputs (`prism compare --backend gl --vertices`): with
/// these rules every vertex output of every lecture and stress scene is llvmpipe's, bit for bit.
///
/// - a matrix product sums the columns **first to last**, unfused, as glam does ([`Exact`]);
/// - `dot` sums from the last component: `x·x' + (y·y' + z·z')`;
/// - `normalize(v)` multiplies by the reciprocal of the length, `v · (1 / sqrt(dot(v, v)))`
///   (Mesa's GLSL `normalize` is `v * inversesqrt(dot(v, v))`, and gallivm's reciprocal square
///   root is an exact division by an exact square root);
/// - `refract`, `reflect` and `pow` are lavapipe's ([`Lavapipe`]) with this `dot`;
/// - the clip position is computed as wgpu's GL backend has it computed: the uniform MVP in
///   wgpu's clip depth `0..w` ([`gl_to_wgpu_depth`]), and naga's GLSL remapping the output
///   to GL's, `z·2 − w`. Its `z` then rounds as llvmpipe's does, which matters where the near
///   plane cuts a triangle.
#[derive(Clone, Copy, Debug, Default)]
pub struct LlvmpipeGl;

impl Arithmetic for LlvmpipeGl {
    #[inline]
    fn dot(x: Vec3, y: Vec3) -> f32 {
        x.x * y.x + (x.y * y.y + x.z * y.z)
    }
    #[inline]
    fn normalize(v: Vec3) -> Vec3 {
        v * (1.0 / Self::dot(v, v).sqrt())
    }
    #[inline]
    fn pow(x: f32, y: f32) -> f32 {
        gallivm_pow(x, y)
    }
    #[inline]
    fn refract(i: Vec3, n: Vec3, eta: f32) -> Vec3 {
        mesa_refract::<Self>(i, n, eta)
    }
    #[inline]
    fn reflect(i: Vec3, n: Vec3) -> Vec3 {
        mesa_reflect::<Self>(i, n)
    }
    #[inline]
    fn mat4(m: &Mat4, v: Vec4) -> Vec4 {
        *m * v
    }
    #[inline]
    fn mat3(m: &Mat3, v: Vec3) -> Vec3 {
        *m * v
    }
    #[inline]
    fn clip_position(t: &Transforms, mc_vertex: Vec4) -> Vec4 {
        let wgpu = Transforms {
            projection: gl_to_wgpu_depth(t.projection),
            ..*t
        };
        let p = Self::mat4(&wgpu.mvp(), mc_vertex);
        // naga: gl_Position.yz = vec2(-gl_Position.y, gl_Position.z * 2.0 - gl_Position.w),
        // the y flip undone by wgpu's presentation.
        Vec4::new(p.x, p.y, p.z * 2.0 - p.w, p.w)
    }
}

/// `refract` as Mesa lowers it, with `A`'s `dot`: `k = 1 − η·(η·(1 − d²))`, then
/// `η·i − (η·d + sqrt(k))·n`, and `vec3(0)` where `k < 0`.
#[inline]
fn mesa_refract<A: Arithmetic>(i: Vec3, n: Vec3, eta: f32) -> Vec3 {
    let d = A::dot(n, i);
    let k = 1.0 - eta * (eta * (1.0 - d * d));
    if k < 0.0 {
        Vec3::ZERO
    } else {
        eta * i - (eta * d + k.sqrt()) * n
    }
}

/// `reflect` as Mesa lowers it, with `A`'s `dot`: `i − (2·d)·n`.
#[inline]
fn mesa_reflect<A: Arithmetic>(i: Vec3, n: Vec3) -> Vec3 {
    i - (2.0 * A::dot(n, i)) * n
}

/// gallivm's `pow(x, y)`: `exp2(log2(x)·y)`, and 0 for a negative base (prism's rule, the
/// twins' `glsl_pow`) and at 0 (`lp_build_pow`).
#[inline]
fn gallivm_pow(x: f32, y: f32) -> f32 {
    if x <= 0.0 {
        0.0
    } else {
        gallivm_exp2(gallivm_log2(x) * y)
    }
}

/// `lp_build_polynomial`: `c[0] + c[1]·x + …`, the even and the odd terms each by Horner's
/// rule in `x²` with fused multiply-adds, then `odd·x + even`; the coefficients rounded to f32.
fn gallivm_polynomial(x: f32, c: &[f64]) -> f32 {
    let x2 = x * x;
    let (mut even, mut odd) = (None::<f32>, None::<f32>);
    for (k, &c) in c.iter().enumerate().rev() {
        let c = c as f32;
        let term = if k % 2 == 0 { &mut even } else { &mut odd };
        *term = Some(term.map_or(c, |t| x2.mul_add(t, c)));
    }
    match (odd, even) {
        (Some(odd), Some(even)) => odd.mul_add(x, even),
        (None, Some(even)) => even,
        _ => f32::NAN,
    }
}

/// `lp_build_log2_safe`: `log2` from the exponent and `y = (m − 1)/(m + 1)` of the mantissa
/// `m`, `exponent + y·P(y²)` (a degree-4 minimax fit), and −∞ at 0, +∞ at +∞, NaN below 0.
pub fn gallivm_log2(x: f32) -> f32 {
    // The coefficients as `lp_bld_arit.c` writes them (more digits than an f64 holds).
    #[allow(clippy::excessive_precision)]
    const P: [f64; 5] = [
        2.885_390_093_433_091_783_25,
        0.961_791_550_404_184_197_881,
        0.577_440_339_438_736_392_009,
        0.403_343_858_251_329_912_514,
        0.406_718_052_498_846_252_698,
    ];
    let bits = x.to_bits();
    let exponent = (((bits & 0x7f80_0000) >> 23) as i32 - 127) as f32;
    let mantissa = f32::from_bits((bits & 0x007f_ffff) | 1.0f32.to_bits());
    let y = (mantissa - 1.0) / (mantissa + 1.0);
    let log2 = y.mul_add(gallivm_polynomial(y * y, &P), exponent);
    if x >= f32::INFINITY {
        f32::INFINITY
    } else if x == 0.0 {
        f32::NEG_INFINITY
    } else if x < 0.0 || x.is_nan() {
        f32::NAN
    } else {
        log2
    }
}

/// `lp_build_exp2`: `x` clamped to `[−126.99999, 128]` (NaN kept), `2^floor(x)` built in the
/// exponent bits times `P(x − floor(x))` (a degree-5 minimax fit whose constant term is 1).
pub fn gallivm_exp2(x: f32) -> f32 {
    #[allow(clippy::excessive_precision)]
    const P: [f64; 6] = [
        1.0,
        0.693_153_073_200_168_932_794,
        0.240_153_617_044_375_388_211,
        0.055_826_318_053_295_666_477_5,
        0.008_989_340_090_494_663_911_01,
        0.001_877_576_675_191_479_126_99,
    ];
    if x.is_nan() {
        return x;
    }
    let x = x.clamp(-126.99999, 128.0);
    let whole = x.floor();
    let fraction = x - whole;
    let scale = f32::from_bits(((whole as i32 + 127) as u32) << 23);
    scale * gallivm_polynomial(fraction, &P)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against f64 `log2` and `exp2`: the polynomials are good to a few ulps over the range the
    /// shaders use (`Ratio`'s `pow(1 − cos θ, 5)`, bases in `(0, 2]`), which checks the
    /// transcription of their coefficients and of the evaluation order.
    #[test]
    fn gallivm_pow_is_close_to_the_true_one() {
        let mut worst = 0.0f64;
        for k in 1..=20_000 {
            let x = k as f32 / 10_000.0;
            for y in [0.5f32, 1.0, 2.0, 5.0] {
                let got = f64::from(Lavapipe::pow(x, y));
                let want = f64::from(x).powf(f64::from(y));
                worst = worst.max(((got - want) / want).abs());
            }
        }
        assert!(worst < 4e-6, "relative error {worst}");
        assert_eq!(Lavapipe::pow(0.0, 5.0), 0.0);
        assert_eq!(Lavapipe::pow(-0.5, 5.0), 0.0);
        assert_eq!(gallivm_log2(0.0), f32::NEG_INFINITY);
        assert_eq!(gallivm_log2(f32::INFINITY), f32::INFINITY);
        assert!(gallivm_log2(-1.0).is_nan() && gallivm_exp2(f32::NAN).is_nan());
        assert_eq!(gallivm_exp2(200.0), gallivm_exp2(128.0));
        // Powers of two are exact in log2 (y = 0) and in exp2 (the fraction is 0).
        for e in -20..20 {
            assert_eq!(gallivm_log2(2f32.powi(e)), e as f32);
            assert_eq!(gallivm_exp2(e as f32), 2f32.powi(e));
        }
    }

    /// The lavapipe and llvmpipe-GL built-ins are the exact ones within a few ulps on unit vectors, so their
    /// transcription is of the same functions.
    #[test]
    fn lavapipe_built_ins_compute_the_same_functions() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 23) as f32 - 1.0
        };
        let m = Mat4::from_cols_array(&std::array::from_fn(|_| next()));
        for _ in 0..10_000 {
            let (a, b) = (Vec3::new(next(), next(), next()), Vec3::new(next(), next(), next()));
            if a.length() < 0.1 || b.length() < 0.1 {
                continue;
            }
            let (i, n) = (Exact::normalize(a), Exact::normalize(b));
            assert!((Lavapipe::normalize(a) - i).abs().max_element() < 1e-6);
            assert!((LlvmpipeGl::normalize(a) - i).abs().max_element() < 1e-6);
            assert!((LlvmpipeGl::dot(a, b) - Exact::dot(a, b)).abs() < 1e-5);
            assert!((Lavapipe::reflect(i, n) - Exact::reflect(i, n)).abs().max_element() < 1e-5);
            assert!((LlvmpipeGl::reflect(i, n) - Exact::reflect(i, n)).abs().max_element() < 1e-5);
            let gl = LlvmpipeGl::refract(i, n, 0.66) - Exact::refract(i, n, 0.66);
            assert!(gl.abs().max_element() < 1e-5);
            assert!(
                (Lavapipe::refract(i, n, 0.66) - Exact::refract(i, n, 0.66))
                    .abs()
                    .max_element()
                    < 1e-5
            );
            let v = a.extend(1.0);
            assert!((Lavapipe::mat4(&m, v) - Exact::mat4(&m, v)).abs().max_element() < 1e-5);
            let m3 = Mat3::from_mat4(m);
            assert!((Lavapipe::mat3(&m3, a) - Exact::mat3(&m3, a)).abs().max_element() < 1e-5);
        }
    }

    /// llvmpipe-GL's clip position is prism's in x, y and w bit for bit (the depth remap
    /// leaves those rows alone), and its z is GL's but for rounding: the products through the
    /// remapped matrix and `z·2 − w` round otherwise, by some ulps of `|z| + |w|`.
    #[test]
    fn llvmpipe_gl_clip_depth_is_gls_rounded_through_wgpus() {
        let projection = Mat4::perspective_rh_gl(0.9, 1.3, 0.1, 40.0);
        let view = Mat4::look_at_rh(Vec3::new(0.3, 0.5, 4.0), Vec3::ZERO, Vec3::Y);
        let t = Transforms::new(Mat4::from_rotation_y(0.7), view, projection);
        let mut rounded = 0;
        for k in 0..2_000 {
            let f = k as f32;
            let v = Vec4::new(
                (f * 0.37).sin() * 2.0,
                (f * 0.11).cos() * 2.0,
                (f * 0.05).sin() * 4.0,
                1.0,
            );
            let (gl, exact) = (LlvmpipeGl::clip_position(&t, v), Exact::clip_position(&t, v));
            assert_eq!((gl.x, gl.y, gl.w), (exact.x, exact.y, exact.w), "{v}");
            let scale = exact.w.abs() + exact.z.abs() + 1.0;
            assert!(
                (gl.z - exact.z).abs() <= 64.0 * f32::EPSILON * scale,
                "{v}: {gl} {exact}"
            );
            rounded += usize::from(gl.z != exact.z);
        }
        // The two roundings differ often enough for the model to matter at the near plane.
        assert!(rounded > 100, "{rounded}");
    }
}
