#version 450 core
// The visible point of the displaced water surface behind each pixel (alpha 1 marks water),
// so that later full-screen passes shade exactly that point once per pixel.
layout(early_fragment_tests) in;
in vec3 v_position;
layout(location = 0) out vec4 out_position;  // m, 1

void main() {
    out_position = vec4(v_position, 1.0);
}
