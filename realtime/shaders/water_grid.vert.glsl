#version 450 core
// Water, grid path: the grid vertices as displaced by water_displace.frag.glsl.
in vec3 in_position;
uniform mat4 view_proj;
out vec3 v_position;

void main() {
    v_position = in_position;
    gl_Position = view_proj * vec4(v_position, 1.0);
}
