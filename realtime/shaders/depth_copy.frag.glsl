#version 450 core
// The solids' depth from the refraction pass, written into another depth buffer (the stored
// value can come back up to one step of the 24-bit buffer farther than it went in).
uniform sampler2D refraction_depth;

void main() {
    gl_FragDepth = texelFetch(refraction_depth, ivec2(gl_FragCoord.xy), 0).r;
}
