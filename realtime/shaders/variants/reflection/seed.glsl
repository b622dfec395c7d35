// The report's planar reflection lookup, shifted by a du/dv offset from the wave gradient.
uniform float reflection_strength;

vec2 reflection_uv(vec2 screen_uv, vec2 gradient) {
    return screen_uv + reflection_strength * gradient;
}
