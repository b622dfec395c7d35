#version 450 core
// Grid path: displaces every grid vertex once per frame (transform feedback), so the water's
// later draws reuse the positions.
#include "lib/waves.glsl"
#include <variant:geometry>
in vec2 in_xz;
out vec3 out_position;

void main() {
    out_position = vec3(in_xz.x, water_level + water_displacement(in_xz), in_xz.y);
}
