#version 450 core
// Caustic map: the water seen from the sun; refracted light direction, the height of the water
// point W (its x and z follow from the texel's sun ray) and where water is. W is the surface
// point the sun sees first through this texel, found by rasterising the displaced water.
#include "lib/waves.glsl"
#include "lib/optics.glsl"
uniform vec3 sun_dir;
uniform float water_ior;
uniform sampler2D sun_water_points;  // W (m), alpha 1 where the sun sees water
layout(location = 0) out vec4 out_map;  // T.x, T.z, W.y, coverage

void main() {
    vec4 w = texelFetch(sun_water_points, ivec2(gl_FragCoord.xy), 0);
    if (w.w < 0.5) {
        out_map = vec4(0.0);
        return;
    }
    vec3 n = wave_normal(w.xz);
    vec3 t = refract_dir(-sun_dir, n, water_ior);
    out_map = vec4(t.x, t.z, w.y, 1.0);
}
