//! The reference render: per sample, the eye ray meets every object's exact surface, the nearest
//! visible hit is shaded by its shader's f64 form, translucent hits in front of it are blended
//! over it, and the sky or the clear colour shows where nothing is hit. Each pixel is the mean
//! of N×N samples at the centres of an N×N grid of equal cells (a box filter); N = 1 is the
//! pixel centre, where prism's rasterizer shades.
//!
//! Conventions, as GL's and prism's: pixel `(x, row)` of the image (top row first) covers window
//! coordinates `[x, x+1] × [H−1−row, H−row]`; NDC is `2·window/size − 1`; the eye ray through
//! NDC `(u, v)` is `(u·tan(fovy/2)·aspect, v·tan(fovy/2), −1)`, so its parameter `t` is the
//! eye-space depth, and a hit is seen when `near ≤ t ≤ far` (GL's clip volume). A hit is a front
//! face when its outward normal faces the eye (reversed by a mirroring model matrix), and culled
//! as the object's cull mode says. Fragment colours are clamped to `[0, 1]` before they are
//! written or blended, as GL does for a fixed-point colour buffer.

use glam::{DVec3, DVec4};
use prism::state::CullMode;
use prism_scene::BlendMode;
use rayon::prelude::*;

use crate::cubemap::CubeMap64;
use crate::image::TruthImage;
use crate::setup::{TruthObject, TruthScene, check_limits};
use crate::shaders::Environment;

/// A visible hit: eye depth, eye-space point, unit normal, the object's index.
#[derive(Clone, Copy, Debug)]
struct Fragment {
    t: f64,
    p: DVec3,
    n: DVec3,
    object: usize,
}

/// One rendered pixel: its colour, whether its samples saw different objects, the first one's.
struct Pixel {
    color: DVec4,
    mixed: bool,
    first: u32,
}

/// What no object covers is `u32::MAX` in the coverage of a sample.
const BACKGROUND: u32 = u32::MAX;

impl TruthScene {
    /// The eye-space ray through window coordinates `(xw, yw)` (GL's, origin lower left).
    pub fn eye_ray(&self, xw: f64, yw: f64) -> DVec3 {
        let u = 2.0 * xw / self.width as f64 - 1.0;
        let v = 2.0 * yw / self.height as f64 - 1.0;
        DVec3::new(u * self.tan_x, v * self.tan_y, -1.0)
    }

    /// Every visible (in depth range, not culled) hit of object `k` along the eye ray `d`.
    fn fragments(&self, k: usize, o: &TruthObject, d: DVec3, out: &mut Vec<Fragment>) {
        let direction = o.eye_to_object.transform_vector3(d);
        for hit in o.surface.hits(o.eye_in_object, direction).as_slice() {
            if !(hit.t >= self.near && hit.t <= self.far) {
                continue;
            }
            let p = hit.t * d;
            let n = (o.normal_matrix * hit.normal).normalize_or_zero();
            let front = (n.dot(-p) > 0.0) != o.mirrored;
            let culled = match o.cull {
                CullMode::None => false,
                CullMode::Back => !front,
                CullMode::Front => front,
            };
            if !culled {
                out.push(Fragment {
                    t: hit.t,
                    p,
                    n,
                    object: k,
                });
            }
        }
    }

    /// One sample along the eye ray `d`: its colour and the object first seen (coverage).
    fn sample(&self, env: &CubeMap64<'_>, d: DVec3, scratch: &mut Vec<Fragment>) -> (DVec4, u32) {
        let mut color = if self.sky { env.texture(d) } else { self.clear };
        let mut nearest: Option<Fragment> = None;
        for (k, o) in self.objects.iter().enumerate().filter(|(_, o)| !o.translucent) {
            scratch.clear();
            self.fragments(k, o, d, scratch);
            for f in scratch.iter() {
                // LESS: the first object drawn wins a tie.
                if nearest.is_none_or(|n| f.t < n.t) {
                    nearest = Some(*f);
                }
            }
        }
        let mut coverage = BACKGROUND;
        let depth = nearest.map_or(f64::INFINITY, |f| f.t);
        if let Some(f) = nearest {
            color = self.shade(env, &f);
            coverage = f.object as u32;
        }
        for (k, o) in self.objects.iter().enumerate().filter(|(_, o)| o.translucent) {
            scratch.clear();
            self.fragments(k, o, d, scratch);
            scratch.retain(|f| f.t < depth);
            // Within one object, far to near.
            scratch.sort_by(|a, b| b.t.total_cmp(&a.t));
            for f in scratch.iter() {
                color = self.blend(self.shade(env, f), color);
                coverage = coverage.min(f.object as u32);
            }
        }
        (color, coverage)
    }

    /// The fragment's colour: its shader, alpha times the object's opacity, clamped to `[0, 1]`.
    fn shade(&self, env: &CubeMap64<'_>, f: &Fragment) -> DVec4 {
        let o = &self.objects[f.object];
        let c = o.shader.shade(env, f.p, f.n);
        c.truncate().extend(c.w * o.opacity).clamp(DVec4::ZERO, DVec4::ONE)
    }

    /// A translucent fragment `src` over `dst`, as the scene's blend mode says.
    fn blend(&self, src: DVec4, dst: DVec4) -> DVec4 {
        match self.blend {
            BlendMode::Auto => src * src.w + dst * (1.0 - src.w),
            BlendMode::Additive => (src + dst).min(DVec4::ONE),
            BlendMode::None => src,
        }
    }

    /// Renders the image at `spp`×`spp` samples a pixel (rows in parallel).
    pub fn render(&self, spp: u32) -> Result<TruthImage, crate::TruthError> {
        check_limits(self.width, self.height, spp)?;
        let env = CubeMap64::new(&self.environment, self.filter, self.seamless);
        let (w, h) = (self.width as usize, self.height as usize);
        let rows: Vec<Vec<Pixel>> = (0..h)
            .into_par_iter()
            .map(|row| {
                let mut scratch = Vec::with_capacity(8);
                (0..w)
                    .map(|x| self.pixel(&env, x, h - 1 - row, spp, &mut scratch))
                    .collect()
            })
            .collect();
        let mut image = TruthImage::new(self.width, self.height);
        let mut first = vec![BACKGROUND; w * h];
        for (k, p) in rows.into_iter().flatten().enumerate() {
            image.pixels[k] = p.color;
            image.silhouette[k] = p.mixed;
            first[k] = p.first;
        }
        // A pixel whose neighbour's first sample saw another object is on a silhouette too (so
        // one sample a pixel still has silhouettes).
        for k in 0..w * h {
            let (x, y) = (k % w, k / w);
            let right = x + 1 < w && first[k + 1] != first[k];
            let below = y + 1 < h && first[k + w] != first[k];
            if right || below {
                image.silhouette[k] = true;
                image.silhouette[if right { k + 1 } else { k + w }] = true;
            }
            if right && below {
                image.silhouette[k + w] = true;
            }
        }
        Ok(image)
    }

    /// Pixel `x` of window row `yw`: the mean of `n`×`n` samples at the centres of its cells.
    fn pixel(&self, env: &CubeMap64<'_>, x: usize, yw: usize, n: u32, scratch: &mut Vec<Fragment>) -> Pixel {
        let mut sum = DVec4::ZERO;
        let mut first = None;
        let mut mixed = false;
        let cell = 1.0 / n as f64;
        for b in 0..n {
            for a in 0..n {
                let xw = x as f64 + (a as f64 + 0.5) * cell;
                let yw = yw as f64 + (b as f64 + 0.5) * cell;
                let (c, id) = self.sample(env, self.eye_ray(xw, yw), scratch);
                sum += c;
                mixed |= *first.get_or_insert(id) != id;
            }
        }
        Pixel {
            color: sum / (n * n) as f64,
            mixed,
            first: first.unwrap_or(BACKGROUND),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use prism_scene::Scene;
    use std::path::Path;

    fn scene(text: &str) -> TruthScene {
        TruthScene::new(&Scene::from_toml(text, "t.toml", Path::new(".")).unwrap()).unwrap()
    }

    const SPHERE: &str = "size = [64, 48]\n[camera]\neye = [0, 0, 4]\nfovy = 40\n\
        [[objects]]\nmesh = { kind = \"icosphere\", radius = 1.0 }\nshader = \"plain\"\ncolor = [1, 0.5, 0.25, 1]\n";

    #[test]
    fn the_centre_pixel_ray_is_the_view_axis_and_corners_span_the_frustum() {
        let s = scene(SPHERE);
        // Window (32, 24) is the image centre, a pixel corner: straight down -z.
        assert_eq!(s.eye_ray(32.0, 24.0), DVec3::NEG_Z);
        let t = (20f64).to_radians().tan();
        let corner = s.eye_ray(64.0, 48.0);
        assert!((corner - DVec3::new(t * 64.0 / 48.0, t, -1.0)).length() < 1e-15);
    }

    #[test]
    fn the_sphere_facing_the_eye_is_its_colour_and_the_rim_is_darker() {
        let s = scene(SPHERE);
        let env = CubeMap64::new(&s.environment, s.filter, s.seamless);
        let mut scratch = Vec::new();
        // Dead centre: the headlight faces the normal, full colour, depth 3.
        let (c, id) = s.sample(&env, DVec3::NEG_Z, &mut scratch);
        assert_eq!(id, 0);
        assert!((c - DVec4::new(1.0, 0.5, 0.25, 1.0)).abs().max_element() < 1e-15, "{c}");
        // The ray at angle a from the axis meets the unit sphere at 4 away where
        // cos(incidence) = sqrt(1 - 16 sin²a): the plain shader's 0.25 + 0.75·cos.
        let a: f64 = 0.2;
        let (c, _) = s.sample(&env, DVec3::new(a.tan(), 0.0, -1.0), &mut scratch);
        let cos = (1.0 - 16.0 * a.sin().powi(2)).sqrt();
        assert!((c.x - (0.25 + 0.75 * cos)).abs() < 1e-14, "{c} vs {cos}");
        // Just past the silhouette (sin a = 1/4): background.
        let (_, id) = s.sample(&env, DVec3::new((0.2527f64).tan(), 0.0, -1.0), &mut scratch);
        assert_eq!(id, BACKGROUND);
    }

    #[test]
    fn the_near_plane_cuts_and_back_faces_are_culled() {
        // The eye inside the sphere: with back faces culled nothing is seen.
        let inside = SPHERE.replace("eye = [0, 0, 4]", "eye = [0, 0, 0.5]");
        let s = scene(&inside);
        let env = CubeMap64::new(&s.environment, s.filter, s.seamless);
        let mut scratch = Vec::new();
        assert_eq!(s.sample(&env, DVec3::NEG_Z, &mut scratch).1, BACKGROUND);
        let s = scene(&format!("{inside}cull = \"none\"\n"));
        assert_eq!(s.sample(&env, DVec3::NEG_Z, &mut scratch).1, 0);
        // near = 3.5 clips the front of the sphere at depth 3; the back face (depth 5) is culled.
        let clipped = SPHERE.replace("fovy = 40", "fovy = 40\nnear = 3.5");
        let s = scene(&clipped);
        assert_eq!(s.sample(&env, DVec3::NEG_Z, &mut scratch).1, BACKGROUND);
    }

    #[test]
    fn silhouettes_are_found_at_one_sample_a_pixel_too() {
        let s = scene(SPHERE);
        for spp in [1, 4] {
            let image = s.render(spp).unwrap();
            let row = 24 * 64; // the middle row: background, sphere, background
            let marked: Vec<usize> = (0..64).filter(|&x| image.silhouette[row + x]).collect();
            assert!(!marked.is_empty() && marked.len() <= 6, "spp {spp}: {marked:?}");
            assert!(marked.iter().all(|&x| !(24..40).contains(&x)), "spp {spp}: {marked:?}");
            assert!(!image.silhouette[row + 32] && !image.silhouette[row]);
        }
    }

    #[test]
    fn spp_beyond_the_limit_is_refused_before_rendering() {
        let s = scene(SPHERE);
        let e = s.render(65).unwrap_err();
        assert!(e.0.contains("--spp 65"), "{e}");
        assert!(s.render(0).is_err());
    }
}
