// A ray marched in screen space against a depth buffer: where does the ray origin + t dir
// (world space, t in metres) first pass behind the surface the buffer stores?
//
// The buffer is a camera's view of some geometry through the view-projection `vp` (the
// camera's own for the solids without water; the camera's times the mirror about the water
// plane for the reflection pass's mirrored scene). A world point q lands at the screen position
// s = c.xy / c.w of its clip coordinates c = vp q, and c.w is its distance along the camera
// axis, the same quantity `eye_depth` recovers from a stored depth value. So the ray is behind
// the stored surface at s once its own c.w exceeds eye_depth(stored depth at s).
//
// Under a perspective projection the screen position s and the inverse depth k = 1 / c.w of
// the ray's points are both affine in one parameter f (the ray's points are a line in
// (s, k) space), so the march steps uniformly in screen pixels and interpolates k, as in
// McGuire and Mara's screen-space ray tracing (2014). Any quantity affine along the ray, such
// as t, is recovered perspective-correctly as t = f t_end k_end / k(f).
//
// The ray is cut where it would cross the near or far plane and where it leaves the screen;
// the on-screen part is sampled every MARCH_STRIDE_PX pixels (at most MARCH_STEPS samples,
// at least MARCH_MIN_STEPS, which matters for a ray seen end-on) with nearest-texel depths.
// The first sample behind the stored surface and the one before it bracket the crossing,
// which MARCH_REFINE bisection steps then locate on the bilinearly interpolated depth buffer.
// The [0, 1] values of a perspective depth buffer are affine in screen position over a plane,
// so their bilinear interpolation is exact on planar surfaces and the crossing lies on the
// surface, not on the texel grid.
//
// A crossing is a hit only if, at the first sample behind, the ray lies behind the stored
// surface by no more than MARCH_THICKNESS of its depth plus the depth it moved over the last
// step (the stride must be small enough that a continuous surface's depth changes less than
// that between two samples). A ray that passes behind the silhouette of a nearer object is
// then far behind that object's front face and marches on: the buffer cannot say how thick
// the object is, and it is taken to be thin.
//
// Without a hit, uv and t are those of the last sample in front of the stored surface before
// the ray first passed behind it (the nearest visible surface beside the one it went under),
// or of the last on-screen sample where it never did.
//
// What it ignores: the buffer holds one layer, the nearest surface to its camera, so what it
// does not see (hidden or off-screen surfaces) cannot be hit, and a ray passing less than the
// thickness behind a nearer object's front takes that object as its hit. A stored value of 1
// (nothing but sky drawn) is never hit. Objects narrower than one stride can be stepped over.
#include "lib/final_inputs.glsl"

const float MARCH_STRIDE_PX = 2.0;
const int MARCH_STEPS = 48;
const int MARCH_MIN_STEPS = 12;
const int MARCH_REFINE = 8;
const float MARCH_THICKNESS = 0.05;  // of the depth: how far behind a surface still hits it

struct ScreenHit {
    bool hit;    // the ray passed behind the stored surface before leaving the screen
    vec2 uv;     // [0, 1] texture coordinates of the crossing (without a hit: see below)
    float t;     // distance along the ray to that point (m)
    // Without a hit, why: the ray passed behind a nearer stored surface (what it meets there
    // is hidden from the buffer's camera), or it never did and was cut by the screen's border
    // (what it meets lies outside the buffer); neither: it reached the far plane (or, turned
    // towards the camera, twice the near plane) in front of everything stored.
    bool went_behind;
    bool left_screen;
};

// Stored eye-axis depth at a screen position from the nearest texel; sky is infinitely far.
float march_depth_nearest(sampler2D depth_buffer, vec2 s) {
    ivec2 size = textureSize(depth_buffer, 0);
    ivec2 texel = clamp(ivec2(floor((s * 0.5 + 0.5) * vec2(size))), ivec2(0), size - 1);
    float d = texelFetch(depth_buffer, texel, 0).r;
    return d >= 1.0 ? 1e30 : eye_depth(d);
}

// The same from the bilinear interpolation of the four texels around s (texel centres hold
// their pixel centre's value); the nearest texel where any of the four is sky.
float march_depth_bilinear(sampler2D depth_buffer, vec2 s) {
    ivec2 size = textureSize(depth_buffer, 0);
    vec2 x = (s * 0.5 + 0.5) * vec2(size) - 0.5;
    ivec2 i = ivec2(floor(x));
    vec2 w = x - vec2(i);
    ivec2 hi = size - 1;
    float d00 = texelFetch(depth_buffer, clamp(i, ivec2(0), hi), 0).r;
    float d10 = texelFetch(depth_buffer, clamp(i + ivec2(1, 0), ivec2(0), hi), 0).r;
    float d01 = texelFetch(depth_buffer, clamp(i + ivec2(0, 1), ivec2(0), hi), 0).r;
    float d11 = texelFetch(depth_buffer, clamp(i + ivec2(1, 1), ivec2(0), hi), 0).r;
    if (max(max(d00, d10), max(d01, d11)) >= 1.0) return march_depth_nearest(depth_buffer, s);
    return eye_depth(mix(mix(d00, d10, w.x), mix(d01, d11, w.x), w.y));
}

ScreenHit screen_march(vec3 origin, vec3 dir, mat4 vp, sampler2D depth_buffer) {
    vec4 c0 = vp * vec4(origin, 1.0);
    vec4 cd = vp * vec4(dir, 0.0);  // clip coordinates change by cd per metre along the ray
    // The longest useful length: the far plane's distance, cut where w reaches far (or falls
    // to twice the near plane, for a ray turned towards the camera).
    float t_end = far_plane;
    if (cd.w > 1e-6) t_end = min(t_end, (far_plane - c0.w) / cd.w);
    if (cd.w < -1e-6) t_end = min(t_end, (c0.w - 2.0 * near_plane) / -cd.w);
    t_end = max(t_end, 0.0);
    vec4 c1 = c0 + cd * t_end;
    float k0 = 1.0 / c0.w;
    float k1 = 1.0 / max(c1.w, near_plane);
    vec2 s0 = c0.xy * k0;
    vec2 ds = c1.xy * k1 - s0;
    // Cut the segment where it leaves the screen square [-1, 1]^2.
    float f_end = 1.0;
    for (int a = 0; a < 2; ++a) {
        if (ds[a] > 1e-9) f_end = min(f_end, (1.0 - s0[a]) / ds[a]);
        if (ds[a] < -1e-9) f_end = min(f_end, (-1.0 - s0[a]) / ds[a]);
    }
    f_end = clamp(f_end, 0.0, 1.0);
    float pixels = length(ds * f_end * 0.5 * viewport);
    int steps = clamp(int(ceil(pixels / MARCH_STRIDE_PX)), MARCH_MIN_STEPS, MARCH_STEPS);
    ScreenHit result;
    result.hit = false;
    float f_front = 0.0;     // the last sample in front of the stored surface
    float f_behind = 0.0;
    float f_last = f_end;    // without a hit: the last sample before it first went behind
    float w_prev = c0.w;
    bool behind = false;
    bool went_behind = false;
    for (int i = 1; i <= steps; ++i) {
        float f = f_end * float(i) / float(steps);
        float w = 1.0 / (k0 + (k1 - k0) * f);
        float gap = w - march_depth_nearest(depth_buffer, s0 + ds * f);
        // A hit only where the ray has just reached the stored surface: passing behind the
        // silhouette of a nearer object leaves it far behind that object's front.
        if (gap >= 0.0 && !behind && gap <= MARCH_THICKNESS * w + abs(w - w_prev)) {
            result.hit = true;
            f_behind = f;
            break;
        }
        if (gap >= 0.0 && !went_behind) {
            went_behind = true;
            f_last = f_front;
        }
        behind = gap >= 0.0;
        if (!behind) f_front = f;
        w_prev = w;
    }
    if (result.hit) {
        // The coarse test reads the nearest texel, the bisection the interpolated surface, which
        // can lie up to half a texel's depth change off it: widen the bracket by a step (or a
        // pixel) on the side where the two disagree, so that it holds the crossing.
        float widen = f_end * max(1.0 / float(steps), 1.0 / max(pixels, 1.0));
        float w_hi = 1.0 / (k0 + (k1 - k0) * f_behind);
        if (w_hi < march_depth_bilinear(depth_buffer, s0 + ds * f_behind)) {
            f_behind = min(f_behind + widen, f_end);
        }
        float w_lo = 1.0 / (k0 + (k1 - k0) * f_front);
        if (w_lo >= march_depth_bilinear(depth_buffer, s0 + ds * f_front)) {
            f_front = max(f_front - widen, 0.0);
        }
        for (int j = 0; j < MARCH_REFINE; ++j) {
            float f = 0.5 * (f_front + f_behind);
            float w = 1.0 / (k0 + (k1 - k0) * f);
            if (w >= march_depth_bilinear(depth_buffer, s0 + ds * f)) f_behind = f;
            else f_front = f;
        }
    }
    result.went_behind = !result.hit && went_behind;
    result.left_screen = !result.hit && !went_behind && f_end < 1.0;
    float f = result.hit ? 0.5 * (f_front + f_behind) : f_last;
    result.uv = (s0 + ds * f) * 0.5 + 0.5;
    result.t = f * t_end * k1 / (k0 + (k1 - k0) * f);
    return result;
}
