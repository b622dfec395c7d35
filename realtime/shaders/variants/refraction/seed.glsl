// The report's refraction lookup: the du/dv offset scaled by a power of the water depth (m).
// Arguments: screen uv, wave gradient, depth difference (m, along the camera axis), length of
// the view ray below the surface (m), surface point, normal, unit direction to the eye.
uniform float refraction_strength;
uniform float refraction_depth_power;

vec2 refraction_uv(vec2 screen_uv, vec2 gradient, float depth_m, float path_m, vec3 p, vec3 n,
                   vec3 view) {
    float scale = pow(max(depth_m, 0.0), refraction_depth_power);
    return screen_uv - refraction_strength * scale * gradient;
}
