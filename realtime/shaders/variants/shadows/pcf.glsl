// Percentage-closer filtering with a receiver-plane depth bias: the fraction of the
// (2r + 1)^2 shadow-map texels around p (r = max(1, shadow_pcf)) that see the receiver.
//
// Receiver plane. A receiver tilted by theta from the sun changes its depth, seen from the
// sun, by tan(theta) texel sizes per texel. One constant bias cannot cover that over the
// footprint of a sloped receiver (a wall, a sphere towards its terminator): a lit surface
// shadows itself in part, soft acne (6/9, 7/9, 8/9 where it is fully lit). So each texel is
// compared with the depth the receiver's own plane has at that texel's centre: p's depth plus
// the plane's depth gradient times the offset. The constant bias stays (the same knob as the
// seed's) for the depth buffer's precision and for curved receivers. The gradient comes from
// the screen-space derivatives of p's shadow-map coordinates: two steps across the triangle,
// both in its plane, through an affine map, so it is exact on every flat triangle. Seen nearly
// edge-on from the sun the gradient is unbounded; it is clamped at tan(theta) = 20 (87 degrees
// from the sun, where a surface gets less than 5 % of the sun anyway).
//
// Concave corners. Where the receiver meets another surface (the floor meets a wall that
// faces the sun), the plane extrapolated past the corner runs inside the solid, behind the
// wall, and a footprint reaching over the corner would read the wall as an occluder: a
// shadowed line along every such corner. A surface that meets the receiver continues the
// depth map without a jump; an occluder hangs in front of it, and its silhouette is a jump.
// So when p's own texel sees p, a neighbour shadows it only where the stored depth differs
// from that of p's texel by more than the clamped slope allows over the distance between them
// (20 texel widths of depth per texel). An occluder that rises less than that over the
// receiver keeps a hard edge, as in the seed: its true penumbra, its height times the sun's
// angular diameter (0.0093 rad), is a small fraction of a texel.
//
// Ignores: the sun's angular size (the footprint is a fixed number of texels, not the
// penumbra's width).
const float MAX_SLOPE = 20.0;

vec2 receiver_plane_slope(vec3 p, float limit) {
    vec3 s = shadow_coords(p);
    vec3 sx = dFdx(s), sy = dFdy(s);
    // dz = g . d(texel) for both screen steps: [sx.xy; sy.xy] g = (sx.z, sy.z)
    float det = sx.x * sy.y - sx.y * sy.x;
    vec2 g = abs(det) > 1e-12
        ? vec2(sy.y * sx.z - sx.y * sy.z, sx.x * sy.z - sy.x * sx.z) / det : vec2(0.0);
    float len = length(g);
    return len > limit ? g * (limit / len) : g;
}

// The lit count over the (2 radius + 1)^2 texels around p's texel `centre`.
float pcf_lit_count(vec3 s, vec2 slope, ivec2 centre, ivec2 size, float own, bool own_lit,
                    float limit, int radius) {
    float lit = 0.0;
    for (int dy = -radius; dy <= radius; ++dy) {
        for (int dx = -radius; dx <= radius; ++dx) {
            ivec2 t = clamp(centre + ivec2(dx, dy), ivec2(0), size - 1);
            float stored = texelFetch(shadow_map, t, 0).r;
            float plane = s.z + dot(slope, vec2(t) + 0.5 - s.xy);
            bool seen = plane - shadow_bias <= stored;
            bool joined = abs(stored - own) <= limit * float(max(abs(dx), abs(dy)));
            lit += seen || (own_lit && joined) ? 1.0 : 0.0;
        }
    }
    return lit;
}

float sun_visibility(vec3 p) {
    float limit = MAX_SLOPE * shadow_unit_slope();
    vec2 slope = receiver_plane_slope(p, limit);  // derivatives first, in uniform control flow
    vec3 s = shadow_coords(p);
    ivec2 size = textureSize(shadow_map, 0);
    if (any(lessThan(s.xy, vec2(0.0))) || any(greaterThan(s.xy, vec2(size)))) return 1.0;
    ivec2 centre = ivec2(floor(s.xy));
    float own = texelFetch(shadow_map, clamp(centre, ivec2(0), size - 1), 0).r;
    bool own_lit = s.z + dot(slope, vec2(centre) + 0.5 - s.xy) - shadow_bias <= own;
    int radius = max(shadow_pcf, 1);
    // One call: a software rasteriser runs both sides of a branch, so a second, unrolled
    // call for the usual radius 1 would only double its work there.
    float lit = pcf_lit_count(s, slope, centre, size, own, own_lit, limit, radius);
    float n = float(2 * radius + 1);
    return lit / (n * n);
}
