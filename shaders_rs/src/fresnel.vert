// fresnel.vert: the Orange Book's Fresnel shader (OpenGL Shading Language, 3rd ed., §14.3),
// vertex stage, as the slide writes it; fresnel.rs is its Rust form, fresnel.wgsl its WGSL twin.
// One change: Eta and FresnelPower are uniforms initialised to the slide's constants (so a
// scene's material can set them), and F, computed from the uniform Eta, is therefore a plain
// float rather than a const.
#version 140

in vec4 MCVertex;
in vec3 MCNormal;

uniform mat4 MVMatrix;
uniform mat4 MVPMatrix;
uniform mat3 NormalMatrix;
uniform mat4 TextureMatrix;

uniform float Eta = 0.66;          // Ratio of indices of refraction
uniform float FresnelPower = 5.0;

out vec3  Reflect;
out vec3  Refract;
out float Ratio;

void main()
{
    vec4 ecPosition = MVMatrix * MCVertex;
    vec3 i = normalize(ecPosition.xyz / ecPosition.w);
    vec3 n = normalize(NormalMatrix * MCNormal);

    float F = ((1.0-Eta) * (1.0-Eta)) / ((1.0+Eta) * (1.0+Eta));
    Ratio = F + (1.0 - F) * pow((1.0 - dot(-i, n)), FresnelPower);

    Refract = refract(i, n, Eta);
    Refract = vec3(TextureMatrix * vec4(Refract, 1.0));

    Reflect = reflect(i, n);
    Reflect = vec3(TextureMatrix * vec4(Reflect, 1.0));

    gl_Position = MVPMatrix * MCVertex;
}
