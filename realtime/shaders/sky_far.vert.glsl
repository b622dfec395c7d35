#version 450 core
// One triangle that covers the viewport on the far plane (window depth 1, the cleared depth):
// with depth test "equal" after a depth pre-pass it reaches exactly the pixels no solid covers.
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    gl_Position = vec4(p * 2.0 - 1.0, 1.0, 1.0);
}
