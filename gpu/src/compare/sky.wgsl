// sky.wgsl: the WGSL twin of render.rs's sky box draw: one full-screen triangle in NDC whose
// fragments look up the environment along the eye-space ray through the pixel,
// d = (ProjectionMatrix⁻¹ · (x, y, 1, 1)).xyz / w, the same eye-space directions the slide
// shaders' Reflect and Refract use. Drawn first without a depth test, or last, behind opaque
// objects, on the far plane with LEQUAL.

struct Uniforms {
    inverse_projection: mat4x4<f32>, // GL's ProjectionMatrix⁻¹ (NDC z = 1 is the far plane)
}

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var env: texture_cube<f32>;
@group(0) @binding(2) var env_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>, // the triangle's NDC (x, y, 1)
    @location(1) normal: vec3<f32>,   // unused
}

struct SkyVaryings {
    @builtin(position) position: vec4<f32>,
    @location(0) ndc: vec2<f32>,
}

@vertex
fn vs_main(v: VertexIn) -> SkyVaryings {
    var out: SkyVaryings;
    out.position = vec4<f32>(v.position.xy, 1.0, 1.0); // the far plane: drawn behind the objects, LEQUAL
    out.ndc = v.position.xy;
    return out;
}

@fragment
fn fs_main(v: SkyVaryings) -> @location(0) vec4<f32> {
    let p = u.inverse_projection * vec4<f32>(v.ndc, 1.0, 1.0);
    return textureSample(env, env_sampler, p.xyz / p.w);
}
