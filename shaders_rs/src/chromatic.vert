// chromatic.vert: the Orange Book's chromatic aberration shader (OpenGL Shading Language, 3rd ed.,
// §14.4), vertex stage, as the slide writes it; chromatic.rs is its Rust form, chromatic.wgsl
// its WGSL twin. One change: EtaR, EtaG, EtaB and FresnelPower are uniforms initialised to the
// slide's constants (so a scene's material can set them), and F, computed from the uniform
// EtaG, is therefore a plain float rather than a const.
#version 140

in vec4 MCVertex;
in vec3 MCNormal;

uniform mat4 MVMatrix;
uniform mat4 MVPMatrix;
uniform mat3 NormalMatrix;
uniform mat4 TextureMatrix;

uniform float EtaR = 0.65;
uniform float EtaG = 0.67;         // Ratio of indices of refraction
uniform float EtaB = 0.69;
uniform float FresnelPower = 5.0;

out vec3  Reflect;
out vec3  RefractR;
out vec3  RefractG;
out vec3  RefractB;
out float Ratio;

void main()
{
    vec4 ecPosition = MVMatrix * MCVertex;
    vec3 i = normalize(ecPosition.xyz / ecPosition.w);
    vec3 n = normalize(NormalMatrix * MCNormal);

    float F = ((1.0-EtaG) * (1.0-EtaG)) / ((1.0+EtaG) * (1.0+EtaG));
    Ratio = F + (1.0 - F) * pow((1.0 - dot(-i, n)), FresnelPower);

    RefractR = refract(i, n, EtaR);
    RefractR = vec3(TextureMatrix * vec4(RefractR, 1.0));

    RefractG = refract(i, n, EtaG);
    RefractG = vec3(TextureMatrix * vec4(RefractG, 1.0));

    RefractB = refract(i, n, EtaB);
    RefractB = vec3(TextureMatrix * vec4(RefractB, 1.0));

    Reflect = reflect(i, n);
    Reflect = vec3(TextureMatrix * vec4(Reflect, 1.0));

    gl_Position = MVPMatrix * MCVertex;
}
