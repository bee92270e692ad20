// plain.wgsl: the WGSL twin of plain.rs, line for line: a constant colour under a headlight,
// both faces lit, rgb·(0.25 + 0.75·|dot(n, -i)|), alpha from the colour.
// It follows preamble.wgsl (bindings, VertexIn, SurfaceVaryings, surface()), which reads `u`;
// this shader does not sample the cube map the preamble binds.

struct Uniforms {
    mvp: mat4x4<f32>,            // MVPMatrix
    model_view: mat4x4<f32>,     // MVMatrix
    normal_matrix: mat4x4<f32>,  // NormalMatrix, the 3x3 in the upper left
    texture_matrix: mat4x4<f32>, // TextureMatrix (unused here)
    color: vec4<f32>,            // Plain::color
    opacity: f32,                // the object's, times the fragment's alpha (prism-scene's with_opacity)
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}

struct PlainVaryings {
    @builtin(position) position: vec4<f32>, // gl_Position
    @location(0) color: vec4<f32>,          // the shaded colour
}

// Plain::shade: the colour at a point with unit view direction i and unit normal n.
fn shade(i: vec3<f32>, n: vec3<f32>) -> vec4<f32> {
    let lit = 0.25 + 0.75 * abs(dot(n, -i));
    return vec4<f32>(u.color.rgb * lit, u.color.a);
}

// Plain::vertex: the shaded colour is the varying.
@vertex
fn vs_main(v: VertexIn) -> PlainVaryings {
    let s = surface(v);
    var out: PlainVaryings;
    out.position = s.position;
    out.color = shade(normalize(s.ec_position), normalize(s.normal)); // s.view_and_normal()
    return out;
}

@fragment
fn fs_main(v: PlainVaryings) -> @location(0) vec4<f32> {
    return vec4<f32>(v.color.rgb, v.color.a * u.opacity); // with_opacity
}

@vertex
fn vs_per_fragment(v: VertexIn) -> SurfaceVaryings {
    return surface(v);
}

// Plain::fragment_per_fragment: shaded from the interpolated surface.
@fragment
fn fs_per_fragment(s: SurfaceVaryings) -> @location(0) vec4<f32> {
    let c = shade(normalize(s.ec_position), normalize(s.normal)); // s.view_and_normal()
    return vec4<f32>(c.rgb, c.a * u.opacity);                   // with_opacity
}
