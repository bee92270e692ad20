//! The sky box: a full-screen triangle on the far plane whose fragments look up the
//! environment along the eye ray through their pixel (placed with the scene, `prepare.rs`).

use glam::{Mat4, Vec2, Vec3, Vec4};
use prism::state::{CompareFunc, CullMode, DepthState, State};
use prism_shaders::glsl8::{Vec4x8, div8, mat4_mul8};
use prism_shaders::lanes::{Vec3x8, WIDE, Wide};

use crate::Scene;

/// The sky box draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedSky {
    /// `ProjectionMatrix⁻¹`: NDC to eye space.
    pub inverse_projection: Mat4,
    /// Its state: no depth test, no culling, no blending. Drawn behind the objects
    /// ([`super::PreparedScene::sky_behind`]), it tests `LEQUAL` against the far plane,
    /// without writes.
    pub state: State,
}

impl PreparedSky {
    /// The full-screen triangle, in NDC (drawn at `z = w = 1`, the far plane).
    pub const TRIANGLE: [Vec2; 3] = [Vec2::new(-1.0, -1.0), Vec2::new(3.0, -1.0), Vec2::new(-1.0, 3.0)];

    /// Its state when it is drawn after the objects: `LEQUAL` against the far plane, so it
    /// reaches exactly the samples no object covered, and writes no depth.
    pub fn behind(&self) -> State {
        State {
            depth: DepthState {
                test: true,
                func: CompareFunc::LessEqual,
                write: false,
            },
            ..self.state
        }
    }

    /// The eye-space ray through NDC point `ndc` (not normalized).
    #[inline]
    pub fn ray(&self, ndc: Vec2) -> Vec3 {
        let p = self.inverse_projection * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        p.truncate() / p.w
    }

    /// [`Self::ray`] of eight pixels, component-major: the same products and quotients lane by
    /// lane.
    #[inline(always)]
    pub fn ray8(&self, x: Wide, y: Wide) -> Vec3x8 {
        let p = mat4_mul8(
            &self.inverse_projection,
            &Vec4x8 {
                x,
                y,
                z: [1.0; WIDE],
                w: [1.0; WIDE],
            },
        );
        div8(&p.truncate(), &p.w)
    }
}

/// The sky box draw, when the background is the environment: the inverse projection, no depth
/// test, no culling, no blending; its id is one past the objects'.
pub(super) fn place_sky(scene: &Scene, projection: Mat4) -> Option<PreparedSky> {
    let sky_state = State {
        fill_rule: scene.settings.fill_rule,
        cull: CullMode::None,
        depth: DepthState::DISABLED,
        blend: None,
        object_id: scene.objects.len() as u32,
        interpolation: scene.settings.interpolation,
        ..State::default()
    };
    scene.background.sky.then(|| PreparedSky {
        inverse_projection: projection.inverse(),
        state: sky_state,
    })
}
