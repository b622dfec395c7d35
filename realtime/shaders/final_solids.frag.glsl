#version 450 core
// Final pass, step 2, where no water is in front: the solid (or sky) seen straight through
// the pixel keeps what the refraction pass shaded; the water's effect buffers hold nothing.
uniform sampler2D refraction_colour;
uniform sampler2D refraction_position;
uniform sampler2D refraction_normal;
#include "lib/final_outputs.glsl"

void main() {
    ivec2 t = ivec2(gl_FragCoord.xy);
    out_final = vec4(texelFetch(refraction_colour, t, 0).rgb, 0.0);
    out_reflection = vec4(0.0);
    out_refraction = vec4(0.0);
    out_absorption = vec4(0.0);
    out_position = vec4(texelFetch(refraction_position, t, 0).xyz, 0.0);
    out_normal = vec4(texelFetch(refraction_normal, t, 0).xyz, 0.0);
}
