// The planar reflection texture (the seed's du/dv-shifted lookup), except where the mirror
// ray meets the water again: there, the radiance the water sends back up that ray.
//
// Physics: on ripples seen at a grazing angle the mirror ray r = reflect(-view, n) of a facet
// tilted away from the eye points below the horizon, or skims into the next crest. The
// still-water mirror that the planar texture holds never does: it shows such a ray the sky,
// or the far shore, where the ray really meets the water a few wavelengths away
// (lib/water_reentry.glsl finds where, from the wave model). The water there sends back R_q
// of the sky and (1 - R_q) / eta^2 of the light from below (lib/water_met_again.glsl): on
// dark or murky water far darker than the sky.
//
// This is `raymarch_fallback` without its screen-space march of the mirrored scene: every
// ray that clears the water takes the planar lookup, which is exact on still water and off by
// the facet's tilt only. It pays the re-entry test (the waves evaluated along the ray) and not
// the march, for the scenes whose reflections differ from the planar ones mostly where the
// rays meet the water.
//
// Still ignored: a solid standing in the water nearer along the ray than where it meets the
// water (the planar texture cannot say how far its solids are); the sun's glint; a ray
// meeting the water is followed one bounce only.
#include "lib/final_inputs.glsl"
#include "lib/water_reentry.glsl"
#include "lib/water_met_again.glsl"
uniform float reflection_strength;

vec3 reflected_radiance(vec2 screen_uv, vec2 gradient, vec3 p, vec3 n, vec3 view) {
    vec3 r = reflect(-view, n);
    WaterReentry water = water_reentry(p, r);
    if (meets_water_in_pool(water)) return water_met_again(water.q, r, screen_uv);
    return texture(reflection_colour, screen_uv + reflection_strength * gradient).rgb;
}
