// Screen-space ray-marched reflection that falls back, per pixel, to what else can know the
// radiance along the mirror ray: the water itself where the ray meets the water again, the
// planar reflection texture where the march cannot see its target, the sky where nothing is
// in the ray's way.
//
// Physics: at the displaced surface point p with normal n the view ray reflects into
// r = reflect(-view, n). Three things can lie along r:
// - a solid above the water: the screen-space march against the mirrored scene's depth finds
//   it (lib/screen_march.glsl, as reflection `raymarch`), and its radiance is the mirrored
//   scene's at the hit;
// - the water again: on ripples seen at a grazing angle the mirror ray of a facet tilted away
//   from the eye points below the horizon or skims into the next crest (lib/water_reentry.glsl
//   finds where, from the wave model). It then carries the radiance the water sends back up
//   that ray at the point q it meets (lib/water_met_again.glsl), far darker than the sky on
//   dark or murky water;
// - nothing: the sky.
// Whichever of a solid and the water comes first along r is the one seen.
//
// The pool's walls rise above the water to the rim, and a ray from the water that crosses a
// wall's plane below the rim meets the wall's face there. That face is a pixel or two high in
// the mirrored view, which the march, sampling every few pixels, steps over: it goes on to
// "meet" the back of the deck's top, which no ray from below the deck can reach. So the
// crossing is looked up directly: where the camera sees the wall's face at the crossing's
// mirror image (the stored point there lies on the wall's plane), that texel is the hit.
//
// Where the march cannot tell, the planar reflection (the seed's du/dv-shifted lookup: what
// the still-water mirror ray of this point sees, exact on still water and off by the tilt of
// the facet only) is the best estimate the pipeline holds:
// - the ray leaves the screen: its target lies outside the mirrored view;
// - it passes behind a nearer mirrored surface without meeting it: its target is hidden from
//   the mirrored camera (or is the sky beyond a silhouette, which the planar lookup also
//   shows there when the still mirror ray passes the same silhouette);
// - its hit lies on a depth discontinuity (lib/screen_fallback.glsl): the crossing was found
//   on the interpolated ramp across a silhouette, not on a surface;
// - it turns back towards the camera: the surfaces it meets face away from the camera and are
//   not in the buffer (their fronts are), and the march ends at the near plane;
// - its hit is within a pixel or two of the pixel itself: the facet's tilt moves the target
//   by less than the march resolves, and the planar lookup holds the same surface at this
//   pixel's own sample, without a bisection across the texels of a thin face.
// Only a ray that reaches the far plane on screen in front of every stored surface is known
// to meet nothing: it gets the sky. The planar texture holds the sky where its mirrored
// scene is empty, so it falls back to the sky by itself.
//
// No seam: each of these doubts about a hit is a weight that falls from 1 to 0 over a short
// margin (the last EDGE_MARGIN of the screen, where the neighbours' rays leave it; a depth
// spread between the continuity bounds; between FACING_FULL and FACING_NONE of eye depth per
// metre; between NEAR_PX_FULL and NEAR_PX_NONE pixels), and the hit's radiance is mixed into
// the planar one by their product. Meeting the water again or not is a sharp edge on the
// surface (a ray clears the crest or meets it), and is kept sharp.
//
// Still ignored: the mirrored scene holds only what lies above the still water level and what
// its camera sees; the solids' radiance is the one they send towards the mirrored camera;
// the sun's glint; the walls' faces beyond the pool's opening, other than its four walls; a
// ray meeting the water is followed one bounce only.
#include "lib/final_inputs.glsl"
#include "lib/screen_march.glsl"
#include "lib/water_reentry.glsl"
#include "lib/water_met_again.glsl"
#include "lib/screen_fallback.glsl"
uniform float reflection_strength;

const float EDGE_MARGIN = 0.04;    // of the screen's width and height
const float FACING_FULL = -0.05;   // eye depth gained per metre along the ray (mirrored view)
const float FACING_NONE = -0.3;
const float NEAR_PX_NONE = 1.0;    // pixels from the pixel itself to the hit
const float NEAR_PX_FULL = 3.0;

vec3 reflected_radiance(vec2 screen_uv, vec2 gradient, vec3 p, vec3 n, vec3 view) {
    vec3 r = reflect(-view, n);
    vec3 planar = texture(reflection_colour, screen_uv + reflection_strength * gradient).rgb;
    float toward = (reflection_view_proj * vec4(r, 0.0)).w;  // eye depth gained per metre
    // The water again.
    WaterReentry water = water_reentry(p, r);
    bool meets_water = meets_water_in_pool(water);
    float water_s = meets_water ? water.s : 1e30;
    // A solid: the march, and the wall's face where the ray crosses a wall's plane.
    ScreenHit march = screen_march(p, r, reflection_view_proj, reflection_depth);
    WallCrossing wall = pool_wall_crossing(p, r);
    if (wall.s < water_s && !(march.hit && march.t < wall.s)) {
        vec2 wall_uv = wall_face_uv(reflection_depth, reflection_view_proj, p + wall.s * r,
                                    wall);
        if (wall_uv.x >= 0.0) return texture(reflection_colour, wall_uv).rgb;
    }
    if (march.hit && march.t < water_s) {
        float reach_px = length((march.uv - screen_uv) * viewport);
        float trust = screen_edge_weight(march.uv, EDGE_MARGIN)
                      * continuity_weight(reflection_depth, march.uv)
                      * smoothstep(FACING_NONE, FACING_FULL, toward)
                      * smoothstep(NEAR_PX_NONE, NEAR_PX_FULL, reach_px);
        return mix(planar, texture(reflection_colour, march.uv).rgb, trust);
    }
    if (meets_water) return water_met_again(water.q, r, screen_uv);
    if (march.left_screen || march.went_behind || toward < 0.0) return planar;
    return sky_radiance;
}
