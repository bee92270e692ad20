// prism's coverage pass: every covered pixel gets the draw's object_id + 1 (R32Uint target).
// The fragment stage pairs with the draw's own vertex stage (CoverageSource::DrawShader) or
// with vs_clip below (CoverageSource::ClipFromObject). Group 0 stays the draw's own.

struct Coverage {
    clip_from_object: mat4x4<f32>,
    // x = object_id + 1; y, z, w unused (uniform structs are 16-byte granular).
    id: vec4<u32>,
}

@group(1) @binding(0) var<uniform> coverage: Coverage;

@vertex
fn vs_clip(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return coverage.clip_from_object * vec4<f32>(position, 1.0);
}

@fragment
fn fs_id() -> @location(0) u32 {
    return coverage.id.x;
}
