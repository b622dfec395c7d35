//! twin: murk_to_colour
// The report's murk, read literally: the two depth buffers are compared as they are stored,
// since "a simple subtraction is not possible" on non-linear values; each is raised to a power,
// then they are subtracted and scaled:
//
//     d = clamp(murk_z_scale * (z_behind^murk_z_power - z_water^murk_z_power), 0, 1),
//
// z_water and z_behind the [0, 1] depth-buffer values of the water surface and of the solid
// behind it; murky refraction = refraction (1 - d) + water colour d, so the transmittance the
// shading implies is 1 - d. A perspective buffer stores 1 - z = n (1/e - 1/f) / (1 - n/f) for
// an eye distance e (near n, far f), so z^q is about exp(-q n (1/e - 1/f)) and the difference
// for a water depth De along the view is about q n De / e^2 times that exponential: the same
// water gives a murk that depends on the camera distance, largest near e = q n / 2 and fading
// as 1/e^2 beyond. Far from the camera the two values barely differ and the water looks
// uniformly clear: the failure the report describes. Grey (no colour-dependent absorption);
// the view ray's length in the water, bent or straight, is ignored.
uniform float murk_z_power;
uniform float murk_z_scale;
uniform vec3 water_colour;

vec3 water_transmittance(vec2 raw_depth, float depth_difference_m, float path_length_m,
                        vec3 p, vec3 n, vec3 view) {
    vec2 z = pow(clamp(raw_depth, 0.0, 1.0), vec2(murk_z_power));
    float d = clamp(murk_z_scale * (z.y - z.x), 0.0, 1.0);
    return vec3(1.0 - d);
}

vec3 apply_murk(vec3 refraction, vec3 transmittance) {
    return refraction * transmittance + water_colour * (1.0 - transmittance);
}
