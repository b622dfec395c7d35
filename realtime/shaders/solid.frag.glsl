#version 450 core
// Phong-lit solids with shadows, and caustics on receivers under water.
#include "lib/waves.glsl"
#include "lib/optics.glsl"
#include "lib/patterns.glsl"
#include "lib/lighting.glsl"
#include "lib/shadow_lookup.glsl"
uniform vec2 pool_half;   // half extent of the pool along x and z (m)
#include <variant:shadows>
#include <variant:caustics>
#include <variant:trapping>
uniform vec3 eye;
// Only the surface nearest to the eye needs shading (the refraction pass tests against its
// depth pre-pass), so the depth test runs before the caustic gather, not after it.
layout(early_fragment_tests) in;
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;
flat in int v_material;
layout(location = 0) out vec4 out_colour;    // radiance, 1
layout(location = 1) out vec4 out_aux;       // E / E_sun, under-water mask, sun visibility, 1
layout(location = 2) out vec4 out_position;  // m
layout(location = 3) out vec4 out_normal;

float channel_mean(vec3 v) {
    return v.r == v.g && v.g == v.b ? v.r : (v.r + v.g + v.b) / 3.0;
}

void main() {
    vec3 p = v_position;
    vec3 n = normalize(v_normal);
    float visible = sun_visibility(p);
    bool under = p.y < water_level && abs(p.x) <= pool_half.x && abs(p.z) <= pool_half.y;
    // The direct sun's factor, per channel: the shadow map's visibility, and under water what
    // the caustics variant makes of the sun (`caustic_sun_factor`, which applies or replaces
    // the visibility).
    vec3 sun_factor = vec3(visible);
    if (under) sun_factor = caustic_sun_factor(p, n, visible);
    // the albedo averaged over the pixel's footprint, as the reference's pixel averages it
    vec3 albedo = albedo_over(v_material, v_uv, fwidth(v_uv));
    vec3 radiance = phong(v_material, albedo, p, n, eye, sun_factor);
    // under water, the light the surface sends back down (the trapping variant's; the seed's
    // is none)
    if (under) radiance += albedo / PI * underwater_indirect(v_material, p, n);
    out_colour = vec4(radiance, 1.0);
    // The shadow buffer is sun visibility as the reference defines it: a face turned away
    // from the sun sees none of it, whatever the shadow map says.
    float facing_visible = dot(n, sun_dir) > 0.0 ? visible : 0.0;
    // The caustic buffer is E / E_sun, the direct sun irradiance on the receiver relative to
    // the sun's, exactly as the diffuse term of `phong` applies it: sun_factor (the variant's
    // caustic factor times the shadow map's visibility) times max(n.s, 0). So it compares with
    // the light-traced irradiance, which the sphere and the pole shadow too, whatever the
    // caustics variant. Receivers above water get no caustic entry. Like the reference's, the
    // buffer is the mean of the three channels (exactly the factor where it is grey).
    float irradiance = under ? channel_mean(sun_factor) * max(dot(n, sun_dir), 0.0) : 0.0;
    out_aux = vec4(irradiance, under ? 1.0 : 0.0, facing_visible, 1.0);
    out_position = vec4(p, 1.0);
    out_normal = vec4(n, 1.0);
}
