// sky.vert: the sky box draw in GLSL, the twin of render.rs's sky (and of the wgpu backend's
// sky.wgsl): one full-screen triangle given in NDC, passed through.
#version 140

in vec4 MCVertex;  // the triangle's NDC (x, y, 0, 1)

out vec2 Ndc;

void main()
{
    Ndc = MCVertex.xy;
    gl_Position = vec4(MCVertex.xy, 0.0, 1.0);
}
