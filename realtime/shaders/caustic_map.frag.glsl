#version 450 core
// Caustic map: the water seen from the sun; refracted light direction, the height of the water
// point W (its x and z follow from the texel's sun ray) and where water is.
#include "lib/waves.glsl"
#include "lib/optics.glsl"
uniform vec3 sun_dir;
uniform float water_ior;
in vec3 v_position;
layout(location = 0) out vec4 out_map;  // T.x, T.z, W.y, coverage

void main() {
    vec3 n = wave_normal(v_position.xz);
    vec3 t = refract_dir(-sun_dir, n, water_ior);
    out_map = vec4(t.x, t.z, v_position.y, 1.0);
}
