// fresnel.wgsl: the Orange Book's Fresnel shader, the WGSL twin of fresnel.rs, line for line.
// Binding contract: group 0, binding 0 the uniforms, 1 the cube map, 2 its sampler.
// The backend supplies `mvp` already remapped to wgpu's depth range: no remapping here.

struct Uniforms {
    mvp: mat4x4<f32>,            // MVPMatrix
    model_view: mat4x4<f32>,     // MVMatrix
    normal_matrix: mat4x4<f32>,  // NormalMatrix, the 3x3 in the upper left
    texture_matrix: mat4x4<f32>, // TextureMatrix
    eta: f32,                    // Eta
    fresnel_power: f32,          // FresnelPower
    _pad: vec2<f32>,
}

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var env: texture_cube<f32>;
@group(0) @binding(2) var env_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>, // MCVertex
    @location(1) normal: vec3<f32>,   // MCNormal
}

struct FresnelVaryings {
    @builtin(position) position: vec4<f32>, // gl_Position
    @location(0) reflect_dir: vec3<f32>,    // Reflect
    @location(1) refract_dir: vec3<f32>,    // Refract
    @location(2) ratio: f32,                // Ratio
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

// Fresnel::varyings: Ratio, Refract and Reflect from the unit view direction i and normal n.
fn varyings(position: vec4<f32>, i: vec3<f32>, n: vec3<f32>) -> FresnelVaryings {
    let eta = u.eta;
    let f = ((1.0 - eta) * (1.0 - eta)) / ((1.0 + eta) * (1.0 + eta)); // const float F = ...
    var out: FresnelVaryings;
    out.position = position;
    out.ratio = f + (1.0 - f) * glsl_pow(1.0 - dot(-i, n), u.fresnel_power); // Ratio = ...
    let refracted = refract(i, n, eta);                     // Refract = refract(i, n, Eta);
    out.refract_dir = through_texture_matrix(refracted);    // Refract = vec3(TextureMatrix * ...);
    let reflected = reflect(i, n);                          // Reflect = reflect(i, n);
    out.reflect_dir = through_texture_matrix(reflected);    // Reflect = vec3(TextureMatrix * ...);
    return out;
}

// Fresnel::fragment: mix(refractColor, reflectColor, Ratio), alpha 1.
fn shade(v: FresnelVaryings) -> vec4<f32> {
    let refract_color = textureSample(env, env_sampler, v.refract_dir).rgb; // vec3 refractColor = ...
    let reflect_color = textureSample(env, env_sampler, v.reflect_dir).rgb; // vec3 reflectColor = ...
    let color = mix(refract_color, reflect_color, v.ratio);                // color = mix(...);
    return vec4<f32>(color, 1.0);                                           // gl_FragColor = ...
}

@vertex
fn vs_main(v: VertexIn) -> FresnelVaryings {
    let mc_vertex = vec4<f32>(v.position, 1.0);
    let ec_position = u.model_view * mc_vertex;         // vec4 ecPosition = MVMatrix * MCVertex;
    let i = normalize(ec_position.xyz / ec_position.w); // vec3 i = normalize(ecPosition.xyz / ecPosition.w);
    let n = normalize(normal_matrix() * v.normal);      // vec3 n = normalize(NormalMatrix * MCNormal);
    return varyings(u.mvp * mc_vertex, i, n);           // gl_Position = MVPMatrix * MCVertex;
}

@fragment
fn fs_main(v: FresnelVaryings) -> @location(0) vec4<f32> {
    return shade(v);
}

@vertex
fn vs_per_fragment(v: VertexIn) -> SurfaceVaryings {
    let mc_vertex = vec4<f32>(v.position, 1.0);
    let ec_position = u.model_view * mc_vertex;         // vec4 ecPosition = MVMatrix * MCVertex;
    var out: SurfaceVaryings;
    out.position = u.mvp * mc_vertex;                   // gl_Position = MVPMatrix * MCVertex;
    out.ec_position = ec_position.xyz / ec_position.w;
    out.normal = normalize(normal_matrix() * v.normal); // normalize(NormalMatrix * MCNormal)
    return out;
}

@fragment
fn fs_per_fragment(s: SurfaceVaryings) -> @location(0) vec4<f32> {
    let i = normalize(s.ec_position); // the interpolated normal is no longer unit length:
    let n = normalize(s.normal);      // renormalize both
    return shade(varyings(s.position, i, n));
}
