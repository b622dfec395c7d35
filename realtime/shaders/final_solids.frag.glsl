#version 450 core
// Final pass, step 1: the solids as the refraction pass shaded them, with their depth.
uniform sampler2D refraction_colour;
uniform sampler2D refraction_position;
uniform sampler2D refraction_normal;
uniform sampler2D refraction_depth;
layout(location = 0) out vec4 out_final;       // radiance, water mask
layout(location = 1) out vec4 out_reflection;  // reflection term, reflectance
layout(location = 2) out vec4 out_refraction;  // refraction term, 0
layout(location = 3) out vec4 out_absorption;  // transmittance, 0
layout(location = 4) out vec4 out_position;
layout(location = 5) out vec4 out_normal;

void main() {
    ivec2 t = ivec2(gl_FragCoord.xy);
    out_final = vec4(texelFetch(refraction_colour, t, 0).rgb, 0.0);
    out_reflection = vec4(0.0);
    out_refraction = vec4(0.0);
    out_absorption = vec4(0.0);
    out_position = vec4(texelFetch(refraction_position, t, 0).xyz, 0.0);
    out_normal = vec4(texelFetch(refraction_normal, t, 0).xyz, 0.0);
    gl_FragDepth = texelFetch(refraction_depth, t, 0).r;
}
