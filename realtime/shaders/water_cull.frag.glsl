#version 450 core
// Final pass, step 1: the water pixels as a depth mask, 0 where the water depth pass stored a
// visible water point, 1 elsewhere, so that the depth test sends each pixel to the one of the
// two draws that shades it and the water's shading never runs on a block of pixels without
// water.
uniform sampler2D water_position;

void main() {
    gl_FragDepth = texelFetch(water_position, ivec2(gl_FragCoord.xy), 0).w >= 0.5 ? 0.0 : 1.0;
}
