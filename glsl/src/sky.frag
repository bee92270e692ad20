// sky.frag: each fragment looks up the environment along the eye-space ray through the pixel,
// d = (ProjectionMatrix⁻¹ · (x, y, 1, 1)).xyz / w, the same eye-space directions the slide
// shaders' Reflect and Refract use. No depth test; drawn first.
#version 140

uniform mat4 InverseProjection;  // GL's ProjectionMatrix⁻¹ (NDC z = 1 is the far plane)
uniform samplerCube Cubemap;

in vec2 Ndc;

void main()
{
    vec4 p = InverseProjection * vec4(Ndc, 1.0, 1.0);
    gl_FragColor = texture(Cubemap, p.xyz / p.w);
}
