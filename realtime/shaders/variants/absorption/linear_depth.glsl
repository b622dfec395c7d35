//! twin: murk_to_colour
// The report's murk on depths linearised to metres: d = (depth difference / murk_depth)^
// murk_power, the depth difference taken along the camera axis between the water and the solid
// behind it, and the murky refraction = refraction (1 - d) + water colour d. Unlike the raw
// depth-buffer values, metres mean the same water depth at every camera distance, so the murk
// follows how deep the water is wherever it is seen. Grey: no colour-dependent absorption, and
// the length of the view ray in the water is ignored.
// Arguments, as for every absorption variant: the two raw [0, 1] depth-buffer values (x: water,
// y: solid behind), the depth difference (m, along the camera axis), the length of the straight
// view ray below the surface (m), the surface point, its normal and the unit direction to the
// eye.
uniform float murk_power;
uniform float murk_depth;
uniform vec3 water_colour;

vec3 water_transmittance(vec2 raw_depth, float depth_difference_m, float path_length_m,
                        vec3 p, vec3 n, vec3 view) {
    float d = pow(clamp(depth_difference_m / murk_depth, 0.0, 1.0), murk_power);
    return vec3(1.0 - d);
}

vec3 apply_murk(vec3 refraction, vec3 transmittance) {
    return refraction * transmittance + water_colour * (1.0 - transmittance);
}
