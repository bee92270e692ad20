// preamble.wgsl: what every WGSL twin opens with, the twin of transforms.rs (and of glsl.rs's
// pow), line for line. Each shader's WGSL is this file followed by the shader's own.
// Binding contract: group 0, binding 0 the uniforms, 1 the cube map, 2 its sampler.
// Each shader defines its own `struct Uniforms`, opening with the four matrices that
// Transforms::pack writes:
//     mvp: mat4x4<f32>,            // MVPMatrix (the backend supplies it in wgpu's depth range)
//     model_view: mat4x4<f32>,     // MVMatrix
//     normal_matrix: mat4x4<f32>,  // NormalMatrix, the 3x3 in the upper left
//     texture_matrix: mat4x4<f32>, // TextureMatrix

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var env: texture_cube<f32>;
@group(0) @binding(2) var env_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>, // MCVertex
    @location(1) normal: vec3<f32>,   // MCNormal
}

struct SurfaceVaryings {
    @builtin(position) position: vec4<f32>, // gl_Position
    @location(0) ec_position: vec3<f32>,    // ecPosition.xyz / ecPosition.w
    @location(1) normal: vec3<f32>,         // normalize(NormalMatrix * MCNormal)
}

// pow as prism defines it: 0 for a negative base (GLSL and WGSL leave it undefined).
fn glsl_pow(x: f32, y: f32) -> f32 {
    return select(pow(x, y), 0.0, x < 0.0);
}

// vec3(TextureMatrix * vec4(v, 1.0))
fn through_texture_matrix(v: vec3<f32>) -> vec3<f32> {
    return (u.texture_matrix * vec4<f32>(v, 1.0)).xyz;
}

fn normal_matrix() -> mat3x3<f32> {
    return mat3x3<f32>(u.normal_matrix[0].xyz, u.normal_matrix[1].xyz, u.normal_matrix[2].xyz);
}

// SurfaceVaryings::vertex: the lines every vertex shader shares, and the per-fragment variants'
// whole vertex stage.
fn surface(v: VertexIn) -> SurfaceVaryings {
    let mc_vertex = vec4<f32>(v.position, 1.0);
    let ec_position = u.model_view * mc_vertex;       // vec4 ecPosition = MVMatrix * MCVertex;
    var s: SurfaceVaryings;
    s.ec_position = ec_position.xyz / ec_position.w;  // ecPosition.xyz / ecPosition.w
    s.normal = normalize(normal_matrix() * v.normal); // normalize(NormalMatrix * MCNormal)
    s.position = u.mvp * mc_vertex;                   // gl_Position = MVPMatrix * MCVertex;
    return s;
}
