// phong_refract.wgsl: the lecture's local light model with a transmitted term, the WGSL twin of
// phong_refract.rs, line for line:
//   I = E + Ga*Ka + sum Att*Spot*(Ia*Ka + Id*Kd*(N.L) + Is*Ks*(R.V)^ns + Is*Kt*(T.V)^nt)
// It follows preamble.wgsl (bindings, VertexIn, SurfaceVaryings, surface()), which reads `u`;
// this shader does not sample the cube map the preamble binds.

const MAX_LIGHTS: u32 = 8u; // GL's minimum GL_MAX_LIGHTS

struct Light {                 // glLight, in eye coordinates
    position: vec4<f32>,       // GL_POSITION: w = 0 directional (xyz toward the light)
    ambient: vec4<f32>,        // Ia (rgb)
    diffuse: vec4<f32>,        // Id (rgb)
    specular: vec4<f32>,       // Is (rgb)
    spot_direction: vec4<f32>, // xyz: GL_SPOT_DIRECTION, w: GL_SPOT_EXPONENT
    attenuation: vec4<f32>,    // kc, kl, kq, GL_SPOT_CUTOFF (degrees)
}

struct PhongMaterial {
    emission: vec4<f32>,        // E
    ambient: vec4<f32>,         // Ka
    diffuse: vec4<f32>,         // Kd
    specular: vec4<f32>,        // Ks
    transmission: vec4<f32>,    // Kt
    shininess: f32,             // ns
    transmission_exponent: f32, // nt
    index: f32,                 // n_t
    _pad: f32,
}

struct Uniforms {
    mvp: mat4x4<f32>,            // MVPMatrix
    model_view: mat4x4<f32>,     // MVMatrix
    normal_matrix: mat4x4<f32>,  // NormalMatrix, the 3x3 in the upper left
    texture_matrix: mat4x4<f32>, // TextureMatrix (unused here)
    global_ambient: vec4<f32>,   // Ga (rgb)
    outside_index: f32,          // n_i
    light_count: u32,
    _pad: vec2<f32>,
    material: PhongMaterial,
    lights: array<Light, MAX_LIGHTS>,
}

struct PhongVaryings {
    @builtin(position) position: vec4<f32>, // gl_Position
    @location(0) color: vec4<f32>,          // Color
}

// Light::direction_from: L (unit, toward the light) in xyz, the distance d in w.
fn direction_from(light: Light, p: vec3<f32>) -> vec4<f32> {
    if (light.position.w == 0.0) {
        return vec4<f32>(normalize(light.position.xyz), 0.0);
    }
    let to_light = light.position.xyz / light.position.w - p;
    return vec4<f32>(normalize(to_light), length(to_light));
}

// Light::attenuation: Att = 1/(kc + kl*d + kq*d*d), 1 for a directional light.
fn attenuation(light: Light, d: f32) -> f32 {
    if (light.position.w == 0.0) {
        return 1.0;
    }
    let k = light.attenuation;
    let denominator = k.x + k.y * d + k.z * d * d;
    return 1.0 / max(denominator, 1.17549435e-38);
}

// Light::spot_factor: max(dot(-L, S), 0)^exponent inside the cone, 0 outside, 1 for 180 degrees.
fn spot_factor(light: Light, l: vec3<f32>) -> f32 {
    let cutoff = light.attenuation.w;
    if (cutoff >= 180.0) {
        return 1.0;
    }
    let s = dot(-l, normalize(light.spot_direction.xyz));
    if (s < cos(radians(cutoff))) {
        return 0.0;
    }
    return glsl_pow(max(s, 0.0), light.spot_direction.w);
}

// optics::lecture_refraction: T = [K(N.L) - sqrt(1 - K^2(1 - (N.L)^2))]N - K*L; w = 0 on TIR.
fn lecture_refraction(n: vec3<f32>, l: vec3<f32>, k: f32) -> vec4<f32> {
    let n_dot_l = dot(n, l);
    let radicand = 1.0 - k * k * (1.0 - n_dot_l * n_dot_l);
    if (radicand < 0.0) {
        return vec4<f32>(0.0);
    }
    return vec4<f32>((k * n_dot_l - sqrt(radicand)) * n - k * l, 1.0);
}

// PhongRefract::light_model: I at the eye-space point p with unit normal n, clamped, alpha 1.
fn light_model(p: vec3<f32>, n: vec3<f32>) -> vec4<f32> {
    let m = u.material;
    let v = normalize(-p);                                          // V: toward the eye
    let k = u.outside_index / m.index;                              // K = n_i / n_t
    var color = m.emission.rgb + u.global_ambient.rgb * m.ambient.rgb; // E + Ga*Ka
    for (var j = 0u; j < min(u.light_count, MAX_LIGHTS); j++) {
        let light = u.lights[j];
        let ld = direction_from(light, p);
        let l = ld.xyz;
        let n_dot_l = max(dot(n, l), 0.0);                          // N.L, clamped
        let r = reflect(-l, n);                                     // R: L mirrored about N
        let specular = select(0.0, glsl_pow(max(dot(r, v), 0.0), m.shininess), n_dot_l > 0.0); // (R.V)^ns
        let n_toward_light = select(n, -n, dot(n, l) < 0.0);
        let t = lecture_refraction(n_toward_light, l, k);
        let transmitted = select(0.0, glsl_pow(max(dot(t.xyz, v), 0.0), m.transmission_exponent), t.w > 0.0); // (T.V)^nt
        let att_spot = attenuation(light, ld.w) * spot_factor(light, l); // Att*Spot
        color += att_spot
            * (light.ambient.rgb * m.ambient.rgb                    // Ia*Ka
                + light.diffuse.rgb * m.diffuse.rgb * n_dot_l       // Id*Kd*(N.L)
                + light.specular.rgb * m.specular.rgb * specular    // Is*Ks*(R.V)^ns
                + light.specular.rgb * m.transmission.rgb * transmitted); // Is*Kt*(T.V)^nt
    }
    return vec4<f32>(clamp(color, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}

@vertex
fn vs_main(v: VertexIn) -> PhongVaryings {
    let s = surface(v);            // vec4 ecPosition = MVMatrix * MCVertex; gl_Position = MVPMatrix * MCVertex;
    let p = s.ec_position;         // vec3 p = ecPosition.xyz / ecPosition.w;
    let n = s.normal;              // vec3 n = normalize(NormalMatrix * MCNormal);
    var out: PhongVaryings;
    out.color = light_model(p, n); // Color = lightModel(p, n);
    out.position = s.position;
    return out;
}

@fragment
fn fs_main(v: PhongVaryings) -> @location(0) vec4<f32> {
    return v.color; // gl_FragColor = Color;
}

@vertex
fn vs_per_fragment(v: VertexIn) -> SurfaceVaryings {
    return surface(v);
}

@fragment
fn fs_per_fragment(s: SurfaceVaryings) -> @location(0) vec4<f32> {
    return light_model(s.ec_position, normalize(s.normal)); // renormalize the interpolated normal
}
