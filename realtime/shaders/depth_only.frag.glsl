#version 450 core
// Depth-only draws (shadow map, the refraction pass's pre-pass): the depth buffer is the output.
void main() {
}
