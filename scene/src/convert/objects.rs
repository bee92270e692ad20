//! `[[objects]]`: each entry's mesh (procedural or OBJ, its size checked before anything is
//! built), model matrix, shader and its optics, opacity and culling.

use std::ops::Range;

use glam::{EulerRot, Mat4, Quat, Vec3, Vec4};
use prism_scene_file::Spanned;
use prism_shaders::materials::AIR;
use prism_shaders::{Material, PhongMaterial};

use prism::mesh::{MAX_MESH_TRIANGLES, Mesh};

use super::{Ctx, spanned_parse};
use crate::{MeshSource, Object, Optics, Origin, SceneError, ShaderName, parse_cull};
use prism_scene_file::{MeshFile, ObjectFile, PhongFile, Scale, TransformFile};

/// `[[objects]]`: every entry in file order; a scene needs at least one.
pub(super) fn convert_objects(ctx: &Ctx, objects: Vec<ObjectFile>) -> Result<Vec<Object>, SceneError> {
    let objects = objects
        .into_iter()
        .enumerate()
        .map(|(i, o)| convert_object(ctx, i, o))
        .collect::<Result<Vec<_>, _>>()?;
    if objects.is_empty() {
        return Err(SceneError {
            origin: Origin {
                file: ctx.file.to_string(),
                line: 0,
                column: 0,
            },
            key: Some("objects".into()),
            message: "the scene has no objects ([[objects]])".into(),
        });
    }
    Ok(objects)
}

/// `[[objects]]` entry `i`: mesh, model matrix, shader, optics, opacity and culling.
fn convert_object(ctx: &Ctx, i: usize, o: ObjectFile) -> Result<Object, SceneError> {
    let key = |k: &str| format!("objects[{i}].{k}");
    let site = ctx.site(o.mesh.span(), key("mesh"));
    let mesh = convert_mesh(ctx, i, o.mesh)?;
    let model = model_matrix(&o.transform);
    let shader = spanned_parse(ctx, &o.shader, &key("shader"), ShaderName::parse)?.unwrap_or(ShaderName::Fresnel);
    let index = object_index(ctx, i, &o.material, &o.index)?;
    let outside = match &o.outside {
        Some(m) => material_index(ctx, m, key("outside"))?,
        None => AIR.index,
    };
    let opacity = match &o.opacity {
        None => 1.0,
        Some(a) if (0.0..=1.0).contains(a.get_ref()) => *a.get_ref(),
        Some(a) => {
            return ctx.err(a.span(), key("opacity"), format!("{} must be 0 to 1", a.get_ref()));
        }
    };
    let cull = spanned_parse(ctx, &o.cull, &key("cull"), parse_cull)?;
    Ok(Object {
        name: o.name.unwrap_or_else(|| format!("object {i}")),
        mesh,
        site,
        model,
        shader,
        per_fragment: o.per_fragment.unwrap_or(false),
        optics: Optics {
            index,
            outside,
            eta: o.eta,
            eta_rgb: o.eta_rgb,
            fresnel_power: o.fresnel_power,
            color: o.color.map_or(Vec4::new(0.8, 0.8, 0.8, 1.0), Vec4::from),
            phong: phong_material(o.phong.unwrap_or_default(), index),
        },
        opacity,
        cull,
    })
}

/// The most triangles a procedural mesh may have: [`MAX_MESH_TRIANGLES`], 2^22 (about 4.2
/// million; the largest icosphere has 327,680). Counted in `u128` (no overflow for any `u32`
/// sizes) before anything is allocated, so that absurd sizes are an error rather than a run
/// without end.
pub const MAX_PRIMITIVE_TRIANGLES: u64 = MAX_MESH_TRIANGLES;

/// `objects[i].mesh`: a file or a primitive with its defaults; the span covers the whole table.
fn convert_mesh(ctx: &Ctx, i: usize, mesh: Spanned<MeshFile>) -> Result<MeshSource, SceneError> {
    let span = mesh.span();
    let source = primitive(ctx, i, span.clone(), mesh.into_inner())?;
    // The triangle count the mesh builders will make, counted before any is built.
    let (triangles, keys) = match &source {
        MeshSource::UvSphere { stacks, slices, .. } => (
            Mesh::uv_sphere_size(*stacks, *slices).triangles,
            "2·slices·(stacks - 1)",
        ),
        MeshSource::Torus { rings, sides, .. } => (Mesh::torus_size(*rings, *sides).triangles, "2·rings·sides"),
        MeshSource::Plane { divisions, .. } => (Mesh::plane_size(*divisions).triangles, "2·divisions²"),
        _ => (0, ""),
    };
    if triangles > u128::from(MAX_PRIMITIVE_TRIANGLES) {
        return ctx.err(
            span,
            format!("objects[{i}].mesh"),
            format!("{keys} = {triangles} triangles; a procedural mesh has at most {MAX_PRIMITIVE_TRIANGLES}"),
        );
    }
    Ok(source)
}

/// A primitive's table with its defaults (and the icosphere's level checked).
fn primitive(ctx: &Ctx, i: usize, span: Range<usize>, mesh: MeshFile) -> Result<MeshSource, SceneError> {
    Ok(match mesh {
        MeshFile::Obj { path } => MeshSource::Obj(ctx.path(&path)),
        MeshFile::UvSphere { radius, stacks, slices } => MeshSource::UvSphere {
            radius: radius.unwrap_or(1.0),
            stacks: stacks.unwrap_or(32),
            slices: slices.unwrap_or(64),
        },
        MeshFile::Icosphere { radius, level } => {
            let l = level.unwrap_or(4);
            if l > 7 {
                return ctx.err(
                    span,
                    format!("objects[{i}].mesh.level"),
                    format!("{l} is above the largest subdivision level, 7"),
                );
            }
            MeshSource::Icosphere {
                radius: radius.unwrap_or(1.0),
                level: l,
            }
        }
        MeshFile::Torus {
            major,
            minor,
            rings,
            sides,
        } => MeshSource::Torus {
            major: major.unwrap_or(1.0),
            minor: minor.unwrap_or(0.35),
            rings: rings.unwrap_or(64),
            sides: sides.unwrap_or(32),
        },
        MeshFile::Cube { half_size } => MeshSource::Cube {
            half_size: half_size.unwrap_or(1.0),
        },
        MeshFile::Plane { half_size, divisions } => MeshSource::Plane {
            half_size: half_size.unwrap_or(1.0),
            divisions: divisions.unwrap_or(1),
        },
    })
}

/// `objects[i].transform`: the model matrix `T·R·S`, rotating about x, then y, then z.
fn model_matrix(t: &TransformFile) -> Mat4 {
    let scale = match t.scale {
        None => Vec3::ONE,
        Some(Scale::Uniform(s)) => Vec3::splat(s),
        Some(Scale::Axes(a)) => Vec3::from(a),
    };
    let r = t
        .rotate
        .map_or(Vec3::ZERO, |r| Vec3::from(r) * (std::f32::consts::PI / 180.0));
    // Rotate about x, then y, then z: R = Rz·Ry·Rx.
    let rotation = Quat::from_euler(EulerRot::ZYX, r.z, r.y, r.x);
    Mat4::from_scale_rotation_translation(scale, rotation, t.translate.map_or(Vec3::ZERO, Vec3::from))
}

/// `objects[i].material` or `objects[i].index`: the object's index of refraction, when given.
fn object_index(
    ctx: &Ctx,
    i: usize,
    material: &Option<Spanned<String>>,
    index: &Option<Spanned<f32>>,
) -> Result<Option<f32>, SceneError> {
    let key = |k: &str| format!("objects[{i}].{k}");
    match (material, index) {
        (Some(_), Some(n)) => ctx.err(n.span(), key("index"), "give either `material` or `index`, not both"),
        (Some(m), None) => Ok(Some(material_index(ctx, m, key("material"))?)),
        (None, Some(n)) => {
            let v = *n.get_ref();
            if !(v.is_finite() && v > 0.0) {
                return ctx.err(
                    n.span(),
                    key("index"),
                    format!("{v} is not a positive index of refraction"),
                );
            }
            Ok(Some(v))
        }
        (None, None) => Ok(None),
    }
}

/// A material of the index table, by name: its index of refraction.
fn material_index(ctx: &Ctx, s: &Spanned<String>, key: String) -> Result<f32, SceneError> {
    Material::by_name(s.get_ref())
        .map(|m| m.index)
        .or_else(|e| ctx.err(s.span(), key, e.to_string()))
}

/// `objects[i].phong`: the local light model's coefficients over [`PhongMaterial::default`],
/// with the object's index of refraction.
fn phong_material(pf: PhongFile, index: Option<f32>) -> PhongMaterial {
    let pd = PhongMaterial::default();
    let v3 = |v: Option<[f32; 3]>, d: Vec3| v.map_or(d, Vec3::from);
    PhongMaterial {
        emission: v3(pf.emission, pd.emission),
        ambient: v3(pf.ambient, pd.ambient),
        diffuse: v3(pf.diffuse, pd.diffuse),
        specular: v3(pf.specular, pd.specular),
        shininess: pf.shininess.unwrap_or(pd.shininess),
        transmission: v3(pf.transmission, pd.transmission),
        transmission_exponent: pf.transmission_exponent.unwrap_or(pd.transmission_exponent),
        index: index.unwrap_or(pd.index),
    }
}
