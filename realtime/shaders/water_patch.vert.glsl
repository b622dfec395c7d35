#version 450 core
// Water, tessellation path: the patch corners pass through.
in vec2 in_xz;
out vec2 c_xz;

void main() {
    c_xz = in_xz;
}
