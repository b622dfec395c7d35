#version 450 core
// Solids (pool, objects): world-space attributes, optional mirror `model` and clip plane.
in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;
in float in_material;
uniform mat4 view_proj;
uniform mat4 model;
uniform float clip_level;
out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;
flat out int v_material;
out gl_PerVertex { vec4 gl_Position; float gl_ClipDistance[1]; };

void main() {
    v_position = in_position;
    v_normal = in_normal;
    v_uv = in_uv;
    v_material = int(in_material + 0.5);
    gl_Position = view_proj * model * vec4(in_position, 1.0);
    gl_ClipDistance[0] = in_position.y - clip_level;
}
