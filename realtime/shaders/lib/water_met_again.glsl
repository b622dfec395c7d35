// The radiance that the water sends back up a mirror ray that meets it again (lib/
// water_reentry.glsl finds where): shared by the reflection variants that follow such a ray
// (`raymarch_fallback`, `planar_reentry`).
//
// At the point q the ray r meets, the facet faces back along the ray, so its own mirror ray
// climbs steeply, to the sky: it sends back R_q of the sky (exact Fresnel at q) plus
// (1 - R_q) / eta^2 of the light coming up from below q (1 / eta^2 because radiance leaving
// the water spreads into the wider solid angle of the air). The light from below is the
// pipeline's own model of it: the solids seen behind q, attenuated by the chosen absorption
// variant as it attenuates them under any water pixel. On dark or murky water this is far
// darker than the sky that a planar or screen-space lookup gives these rays.
#include "lib/final_inputs.glsl"
#include "lib/refracted_ray.glsl"
#include "lib/screen_fallback.glsl"
#include "lib/water_reentry.glsl"

// Whether the mirror ray meets water: the waves are water only inside the pool's opening.
bool meets_water_in_pool(WaterReentry water) {
    return water.hit && all(lessThanEqual(abs(water.q.xz), pool_half));
}

// The absorption variant's model of the light from below (defined further down the pass).
vec3 water_transmittance(vec2 raw_depth, float depth_difference_m, float path_length_m,
                         vec3 p, vec3 n, vec3 view);
vec3 apply_murk(vec3 refraction, vec3 transmittance);

// The radiance the water at q sends back along -r: exact Fresnel of the sky, and the light
// from below shaded as the final pass shades every water pixel: the solid behind q in the
// refraction texture, attenuated by the absorption variant in use. The depth buffers at q's
// texel give that variant its inputs; the path below q is the refracted continuation of r,
// followed down by the drop the camera's straight ray at q's texel makes to the solid behind
// (a locally flat bottom, as the `snell` refraction variant and lib/refracted_ray.glsl's
// fallback take it).
vec3 water_met_again(vec3 q, vec3 r, vec2 screen_uv) {
    vec3 n_q = wave_normal(q.xz);
    float r_q = fresnel_dielectric(dot(-r, n_q), water_ior);
    vec4 c = view_proj * vec4(q, 1.0);
    vec2 uv = clamp(c.xy / max(c.w, 1e-6) * 0.5 + 0.5, 0.0, 1.0);
    // Where the camera does not see q's water (a nearer solid hides it), the light from below
    // this pixel's own water stands in: the nearest water the camera does see.
    if (!seen_through_water(uv)) uv = screen_uv;
    ivec2 t = clamp(ivec2(uv * viewport), ivec2(0), ivec2(viewport) - 1);
    float d_behind = texelFetch(refraction_depth, t, 0).r;
    vec2 raw_depth = vec2(min(texelFetch(water_depth, t, 0).r, d_behind), d_behind);
    float depth_difference = max(eye_depth(raw_depth.y) - eye_depth(raw_depth.x), 0.0);
    vec3 to_q = normalize(q - eye);
    float drop = depth_difference / max(dot(to_q, eye_forward), 1e-4) * max(-to_q.y, 0.0);
    vec3 below_dir = refract_dir(r, n_q, water_ior);
    float path_below = drop / max(-below_dir.y, 1e-4);
    // An absorption variant that follows the refracted ray reads the path of this pixel's own
    // ray, kept once computed: it is handed the path below q meanwhile.
    bool kept_ready = refracted_hit_ready;
    RefractedHit kept = refracted_hit_value;
    refracted_hit_value = RefractedHit(uv, path_below, false);
    refracted_hit_ready = true;
    vec3 transmittance = water_transmittance(raw_depth, depth_difference, path_below, q, n_q,
                                             -r);
    refracted_hit_ready = kept_ready;
    refracted_hit_value = kept;
    vec3 below = apply_murk(texture(refraction_colour, uv).rgb, transmittance);
    return r_q * sky_radiance + (1.0 - r_q) / (water_ior * water_ior) * below;
}
