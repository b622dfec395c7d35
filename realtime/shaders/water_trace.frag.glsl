#version 450 core
// Water depth, grid path: per pixel, the camera ray through the pixel's centre traced against
// the displaced grid (lib/water_trace.glsl) instead of rasterising the grid with a depth test
// against the solids. The first water point on the ray is visible when its depth-buffer value
// is less than the solids' (the test the rasteriser makes against their copied depth). Writes
// that point (alpha 1 where water) and the depth buffer of the scene with the water: the
// water's depth where it is visible, the solids' elsewhere (written back as the copy of
// depth_copy.frag.glsl writes it).
#include "lib/water_trace.glsl"
uniform sampler2D refraction_depth;  // the solids' depth from the camera, 1 where sky
uniform mat4 view_proj;
uniform vec3 eye;
// The far-plane point of a pixel at NDC (x, y) minus the eye: ray_far + x ray_far_x + y
// ray_far_y (affine in x and y; from the inverse projection in double precision, since the
// inverse of a float projection with a 1 cm near plane loses the ray's direction).
uniform vec3 ray_far;
uniform vec3 ray_far_x;
uniform vec3 ray_far_y;
uniform vec2 viewport;
layout(location = 0) out vec4 out_position;  // m, 1 where water

void main() {
    float solid = texelFetch(refraction_depth, ivec2(gl_FragCoord.xy), 0).r;
    vec2 ndc = gl_FragCoord.xy / viewport * 2.0 - 1.0;
    vec3 dir = ray_far + ndc.x * ray_far_x + ndc.y * ray_far_y;  // t in [0, 1]: eye to far
    WaterHit w = trace_water_grid(eye, dir, 0.0, 1.0);
    out_position = vec4(0.0);
    gl_FragDepth = solid;
    if (w.hit) {
        vec3 p = eye + w.t * dir;
        vec4 c = view_proj * vec4(p, 1.0);
        float depth = c.z / c.w * 0.5 + 0.5;
        if (depth < solid) {
            out_position = vec4(p, 1.0);
            gl_FragDepth = depth;
        }
    }
}
