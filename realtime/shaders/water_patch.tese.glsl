#version 450 core
// Water, tessellation path: the report's displacement in the evaluation shader.
#include "lib/waves.glsl"
#include <variant:geometry>
layout(quads, equal_spacing, ccw) in;
uniform mat4 view_proj;
in vec2 e_xz[];
out vec3 v_position;

void main() {
    vec2 a = mix(e_xz[0], e_xz[1], gl_TessCoord.x);
    vec2 b = mix(e_xz[3], e_xz[2], gl_TessCoord.x);
    vec2 xz = mix(a, b, gl_TessCoord.y);
    v_position = vec3(xz.x, water_level + water_displacement(xz), xz.y);
    gl_Position = view_proj * vec4(v_position, 1.0);
}
