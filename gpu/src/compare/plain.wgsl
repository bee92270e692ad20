// plain.wgsl: the WGSL twin of render.rs's `Plain` shader, line for line: a constant colour
// under a headlight, both faces lit, rgb·(0.25 + 0.75·|dot(n, -i)|), alpha from the colour
// (already multiplied by the object's opacity).
// Binding contract: group 0, binding 0 the uniforms, 1 the cube map, 2 its sampler (unused).

struct Uniforms {
    mvp: mat4x4<f32>,            // MVPMatrix (already in wgpu's depth range)
    model_view: mat4x4<f32>,     // MVMatrix
    normal_matrix: mat4x4<f32>,  // NormalMatrix, the 3x3 in the upper left
    texture_matrix: mat4x4<f32>, // TextureMatrix (unused)
    color: vec4<f32>,            // Plain::color, alpha times opacity
}

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var env: texture_cube<f32>;
@group(0) @binding(2) var env_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>, // MCVertex
    @location(1) normal: vec3<f32>,   // MCNormal
}

struct PlainVaryings {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
}

struct SurfaceVaryings {
    @builtin(position) position: vec4<f32>,
    @location(0) ec_position: vec3<f32>, // ecPosition.xyz / ecPosition.w
    @location(1) normal: vec3<f32>,      // normalize(NormalMatrix * MCNormal)
}

fn normal_matrix() -> mat3x3<f32> {
    return mat3x3<f32>(u.normal_matrix[0].xyz, u.normal_matrix[1].xyz, u.normal_matrix[2].xyz);
}

// Plain::shade
fn shade(i: vec3<f32>, n: vec3<f32>) -> vec4<f32> {
    let lit = 0.25 + 0.75 * abs(dot(n, -i));
    return vec4<f32>(u.color.rgb * lit, u.color.a);
}

// SurfaceVaryings::vertex
fn surface(v: VertexIn) -> SurfaceVaryings {
    let mc_vertex = vec4<f32>(v.position, 1.0);
    let ec_position = u.model_view * mc_vertex;
    var s: SurfaceVaryings;
    s.position = u.mvp * mc_vertex;
    s.ec_position = ec_position.xyz / ec_position.w;
    s.normal = normalize(normal_matrix() * v.normal);
    return s;
}

@vertex
fn vs_main(v: VertexIn) -> PlainVaryings {
    let s = surface(v);
    var out: PlainVaryings;
    out.position = s.position;
    out.color = shade(normalize(s.ec_position), normalize(s.normal)); // Plain::vertex
    return out;
}

@fragment
fn fs_main(v: PlainVaryings) -> @location(0) vec4<f32> {
    return v.color;
}

@vertex
fn vs_per_fragment(v: VertexIn) -> SurfaceVaryings {
    return surface(v);
}

@fragment
fn fs_per_fragment(s: SurfaceVaryings) -> @location(0) vec4<f32> {
    return shade(normalize(s.ec_position), normalize(s.normal)); // Plain::fragment_per_fragment
}
