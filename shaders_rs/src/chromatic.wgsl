// chromatic.wgsl: the Orange Book's chromatic aberration shader, the WGSL twin of chromatic.rs,
// line for line. It follows preamble.wgsl (bindings, VertexIn, SurfaceVaryings, surface()),
// which reads `u`.

struct Uniforms {
    mvp: mat4x4<f32>,            // MVPMatrix
    model_view: mat4x4<f32>,     // MVMatrix
    normal_matrix: mat4x4<f32>,  // NormalMatrix, the 3x3 in the upper left
    texture_matrix: mat4x4<f32>, // TextureMatrix
    eta_r: f32,                  // EtaR
    eta_g: f32,                  // EtaG
    eta_b: f32,                  // EtaB
    fresnel_power: f32,          // FresnelPower
}

struct ChromaticVaryings {
    @builtin(position) position: vec4<f32>, // gl_Position
    @location(0) reflect_dir: vec3<f32>,    // Reflect
    @location(1) refract_r: vec3<f32>,      // RefractR
    @location(2) refract_g: vec3<f32>,      // RefractG
    @location(3) refract_b: vec3<f32>,      // RefractB
    @location(4) ratio: f32,                // Ratio
}

// Chromatic::varyings: Ratio, RefractR/G/B and Reflect from the unit view direction i and normal n.
fn varyings(position: vec4<f32>, i: vec3<f32>, n: vec3<f32>) -> ChromaticVaryings {
    let eta_g = u.eta_g;
    let f = ((1.0 - eta_g) * (1.0 - eta_g)) / ((1.0 + eta_g) * (1.0 + eta_g)); // const float F = ...
    var out: ChromaticVaryings;
    out.position = position;
    out.ratio = f + (1.0 - f) * glsl_pow(1.0 - dot(-i, n), u.fresnel_power); // Ratio = ...
    let refract_r = refract(i, n, u.eta_r);             // RefractR = refract(i, n, EtaR);
    out.refract_r = through_texture_matrix(refract_r);  // RefractR = vec3(TextureMatrix * ...);
    let refract_g = refract(i, n, u.eta_g);             // RefractG = refract(i, n, EtaG);
    out.refract_g = through_texture_matrix(refract_g);  // RefractG = vec3(TextureMatrix * ...);
    let refract_b = refract(i, n, u.eta_b);             // RefractB = refract(i, n, EtaB);
    out.refract_b = through_texture_matrix(refract_b);  // RefractB = vec3(TextureMatrix * ...);
    let reflected = reflect(i, n);                      // Reflect = reflect(i, n);
    out.reflect_dir = through_texture_matrix(reflected); // Reflect = vec3(TextureMatrix * ...);
    return out;
}

// Chromatic::fragment: one lookup per refracted channel, mix(refractColor, reflectColor, Ratio).
fn shade(v: ChromaticVaryings) -> vec4<f32> {
    var refract_color: vec3<f32>;
    refract_color.r = textureSample(env, env_sampler, v.refract_r).r;       // refractColor.r = ...
    refract_color.g = textureSample(env, env_sampler, v.refract_g).g;       // refractColor.g = ...
    refract_color.b = textureSample(env, env_sampler, v.refract_b).b;       // refractColor.b = ...
    let reflect_color = textureSample(env, env_sampler, v.reflect_dir).rgb; // reflectColor = ...
    let color = mix(refract_color, reflect_color, v.ratio);                // color = mix(...);
    return vec4<f32>(color, 1.0);                                           // gl_FragColor = ...
}

@vertex
fn vs_main(v: VertexIn) -> ChromaticVaryings {
    let s = surface(v);               // vec4 ecPosition = MVMatrix * MCVertex; gl_Position = MVPMatrix * MCVertex;
    let i = normalize(s.ec_position); // vec3 i = normalize(ecPosition.xyz / ecPosition.w);
    let n = s.normal;                 // vec3 n = normalize(NormalMatrix * MCNormal);
    return varyings(s.position, i, n);
}

@fragment
fn fs_main(v: ChromaticVaryings) -> @location(0) vec4<f32> {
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
