#version 450 core
// Depth-only passes (shadow map, water depth): the depth buffer is the output.
void main() {
}
