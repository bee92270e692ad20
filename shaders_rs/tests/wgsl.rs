//! The WGSL twins, parsed and validated by naga 30 (the naga of wgpu 30.0.2), their binding
//! contract checked, and their `Uniforms` layouts (size and member offsets, as naga computes
//! them from WGSL's layout rules) checked against what `uniforms()` packs.

use naga::proc::Layouter;
use naga::valid::{Capabilities, ValidationFlags, Validator};
use naga::{AddressSpace, ImageClass, ImageDimension, Module, ShaderStage, TypeInner};
use prism_shaders::{
    Chromatic, Fresnel, PhongRefract, Transforms, chromatic, fresnel, phong_refract,
};

/// Parses and validates `source`, with naga's own diagnostics on failure.
fn module(name: &str, source: &str) -> Module {
    let module = naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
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
        assert_eq!(
            found.map(|e| e.stage),
            Some(stage),
            "{name}: entry point {entry}"
        );
    }
    let binding = |b: u32| {
        m.global_variables
            .iter()
            .map(|(_, g)| g)
            .find(|g| {
                g.binding
                    .as_ref()
                    .is_some_and(|r| r.group == 0 && r.binding == b)
            })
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
    assert_eq!(
        size as usize,
        packed * 4,
        "{name}: Uniforms size vs uniforms().len()"
    );
    for (member, float_index) in members {
        let offset = offsets.iter().find(|(n, _)| n == member).map(|(_, o)| *o);
        assert_eq!(
            offset,
            Some(*float_index as u32 * 4),
            "{name}: offset of {member}"
        );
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
    members.extend([
        ("eta_r", 64),
        ("eta_g", 65),
        ("eta_b", 66),
        ("fresnel_power", 67),
    ]);
    check_layout("chromatic.wgsl", &m, packed, &members);
}

#[test]
fn phong_refract_wgsl_is_valid_and_matches_its_packing() {
    let m = module("phong_refract.wgsl", phong_refract::WGSL);
    check_contract("phong_refract.wgsl", &m);
    let packed = PhongRefract::default()
        .uniforms(&Transforms::default())
        .len();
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
