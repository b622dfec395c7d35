#version 450 core
// Area-ratio caustics, step 1: one photon per vertex of a grid over the pool, one fragment
// per vertex of a (grid + 1)^2 viewport (fragments are shaded on every rasteriser thread),
// written into the photon buffer the splat step draws. The vertex W is the displaced water
// surface; sunlight refracts there by Snell's law, keeps the exact Fresnel transmission 1 - F
// and is absorbed by exp(-sigma_a l) along the refracted path of length l to its receiver R,
// the first solid the refracted ray meets. R is found by marching the ray through the photon
// depth map (solids under water, seen along the still water's refracted direction, which the
// refracted rays stay close to), then bisecting the step that passes behind the stored surface
// and interpolating the last step linearly (exact on a plane). The splat step draws the grid's
// quads at their receivers.
#include "lib/waves.glsl"
#include "lib/optics.glsl"
#include "lib/shadow_lookup.glsl"
#include "lib/photon_map.glsl"
#include <variant:geometry>
uniform vec3 sun_dir;  // towards the sun, unit
uniform float water_ior;
uniform vec3 water_absorption;  // sigma_a per channel (1/m)
uniform int photon_map_texels;
// Per photon, two vec4: R in the photon map (texture coordinates) and W on a plane
// perpendicular to the sun (m), where the photon started; (1 - F) exp(-sigma_a l) x sun
// visibility at W, per channel, and 1 if R was found.
layout(std430, binding = 0) writeonly buffer Photons { vec4 photons[]; };
layout(std430, binding = 1) readonly buffer PhotonGrid { vec2 grid_xz[]; };
uniform int grid_row_vertices;  // photon_grid + 1

// How far the photon is in front of (< 0) or behind (> 0) the first solid under water at its
// texel of the photon map.
float behind(vec3 c) {
    return c.z - textureLod(photon_depth, c.xy, 0.0).r;
}

// Ray parameter (m) at which c0 + s dc leaves the unit cube of the map.
float exit_distance(vec3 c0, vec3 dc) {
    vec3 far = mix(c0, 1.0 - c0, step(0.0, dc)) / max(abs(dc), vec3(1e-9));
    return min(min(far.x, far.y), far.z);
}

void main() {
    ivec2 vertex = ivec2(gl_FragCoord.xy);  // (column, row)
    int index = vertex.y * grid_row_vertices + vertex.x;
    vec2 in_xz = grid_xz[index];
    vec3 w = vec3(in_xz.x, water_level + water_displacement(in_xz), in_xz.y);
    vec3 n = wave_normal(in_xz);
    vec3 t = refract_dir(-sun_dir, n, water_ior);
    float cos_i = dot(sun_dir, n);
    float transmitted = cos_i > 0.0 ? 1.0 - fresnel_dielectric(cos_i, water_ior) : 0.0;
    vec3 side = normalize(abs(sun_dir.y) < 0.99 ? cross(sun_dir, vec3(0.0, 1.0, 0.0))
                                                : cross(sun_dir, vec3(1.0, 0.0, 0.0)));
    vec2 source = vec2(dot(w, side), dot(w, cross(sun_dir, side)));

    vec3 c0 = photon_coords(w);
    vec3 dc = photon_coords(w + t) - c0;  // per metre along t (the map is affine)
    float s_exit = exit_distance(c0, dc);
    // Steps of at most half a texel across the map, so that no receiver is stepped over.
    float across = length(dc.xy) * float(photon_map_texels) * s_exit;
    int steps = int(clamp(ceil(2.0 * across) + 2.0, 2.0, 64.0));
    float found = 0.0;
    float s_front = 0.0, s_back = 0.0;
    if (inside_photon_map(c0) && behind(c0) <= 0.0) {
        for (int k = 1; k <= steps; ++k) {
            float s = s_exit * float(k) / float(steps);
            if (behind(c0 + s * dc) > 0.0) {
                s_back = s;
                found = 1.0;
                break;
            }
            s_front = s;
        }
    }
    float s_hit = s_exit;
    if (found > 0.0) {
        for (int k = 0; k < 6; ++k) {
            float s = 0.5 * (s_front + s_back);
            if (behind(c0 + s * dc) > 0.0) s_back = s; else s_front = s;
        }
        float f0 = behind(c0 + s_front * dc), f1 = behind(c0 + s_back * dc);
        s_hit = mix(s_front, s_back, clamp(f0 / min(f0 - f1, -1e-12), 0.0, 1.0));
    }
    vec3 absorbed = beer_lambert(water_absorption, s_hit);
    float lit = shadow_filtered(w, 0);  // the sun reaches W (the shadow map holds no water)
    vec3 receiver = c0 + s_hit * dc;
    vec4 flux = vec4(transmitted * lit * absorbed * found, found);
    photons[2 * index] = vec4(receiver.xy, source);
    photons[2 * index + 1] = flux;
}
