// fresnel.frag: the Orange Book's Fresnel shader (OpenGL Shading Language, 3rd ed., §14.3),
// fragment stage, as the slide writes it; fresnel.rs is its Rust form, fresnel.wgsl its WGSL
// twin.
#version 140

uniform samplerCube Cubemap;

in vec3  Reflect;
in vec3  Refract;
in float Ratio;

void main()
{
    vec3 refractColor = vec3(texture(Cubemap, Refract));
    vec3 reflectColor = vec3(texture(Cubemap, Reflect));

    vec3 color = mix(refractColor, reflectColor, Ratio);

    gl_FragColor = vec4(color, 1.0);
}
