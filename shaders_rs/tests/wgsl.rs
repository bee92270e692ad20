//! The WGSL twins, parsed and validated by naga 30 (the naga of wgpu 30.0.2), their binding
//! contract checked, and their `Uniforms` layouts (size and member offsets, as naga computes
//! them from WGSL's layout rules) checked against what `uniforms()` packs. Every twin is the
//! shared preamble followed by the shader's own file, which declares nothing the preamble does.

use glam::Vec4;
use naga::proc::Layouter;
use naga::valid::{Capabilities, ValidationFlags, Validator};
use naga::{AddressSpace, ImageClass, ImageDimension, Module, ShaderStage, TypeInner};
use prism_shaders::{
    Chromatic, Fresnel, PREAMBLE_WGSL, PhongRefract, Plain, Transforms, chromatic, fresnel, phong_refract, plain,
};

/// Every shader's WGSL, named after its own file.
const TWINS: [(&str, &str); 4] = [
    ("fresnel.wgsl", fresnel::WGSL),
    ("chromatic.wgsl", chromatic::WGSL),
    ("phong_refract.wgsl", phong_refract::WGSL),
    ("plain.wgsl", plain::WGSL),
];

/// The least `Uniforms` the preamble needs: the four matrices of `Transforms::pack`.
const MATRICES_ONLY: &str = "struct Uniforms {
    mvp: mat4x4<f32>,
    model_view: mat4x4<f32>,
    normal_matrix: mat4x4<f32>,
    texture_matrix: mat4x4<f32>,
}
";

/// Parses and validates `source`, with naga's own diagnostics on failure.
fn module(name: &str, source: &str) -> Module {
    let module =
        naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    Validator::new(ValidationFlags::all(), Capabilities::default())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    module
}

/// The entry points and the group-0 bindings every twin must have.
fn check_contract(name: &str, m: &Module) {
    for (entry, stage) in [
        ("vs_main", ShaderStage::Vertex),
        ("fs_main", ShaderStage::Fragment),
        ("vs_per_fragment", ShaderStage::Vertex),
        ("fs_per_fragment", ShaderStage::Fragment),
    ] {
        let found = m.entry_points.iter().find(|e| e.name == entry);
        assert_eq!(found.map(|e| e.stage), Some(stage), "{name}: entry point {entry}");
    }
    let binding = |b: u32| {
        m.global_variables
            .iter()
            .map(|(_, g)| g)
            .find(|g| g.binding.as_ref().is_some_and(|r| r.group == 0 && r.binding == b))
            .unwrap_or_else(|| panic!("{name}: no @group(0) @binding({b})"))
    };
    let u = binding(0);
    assert_eq!(u.space, AddressSpace::Uniform, "{name}: binding 0");
    assert_eq!(u.name.as_deref(), Some("u"));
    let env = binding(1);
    assert!(
        matches!(
            m.types[env.ty].inner,
            TypeInner::Image {
                dim: ImageDimension::Cube,
                arrayed: false,
                class: ImageClass::Sampled { .. }
            }
        ),
        "{name}: binding 1 is not a texture_cube"
    );
    assert!(matches!(
        m.types[binding(2).ty].inner,
        TypeInner::Sampler { comparison: false }
    ));
}

/// `(byte size, [(member, byte offset)])` of the uniform struct.
fn uniform_layout(m: &Module) -> (u32, Vec<(String, u32)>) {
    let mut layouter = Layouter::default();
    layouter.update(m.to_ctx()).expect("layout");
    let u = m
        .global_variables
        .iter()
        .find(|(_, g)| g.space == AddressSpace::Uniform)
        .unwrap()
        .1;
    let TypeInner::Struct { members, .. } = &m.types[u.ty].inner else {
        panic!("not a struct")
    };
    let offsets = members
        .iter()
        .map(|s| (s.name.clone().unwrap_or_default(), s.offset))
        .collect();
    (layouter[u.ty].size, offsets)
}

/// Checks the struct size against `packed` floats and each listed member's offset (in floats).
fn check_layout(name: &str, m: &Module, packed: usize, members: &[(&str, usize)]) {
    let (size, offsets) = uniform_layout(m);
    assert_eq!(size as usize, packed * 4, "{name}: Uniforms size vs uniforms().len()");
    for (member, float_index) in members {
        let offset = offsets.iter().find(|(n, _)| n == member).map(|(_, o)| *o);
        assert_eq!(offset, Some(*float_index as u32 * 4), "{name}: offset of {member}");
    }
}

const MATRICES: [(&str, usize); 4] = [
    ("mvp", 0),
    ("model_view", 16),
    ("normal_matrix", 32),
    ("texture_matrix", 48),
];

#[test]
fn fresnel_wgsl_is_valid_and_matches_its_packing() {
    let m = module("fresnel.wgsl", fresnel::WGSL);
    check_contract("fresnel.wgsl", &m);
    let packed = Fresnel::default().uniforms(&Transforms::default()).len();
    let mut members = MATRICES.to_vec();
    members.extend([("eta", 64), ("fresnel_power", 65)]);
    check_layout("fresnel.wgsl", &m, packed, &members);
}

#[test]
fn chromatic_wgsl_is_valid_and_matches_its_packing() {
    let m = module("chromatic.wgsl", chromatic::WGSL);
    check_contract("chromatic.wgsl", &m);
    let packed = Chromatic::default().uniforms(&Transforms::default()).len();
    let mut members = MATRICES.to_vec();
    members.extend([("eta_r", 64), ("eta_g", 65), ("eta_b", 66), ("fresnel_power", 67)]);
    check_layout("chromatic.wgsl", &m, packed, &members);
}

#[test]
fn phong_refract_wgsl_is_valid_and_matches_its_packing() {
    let m = module("phong_refract.wgsl", phong_refract::WGSL);
    check_contract("phong_refract.wgsl", &m);
    let packed = PhongRefract::default().uniforms(&Transforms::default()).len();
    let mut members = MATRICES.to_vec();
    members.extend([
        ("global_ambient", 64),
        ("outside_index", 68),
        ("light_count", 69),
        ("material", 72),
        ("lights", 96),
    ]);
    check_layout("phong_refract.wgsl", &m, packed, &members);
}

#[test]
fn plain_wgsl_is_valid_and_matches_its_packing() {
    let m = module("plain.wgsl", plain::WGSL);
    check_contract("plain.wgsl", &m);
    let shader = Plain {
        color: Vec4::new(0.8, 0.2, 0.1, 0.5),
    };
    let packed = shader.uniforms(&Transforms::default()).len();
    let mut members = MATRICES.to_vec();
    members.push(("color", 64));
    members.push(("opacity", 68));
    check_layout("plain.wgsl", &m, packed, &members);
}

#[test]
fn every_twin_is_the_preamble_then_its_own_file() {
    for (name, wgsl) in TWINS {
        let own = wgsl.strip_prefix(PREAMBLE_WGSL);
        assert!(
            own.is_some_and(|own| !own.is_empty()),
            "{name}: does not open with the preamble"
        );
    }
}

#[test]
fn preamble_needs_only_the_four_matrices() {
    let source = format!("{PREAMBLE_WGSL}{MATRICES_ONLY}");
    let m = module("preamble.wgsl", &source);
    let mut names = preamble_names();
    names.sort();
    assert_eq!(
        names,
        [
            "SurfaceVaryings",
            "VertexIn",
            "env",
            "env_sampler",
            "glsl_pow",
            "normal_matrix",
            "surface",
            "through_texture_matrix",
            "u",
        ]
    );
    assert_eq!(m.global_variables.len(), 3, "the preamble binds u, env and env_sampler");
}

#[test]
fn no_twin_redeclares_the_preamble() {
    let shared = preamble_names();
    for (name, wgsl) in TWINS {
        let own = wgsl.strip_prefix(PREAMBLE_WGSL).unwrap_or(wgsl);
        assert!(
            !own.contains("@group("),
            "{name}: binds a resource itself; the preamble binds them all"
        );
        let declared = module_scope_names(own);
        assert!(
            declared.iter().any(|d| d == "Uniforms"),
            "{name}: no struct Uniforms of its own"
        );
        for d in &declared {
            assert!(
                !shared.contains(d),
                "{name}: re-declares `{d}`, which the preamble declares"
            );
        }
    }
}

/// The names the preamble declares at module scope (types, functions, bindings), as naga sees
/// them once a `Uniforms` is supplied.
fn preamble_names() -> Vec<String> {
    let source = format!("{PREAMBLE_WGSL}{MATRICES_ONLY}");
    let m = naga::front::wgsl::parse_str(&source).expect("preamble parses");
    let types = m.types.iter().filter_map(|(_, t)| t.name.clone());
    let functions = m.functions.iter().filter_map(|(_, f)| f.name.clone());
    let globals = m.global_variables.iter().filter_map(|(_, g)| g.name.clone());
    let constants = m.constants.iter().filter_map(|(_, c)| c.name.clone());
    types
        .chain(functions)
        .chain(globals)
        .chain(constants)
        .filter(|n| n != "Uniforms")
        .collect()
}

/// The names a WGSL file declares at module scope: every `struct`, `fn`, `const`, `alias`,
/// `override` and `var` that opens a line (attributes before it skipped).
fn module_scope_names(source: &str) -> Vec<String> {
    let mut names = Vec::new();
    for line in source.lines().filter(|l| !l.starts_with([' ', '\t', '/', '}'])) {
        let mut words = line.split_whitespace().skip_while(|w| w.starts_with('@'));
        let Some(keyword) = words.next() else { continue };
        let keyword = keyword.split('<').next().unwrap_or(keyword);
        if ["struct", "fn", "const", "alias", "override", "var"].contains(&keyword) {
            let name = words.next().unwrap_or_default();
            let end = name
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(name.len());
            names.push(name[..end].to_string());
        }
    }
    names
}
