// fresnel.wgsl: the Orange Book's Fresnel shader, the WGSL twin of fresnel.rs, line for line.
// It follows preamble.wgsl (bindings, VertexIn, SurfaceVaryings, surface()), which reads `u`.

struct Uniforms {
    mvp: mat4x4<f32>,            // MVPMatrix
    model_view: mat4x4<f32>,     // MVMatrix
    normal_matrix: mat4x4<f32>,  // NormalMatrix, the 3x3 in the upper left
    texture_matrix: mat4x4<f32>, // TextureMatrix
    eta: f32,                    // Eta
    fresnel_power: f32,          // FresnelPower
    _pad: vec2<f32>,
}

struct FresnelVaryings {
    @builtin(position) position: vec4<f32>, // gl_Position
    @location(0) reflect_dir: vec3<f32>,    // Reflect
    @location(1) refract_dir: vec3<f32>,    // Refract
    @location(2) ratio: f32,                // Ratio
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
    let s = surface(v);               // vec4 ecPosition = MVMatrix * MCVertex; gl_Position = MVPMatrix * MCVertex;
    let i = normalize(s.ec_position); // vec3 i = normalize(ecPosition.xyz / ecPosition.w);
    let n = s.normal;                 // vec3 n = normalize(NormalMatrix * MCNormal);
    return varyings(s.position, i, n);
}

@fragment
fn fs_main(v: FresnelVaryings) -> @location(0) vec4<f32> {
    return shade(v);
}

@vertex
fn vs_per_fragment(v: VertexIn) -> SurfaceVaryings {
    return surface(v);
}

@fragment
fn fs_per_fragment(s: SurfaceVaryings) -> @location(0) vec4<f32> {
    let i = normalize(s.ec_position); // the interpolated normal is no longer unit length:
    let n = normalize(s.normal);      // renormalize both
    return shade(varyings(s.position, i, n));
}
