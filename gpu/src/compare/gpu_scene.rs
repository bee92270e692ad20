//! A prepared scene as a wgpu frame: the same meshes, matrices, faces and shaders (their WGSL
//! twins), with GL's clip depth remapped to wgpu's `0 ≤ z ≤ w`.

use std::borrow::Cow;

use glam::Mat4;
use prism_shaders::Transforms;

use crate::{
    GpuBlend, GpuBlendFactor, GpuCubeMap, GpuCull, GpuDepthFunc, GpuDraw, GpuFrame, GpuMesh, gl_to_wgpu_depth,
};
use prism::state::{BlendFactor, BlendState, CompareFunc, CullMode, FrontFace};
use prism::texture::{Face, Filter};
use prism_scene::render::{PreparedObject, PreparedScene, PreparedShader, PreparedSky};

/// The WGSL twin of the plain shader.
pub const PLAIN_WGSL: &str = prism_shaders::plain::WGSL;
/// The WGSL twin of the sky box draw.
pub const SKY_WGSL: &str = include_str!("sky.wgsl");

/// One draw's data, owned, so that [`GpuDraw`]s can borrow it.
pub struct GpuObject {
    /// Its name (for messages).
    pub name: String,
    /// Geometry.
    pub mesh: GpuMesh,
    /// WGSL source.
    pub wgsl: Cow<'static, str>,
    /// Entry points.
    pub entries: (&'static str, &'static str),
    /// Packed uniforms.
    pub uniforms: Vec<f32>,
    /// MVP in wgpu's depth convention.
    pub clip_from_object: Mat4,
    /// Fixed-function state as wgpu takes it.
    pub cull: GpuCull,
    /// Depth test on.
    pub depth_test: bool,
    /// Its comparison.
    pub depth_func: GpuDepthFunc,
    /// Depth writes on.
    pub depth_write: bool,
    /// Blending.
    pub blend: Option<GpuBlend>,
    /// Coverage id.
    pub object_id: u32,
}

/// Why a prepared scene cannot be drawn on wgpu as it is on the CPU.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unsupported(pub String);

impl std::fmt::Display for Unsupported {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Unsupported {}

/// All the draws of a scene, in the CPU's draw order: the sky first, or last, behind the
/// objects, where [`PreparedScene::sky_behind`] allows it. (The sky's coverage id is read as
/// background, so its place does not change the coverage either.)
pub fn gpu_objects(p: &PreparedScene) -> Result<Vec<GpuObject>, Unsupported> {
    let mut out = Vec::with_capacity(p.objects.len() + 1);
    let behind = p.sky_behind();
    let sky = |sky: &PreparedSky| sky_object(sky, p.objects.len() as u32, behind);
    out.extend(p.sky.as_ref().filter(|_| !behind).map(sky));
    for o in &p.objects {
        out.push(object(o)?);
    }
    out.extend(p.sky.as_ref().filter(|_| behind).map(sky));
    Ok(out)
}

/// The frame referencing `objects`, the environment and the clear colour.
pub fn frame<'a>(p: &'a PreparedScene, objects: &'a [GpuObject]) -> GpuFrame<'a> {
    let env = &p.environment;
    GpuFrame {
        samples: p.scene.settings.samples as u32,
        width: p.width,
        height: p.height,
        clear: p.clear.to_array(),
        environment: Some(GpuCubeMap {
            size: env.size(),
            faces: Face::ALL.map(|f| env.face_rgba8(f)),
            linear: p.filter == Filter::Linear,
            levels: p.mip_levels.as_ref().map_or_else(Vec::new, |levels| {
                (1..=levels.count())
                    .filter_map(|k| levels.level(k))
                    .map(|level| Face::ALL.map(|f| level.face_rgba8(f)))
                    .collect()
            }),
        }),
        draws: objects
            .iter()
            .map(|o| GpuDraw {
                mesh: &o.mesh,
                wgsl: &o.wgsl,
                vs_entry: o.entries.0,
                fs_entry: o.entries.1,
                uniforms: &o.uniforms,
                clip_from_object: o.clip_from_object,
                cull: o.cull,
                depth_test: o.depth_test,
                depth_func: o.depth_func,
                depth_write: o.depth_write,
                blend: o.blend,
                object_id: o.object_id,
            })
            .collect(),
    }
}

/// The sky box's draw: first without a depth test, or `behind` the objects, `LEQUAL` on the far
/// plane without writes (its vertex stage puts it at `z = w`).
fn sky_object(sky: &PreparedSky, id: u32, behind: bool) -> GpuObject {
    GpuObject {
        name: "sky".into(),
        mesh: GpuMesh {
            positions: PreparedSky::TRIANGLE.iter().map(|v| [v.x, v.y, 1.0]).collect(),
            normals: Vec::new(),
            indices: vec![0, 1, 2],
        },
        wgsl: Cow::Borrowed(SKY_WGSL),
        entries: ("vs_main", "fs_main"),
        uniforms: sky.inverse_projection.to_cols_array().to_vec(),
        clip_from_object: Mat4::IDENTITY,
        cull: GpuCull::None,
        depth_test: behind,
        depth_func: GpuDepthFunc::LessEqual,
        depth_write: false,
        blend: None,
        object_id: id,
    }
}

fn object(o: &PreparedObject) -> Result<GpuObject, Unsupported> {
    let fault = |what: &str| Unsupported(format!("{}: {what} is not supported by the wgpu backend", o.name));
    let st = &o.state;
    if st.depth.test && st.depth.func != CompareFunc::Less {
        return Err(fault(&format!("depth function {:?}", st.depth.func)));
    }
    if st.front_face != FrontFace::Ccw {
        return Err(fault("a clockwise front face"));
    }
    // The same matrices, with GL's clip depth (-w..w) remapped to wgpu's (0..w).
    let t = &o.transforms;
    let gpu_t = Transforms {
        projection: gl_to_wgpu_depth(t.projection),
        ..*t
    };
    let (wgsl, uniforms) = match &o.shader {
        // The object's opacity multiplies the fragment's alpha, as on the CPU.
        PreparedShader::Plain(s) => (PLAIN_WGSL, s.uniforms_with_opacity(&gpu_t, o.opacity)),
        shader => {
            if o.opacity < 1.0 {
                // The slide shaders' WGSL twins write alpha 1 and have no opacity uniform.
                return Err(fault("opacity below 1 on a slide shader"));
            }
            (shader.wgsl(), shader.uniforms(&gpu_t))
        }
    };
    let blend = match st.blend {
        None => None,
        Some(b) => Some(gpu_blend(&b).ok_or_else(|| fault(&format!("blending {b:?}")))?),
    };
    // GLSL's `centroid` qualifier is WGSL's `@interpolate(perspective, centroid)`.
    let wgsl = match st.centroid {
        true => Cow::Owned(centroid_wgsl(wgsl)),
        false => Cow::Borrowed(wgsl),
    };
    Ok(GpuObject {
        name: o.name.clone(),
        mesh: GpuMesh {
            positions: o.mesh.vertices.iter().map(|v| v.position.to_array()).collect(),
            normals: o.mesh.vertices.iter().map(|v| v.normal.to_array()).collect(),
            indices: o.mesh.indices.clone(),
        },
        wgsl,
        entries: PreparedShader::entry_points(o.per_fragment),
        uniforms,
        clip_from_object: gpu_t.mvp(),
        cull: match st.cull {
            CullMode::None => GpuCull::None,
            CullMode::Front => GpuCull::Front,
            CullMode::Back => GpuCull::Back,
        },
        depth_test: st.depth.test,
        depth_func: GpuDepthFunc::Less,
        depth_write: st.depth.write,
        blend,
        object_id: st.object_id,
    })
}

/// `wgsl` with every member at a `@location` of a struct named `…Varyings` (the vertex
/// stage's outputs, the fragment stage's inputs) interpolated at the centroid.
pub fn centroid_wgsl(wgsl: &str) -> String {
    let mut varyings = false;
    let mut out = String::with_capacity(wgsl.len() + 512);
    for line in wgsl.lines() {
        let t = line.trim_start();
        if let Some(name) = t.strip_prefix("struct ") {
            varyings = name.split_whitespace().next().is_some_and(|n| n.ends_with("Varyings"));
        } else if t.starts_with('}') {
            varyings = false;
        }
        match (varyings, t.starts_with("@location(")) {
            (true, true) => {
                let end = line.find(')').map_or(line.len(), |i| i + 1);
                out.push_str(&line[..end]);
                out.push_str(" @interpolate(perspective, centroid)");
                out.push_str(&line[end..]);
            }
            _ => out.push_str(line),
        }
        out.push('\n');
    }
    out
}

/// GL blend state as the wgpu backend's (same factors for colour and alpha, add).
fn gpu_blend(b: &BlendState) -> Option<GpuBlend> {
    if b.src_rgb != b.src_alpha || b.dst_rgb != b.dst_alpha || b.equation != prism::state::BlendEquation::Add {
        return None;
    }
    let f = |f: BlendFactor| match f {
        BlendFactor::Zero => GpuBlendFactor::Zero,
        BlendFactor::One => GpuBlendFactor::One,
        BlendFactor::SrcColor => GpuBlendFactor::SrcColor,
        BlendFactor::OneMinusSrcColor => GpuBlendFactor::OneMinusSrcColor,
        BlendFactor::DstColor => GpuBlendFactor::DstColor,
        BlendFactor::OneMinusDstColor => GpuBlendFactor::OneMinusDstColor,
        BlendFactor::SrcAlpha => GpuBlendFactor::SrcAlpha,
        BlendFactor::OneMinusSrcAlpha => GpuBlendFactor::OneMinusSrcAlpha,
        BlendFactor::DstAlpha => GpuBlendFactor::DstAlpha,
        BlendFactor::OneMinusDstAlpha => GpuBlendFactor::OneMinusDstAlpha,
    };
    Some(GpuBlend {
        src: f(b.src_rgb),
        dst: f(b.dst_rgb),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centroid_qualifies_the_varyings_only() {
        let wgsl = centroid_wgsl(prism_shaders::chromatic::WGSL);
        let qualified: Vec<&str> = wgsl
            .lines()
            .filter(|l| l.contains("@interpolate(perspective, centroid)"))
            .collect();
        // ChromaticVaryings' five and SurfaceVaryings' two; not VertexIn's, not the outputs.
        assert_eq!(qualified.len(), 7, "{qualified:#?}");
        assert!(qualified.iter().all(|l| l.trim_start().starts_with("@location(")));
        assert!(
            !qualified
                .iter()
                .any(|l| l.contains("// MCVertex") || l.contains("// MCNormal"))
        );
    }
}
