#version 450 core
// Caustic map, grid path: the same texels as caustic_map.frag.glsl, with the water point W
// found by tracing the texel's sun ray against the displaced grid (lib/water_trace.glsl)
// instead of rasterising the grid from the sun: W is the first point of the grid the ray
// meets, the point the rasteriser's depth test keeps. Writes the refracted light direction,
// the height of W and coverage (0 where the ray misses the water).
#include "lib/water_trace.glsl"
#include "lib/optics.glsl"
uniform vec3 sun_dir;
uniform float water_ior;
uniform vec3 still_origin;  // still-water point of texel (0, 0)'s centre (on its sun ray)
uniform vec3 still_step_x;  // and its change per texel along x and y of the map
uniform vec3 still_step_y;
layout(location = 0) out vec4 out_map;  // T.x, T.z, W.y, coverage

void main() {
    vec2 texel = floor(gl_FragCoord.xy);
    vec3 still = still_origin + texel.x * still_step_x + texel.y * still_step_y;
    // Along -sun_dir from the still point: t < 0 lies above it, towards the sun.
    WaterHit w = trace_water_grid(still, -sun_dir, -1e30, 1e30);
    if (!w.hit) {
        out_map = vec4(0.0);
        return;
    }
    vec3 p = still - w.t * sun_dir;
    vec3 n = wave_normal(p.xz);
    vec3 t = refract_dir(-sun_dir, n, water_ior);
    out_map = vec4(t.x, t.z, p.y, 1.0);
}
