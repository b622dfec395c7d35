#version 450 core
// Grid path: displaces every grid vertex once per frame, one fragment per vertex of a
// (cells + 1)^2 viewport (fragments are shaded on every rasteriser thread, where transform
// feedback runs the vertex stage on one), into the vertex buffer the water's later draws and
// traces read. The same displacement as the tessellation path's evaluation shader.
#include "lib/waves.glsl"
#include <variant:geometry>
layout(std430, binding = 0) writeonly buffer DisplacedGrid { float displaced_xyz[]; };
layout(std430, binding = 1) readonly buffer FlatGrid { vec2 grid_xz[]; };
uniform int grid_row_vertices;  // cells + 1

void main() {
    ivec2 vertex = ivec2(gl_FragCoord.xy);  // (column, row)
    int index = vertex.y * grid_row_vertices + vertex.x;
    vec2 xz = grid_xz[index];
    displaced_xyz[3 * index] = xz.x;
    displaced_xyz[3 * index + 1] = water_level + water_displacement(xz);
    displaced_xyz[3 * index + 2] = xz.y;
}
