//! twin: murk_multiply
// Beer-Lambert transmittance along the refracted path: T = exp(-sigma_a l), l the length of
// the exact Snell ray in the water from the surface point p to the solid it meets, found by
// the screen-space march of lib/refracted_ray.glsl (the same hit as refraction `raymarch`,
// computed once per pixel whichever refraction variant is selected). On flat water of depth D
// over a flat floor, l = D / cos(theta_t): longer than the depth, shorter than the straight
// view ray's D / cos(theta_i).
//
// Still ignored: in-scattering (no water colour is added: murky refraction = refraction T);
// the path's second half, from the solid back to the light (the light reaching an under-water
// receiver is already attenuated, or not, by the caustics and lighting); surfaces the march
// cannot see (the length then falls back to the flat-bottom estimate, see
// lib/refracted_ray.glsl).
#include "lib/refracted_ray.glsl"
uniform vec3 water_absorption;

vec3 water_transmittance(vec2 raw_depth, float depth_difference_m, float path_length_m,
                        vec3 p, vec3 n, vec3 view) {
    return beer_lambert(water_absorption, refracted_hit(p, n, view, path_length_m).length_m);
}

vec3 apply_murk(vec3 refraction, vec3 transmittance) {
    return refraction * transmittance;
}
