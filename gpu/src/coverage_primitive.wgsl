// The coverage pass where the adapter has primitive indices: the draw's object_id + 1 into the
// first R32Uint target, and the triangle's index in the draw (GL's gl_PrimitiveID) into the
// second. Group 1 is coverage.wgsl's.
enable primitive_index;

struct Coverage {
    clip_from_object: mat4x4<f32>,
    id: vec4<u32>,
}

@group(1) @binding(0) var<uniform> coverage: Coverage;

struct Ids {
    @location(0) object: u32,
    @location(1) primitive: u32,
}

@fragment
fn fs_id_primitive(@builtin(primitive_index) primitive: u32) -> Ids {
    return Ids(coverage.id.x, primitive);
}
