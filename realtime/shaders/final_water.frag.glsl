#version 450 core
// Final pass, step 3, on the pixels the water mask leaves to it (water_cull.frag.glsl): the
// water surface point the water depth pass stored is shaded with the reflected radiance
// (`reflected_radiance`), the refraction texture at the refraction variant's lookup
// (`refraction_uv`), the Fresnel weight and the transmittance (seed: du/dv-perturbed textures
// and the murk from the two depth buffers). The solids' pixels are final_solids.frag.glsl's.
#include "lib/waves.glsl"
#include "lib/optics.glsl"
uniform float water_ior;
#include "lib/final_inputs.glsl"
#include <variant:reflection>
#include <variant:refraction>
#include <variant:fresnel>
#include <variant:absorption>
#include <variant:composite>
#include "lib/final_outputs.glsl"

void main() {
    ivec2 t = ivec2(gl_FragCoord.xy);
    vec4 water = texelFetch(water_position, t, 0);
    vec3 p = water.xyz;
    vec2 g = wave_gradient(p.xz);
    vec3 n = normalize(vec3(-g.x, 1.0, -g.y));
    vec2 screen_uv = gl_FragCoord.xy / viewport;
    // The water depth buffer starts from a copy of the solids' depth, which can come back one
    // 24-bit step farther than stored. The nearer of it and the stored depth is the report's
    // second depth buffer: the water's depth, or the solid's where the water lies within that
    // step behind the solid.
    // raw_depth holds both buffers' non-linear [0, 1] values (x: the water, y: the solid
    // behind it), as the report's shaders read them; the variants that work in metres use the
    // linearised difference along the camera axis and the straight ray's length below the
    // surface.
    float d_behind = texelFetch(refraction_depth, t, 0).r;
    vec2 raw_depth = vec2(min(texelFetch(water_depth, t, 0).r, d_behind), d_behind);
    float z_water = eye_depth(raw_depth.x);
    float z_behind = eye_depth(raw_depth.y);
    float depth_difference = max(z_behind - z_water, 0.0);
    vec3 view = normalize(eye - p);
    float path_length = depth_difference / max(dot(-view, eye_forward), 1e-4);
    vec3 reflection = reflected_radiance(screen_uv, g, p, n, view);
    vec2 uv = refraction_uv(screen_uv, g, raw_depth, depth_difference, path_length, p, n, view);
    vec3 refraction = texture(refraction_colour, uv).rgb;
    float r = reflectance(view, n, water_ior);
    vec3 transmittance = water_transmittance(raw_depth, depth_difference, path_length, p, n,
                                               view);
    vec3 colour = compose_water(reflection, apply_murk(refraction, transmittance), r);
    out_final = vec4(colour, 1.0);
    out_reflection = vec4(reflection, r);
    out_refraction = vec4(refraction, 0.0);
    out_absorption = vec4(transmittance, 0.0);
    out_position = vec4(p, 1.0);
    out_normal = vec4(n, 1.0);
}
