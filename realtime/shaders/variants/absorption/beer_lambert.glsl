//! twin: murk_multiply
// Beer-Lambert transmittance exp(-sigma_a l) along the (unrefracted) view ray below the
// surface, from the linearised depth buffers; no in-scattered water colour.
uniform vec3 water_absorption;

vec3 water_transmittance(vec2 raw_depth, float depth_difference_m, float path_length_m,
                        vec3 p, vec3 n, vec3 view) {
    return beer_lambert(water_absorption, path_length_m);
}

vec3 apply_murk(vec3 refraction, vec3 transmittance) {
    return refraction * transmittance;
}
