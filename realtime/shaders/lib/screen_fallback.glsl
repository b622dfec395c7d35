// What tells a screen-space hit worth trusting, and which texel of the camera's view of the
// solids can stand in where a march finds none; shared by the reflection and refraction
// variants that fall back per pixel (`raymarch_fallback`).
//
// A depth buffer is one layer of the scene, sampled on a grid: what it says between two
// texels holds only where the surface continues between them. Across a silhouette (a nearer
// object's edge in front of a farther surface) the interpolated depth is a ramp that no
// surface has, and a ray that passes behind the edge "meets" that ramp: a hit whose 2x2
// texels span much more depth than one continuous surface does over a texel is such a false
// crossing. A plane seen at angle a to the line of sight changes its depth by about
// (texel angle) / tan(a) of itself per texel: under 1/20 of itself above 3 degrees at 128
// pixels (texel angle about 0.007 rad), less at larger sizes, while the silhouettes of the
// scenes' objects are jumps of tens of per cent.
#include "lib/final_inputs.glsl"
uniform vec2 pool_half;   // half extent of the pool's opening along x and z (m)

const float DISCONTINUITY_FULL = 0.03;   // relative depth spread of a hit's 2x2 texels ...
const float DISCONTINUITY_NONE = 0.10;   // ... from trusted to not trusted at all

// (max - min) / min of the eye depths of the 2x2 texels around uv; sky (1) counts as far.
float depth_spread(sampler2D depth_buffer, vec2 uv) {
    ivec2 size = textureSize(depth_buffer, 0);
    ivec2 i = ivec2(floor(uv * vec2(size) - 0.5));
    float lo = 1e30, hi = 0.0;
    for (int k = 0; k < 4; ++k) {
        ivec2 texel = clamp(i + ivec2(k & 1, k >> 1), ivec2(0), size - 1);
        float d = texelFetch(depth_buffer, texel, 0).r;
        float w = d >= 1.0 ? 1e30 : eye_depth(d);
        lo = min(lo, w);
        hi = max(hi, w);
    }
    return (hi - lo) / max(lo, near_plane);
}

// 1 where a hit sits on one continuous stored surface, 0 across a silhouette.
float continuity_weight(sampler2D depth_buffer, vec2 uv) {
    return 1.0 - smoothstep(DISCONTINUITY_FULL, DISCONTINUITY_NONE,
                            depth_spread(depth_buffer, uv));
}

// 1 away from the screen's border, falling to 0 over the last `margin` of it: a hit there has
// neighbours whose rays leave the screen and fall back, and the fade hides the seam.
float screen_edge_weight(vec2 uv, float margin) {
    vec2 edge = min(uv, 1.0 - uv);
    return smoothstep(0.0, margin, min(edge.x, edge.y));
}

// Whether the camera sees water at uv: then the solid the refraction texture holds there lies
// under the water surface, seen through it (the water depth pass marks every such pixel).
bool seen_through_water(vec2 uv) {
    ivec2 size = textureSize(water_position, 0);
    ivec2 texel = clamp(ivec2(floor(uv * vec2(size))), ivec2(0), size - 1);
    return texelFetch(water_position, texel, 0).w >= 0.5;
}

// Where a ray from a point p inside the pool's opening crosses the plane of one of the pool's
// four walls (|x| = pool_half.x or |z| = pool_half.y): the distance along d, and which
// plane (axis 0: x, 1: z, and its coordinate).
struct WallCrossing {
    float s;
    int axis;
    float plane;
};

WallCrossing pool_wall_crossing(vec3 p, vec3 d) {
    WallCrossing result = WallCrossing(1e30, 0, 0.0);
    for (int a = 0; a < 2; ++a) {
        float x = a == 0 ? p.x : p.z, dx = a == 0 ? d.x : d.z;
        float h = pool_half[a];
        float plane = dx > 0.0 ? h : -h;
        float s = abs(dx) > 1e-9 ? (plane - x) / dx : 1e30;
        if (s < result.s) result = WallCrossing(max(s, 0.0), a, plane);
    }
    return result;
}

// The texel into which vp projects the world point x, if its stored surface lies on the wall
// plane of `wall` (the stored point, unprojected from its depth through the inverse of vp,
// within WALL_PLANE_M of the plane plus the depth buffer's resolution there): then the buffer
// holds the wall's face at x. Its texture coordinates, or a negative vector where the texel
// holds something else (x is above the wall's top, or hidden from the buffer's camera).
const float WALL_PLANE_M = 0.01;

vec2 wall_face_uv(sampler2D depth_buffer, mat4 vp, vec3 x, WallCrossing wall) {
    vec4 c = vp * vec4(x, 1.0);
    if (c.w <= near_plane) return vec2(-1.0);
    vec2 uv = c.xy / c.w * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThanEqual(uv, vec2(1.0)))) return vec2(-1.0);
    ivec2 size = textureSize(depth_buffer, 0);
    ivec2 texel = ivec2(floor(uv * vec2(size)));
    float d = texelFetch(depth_buffer, texel, 0).r;
    if (d >= 1.0) return vec2(-1.0);
    vec2 centre = (vec2(texel) + 0.5) / vec2(size);
    vec4 h = inverse(vp) * vec4(centre * 2.0 - 1.0, d * 2.0 - 1.0, 1.0);
    vec3 stored = h.xyz / h.w;
    float off_plane = abs((wall.axis == 0 ? stored.x : stored.z) - wall.plane);
    float w = eye_depth(d);
    // one step of a 24-bit depth buffer at eye depth w, in metres
    float resolution = w * w * (far_plane - near_plane) / (near_plane * far_plane * 16777216.0);
    return off_plane <= WALL_PLANE_M + 4.0 * resolution ? centre : vec2(-1.0);
}
