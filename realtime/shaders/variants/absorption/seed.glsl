// The report's murk: d = (depth difference / murk_depth)^murk_power from the two depth
// buffers (linearised to metres along the view axis), refraction (1 - d) + water colour d.
uniform float murk_power;
uniform float murk_depth;
uniform vec3 water_colour;

vec3 water_transmittance(float depth_difference_m, float path_length_m) {
    float d = pow(clamp(depth_difference_m / murk_depth, 0.0, 1.0), murk_power);
    return vec3(1.0 - d);
}

vec3 apply_murk(vec3 refraction, vec3 transmittance) {
    return refraction * transmittance + water_colour * (1.0 - transmittance);
}
