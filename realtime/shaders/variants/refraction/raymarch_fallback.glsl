// Screen-space ray-marched refraction that falls back, per pixel, where the march cannot see
// what the refracted ray meets: to a texel of a solid that the camera sees through the water,
// as near to the ray as the refraction texture holds one.
//
// Physics: at the displaced surface point p with normal n the view ray bends by Snell's law
// (sin theta_t = sin theta_i / eta) into t and runs straight through the water to the first
// solid it meets; the radiance leaving that solid towards p is what the refraction pass
// stored at the solid's screen position. The march (lib/refracted_ray.glsl,
// lib/screen_march.glsl, the same as refraction `raymarch`) finds it where the camera sees it.
//
// Where it does not, the solid the ray meets is one the camera cannot see: the floor and the
// walls under the deck on the camera's side (the ray passes under the deck's edge in the
// depth buffer), the floor behind an object (it passes behind the object's silhouette), or
// anything off screen (it leaves the screen). No texel holds that solid's radiance. The
// `raymarch` variant's lookup is then the last point of the ray in front of the visible
// solids: every pixel of a column whose rays go under the same edge gets the same texel there
// (vertical streaks), and near an edge that texel can be the deck or the object, a surface
// the ray never comes near. A stand-in should be a solid under this same water, close to the
// ray, and should move with the waves as the refracted image does. In order of preference:
// 1. the seed's du/dv-shifted lookup (strength * gradient * (1 - z^power), the report's
//    reading): the solid behind this pixel, shifted with the waves;
// 2. the solid straight behind this pixel, unshifted;
// 3. the march's own last point in front of the visible solids;
// each only where the camera sees water at that texel (so the solid lies under the water
// surface, never on the deck or the rim). The first whose solid lies within STAND_IN_REACH
// of the refracted ray's length in the water from the ray is taken (the refracted image of a
// bottom is displaced from the straight one by a fraction of the depth), and where none does
// the one nearest the ray (over deep water seen at a grazing angle the solid straight behind
// is far away, or another surface, and the march's last point is nearer). Over the
// pool's hidden floor this shows the same tiled floor a few tens of centimetres from the point
// the ray meets, lit alike, instead of a streak.
//
// A hit is a texel whose 2x2 depths lie on one continuous surface (lib/screen_fallback.glsl):
// a crossing found on the ramp across a silhouette, where the ray passed behind a nearer
// object, is no hit either and falls back the same way.
//
// Still ignored: the radiance of the hidden solid itself (the stand-in's is that of a point
// nearby); the rest as for refraction `raymarch` (the solid's radiance towards the camera,
// not towards p; absorption and 1 / eta^2 are other effects'). No blend across the switch:
// the variant returns one lookup position, and a mix of two positions would look up a texel
// between them, which neither ray meets.
#include "lib/refracted_ray.glsl"
#include "lib/screen_fallback.glsl"
uniform float refraction_strength;
uniform float refraction_z_power;

const float STAND_IN_REACH = 0.5;  // of the refracted ray's length in the water

// Distance (m) from the solid stored at uv to the ray p + s t (s >= 0); infinite where the
// camera does not see that solid through the water.
float stand_in_distance(vec2 uv, vec3 p, vec3 t) {
    if (!seen_through_water(uv)) return 1e30;
    vec3 x = texture(refraction_position, uv).xyz - p;
    return length(x - max(dot(x, t), 0.0) * t);
}

vec2 refraction_uv(vec2 screen_uv, vec2 gradient, vec2 raw_depth, float depth_m, float path_m,
                   vec3 p, vec3 n, vec3 view) {
    RefractedHit hit = refracted_hit(p, n, view, path_m);
    if (hit.marched && continuity_weight(refraction_depth, hit.uv) >= 0.5) return hit.uv;
    vec3 t = refract_dir(-view, n, water_ior);
    float falloff = 1.0 - pow(clamp(raw_depth.x, 0.0, 1.0), refraction_z_power);
    vec2 candidates[3] = vec2[3](screen_uv - refraction_strength * falloff * gradient,
                                 screen_uv, hit.uv);
    vec2 best = screen_uv;
    float nearest = 1e30;
    for (int i = 0; i < 3; ++i) {
        float d = stand_in_distance(candidates[i], p, t);
        if (d <= STAND_IN_REACH * hit.length_m) return candidates[i];
        if (d < nearest) {
            nearest = d;
            best = candidates[i];
        }
    }
    return best;
}
