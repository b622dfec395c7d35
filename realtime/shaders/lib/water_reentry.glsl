// Where a ray that leaves the water surface upwards meets the water again.
//
// The mirror ray of a tilted facet, r = reflect(-view, n), leaves the surface on its outer
// side (r . n >= 0), yet it can point below the horizon (a facet tilted away from an eye
// that sees the water at a grazing angle), and even when it climbs it can skim into the next
// crest. The still-water mirror never does either, and a buffer of the solids cannot show
// it: the wave model can, with the heights h(x, z) = water_level + sum W_i of
// lib/waves.glsl, each W_i within +-A_i m_i(t).
//
// Along the ray p + s r the height above the surface, measured from the surface's own height
// at p (p lies on the rendered surface, which can differ from h: by the mesh's error between
// its vertices, or entirely for a flat quad shaded with the waves' normals), is
//
//     g(s) = s r.y - (h(p + s r) - h(p)),   g(0) = 0,   g'(0) = r . (-grad h, 1) > 0,
//
// and the ray meets the water at the first s > 0 where g turns negative. The surface's slope
// is at most sum A_i k_i kappa_i m_i (the gradient of each W_i, with its crest factor and
// cosine at most 1), so a ray climbing more steeply than that never comes back to it. The
// surface lies within +-B = +-sum A_i m_i of the level, so once the ray has climbed to B
// it is above every crest for good (r.y > 0), and once it has dropped to -B it is below
// every trough (r.y < 0: it has met the water by then): that distance along the ray is
// s_end. g is sampled every REENTRY_STRIDE of the shortest wavelength up to s_end, so that no
// crest is stepped over (at most REENTRY_STEPS samples: a ray skimming the water for longer
// is sampled more coarsely), and the bracketing pair of samples is bisected.
//
// Ignores: solids in the way (the caller compares with its own march), and crests farther
// than REENTRY_RANGE_M (a ray that skims the water for longer is taken to clear it).

const int REENTRY_STEPS = 64;
const float REENTRY_STRIDE = 0.125;
const int REENTRY_REFINE = 4;
const float REENTRY_RANGE_M = 60.0;

struct WaterReentry {
    bool hit;          // the ray meets the water again
    vec3 q;            // the point of the ray where it meets the water
    float s;           // distance along the ray to q (m)
};

// The most the summed waves rise above or fall below the level, sum A_i m_i(t), and the
// steepest slope they can have, sum A_i k_i kappa_i m_i(t).
vec2 wave_bounds() {
    vec2 bounds = vec2(0.0);
    for (int i = 0; i < WAVE_COUNT; ++i) {
        float a = abs(wave_a[i].y) * wave_modulation(i);
        bounds += vec2(a, a * wave_b[i].x * wave_a[i].z);
    }
    return bounds;
}

float shortest_wavelength() {
    float shortest = 1e30;
    for (int i = 0; i < WAVE_COUNT; ++i) {
        if (wave_a[i].y != 0.0) shortest = min(shortest, 6.2831853 / wave_a[i].z);
    }
    return shortest;
}

WaterReentry water_reentry(vec3 p, vec3 r) {
    WaterReentry result = WaterReentry(false, p, 0.0);
    vec2 bounds = wave_bounds();
    // still water, or a ray steeper than any wave: it never comes back
    if (bounds.x <= 0.0 || r.y > bounds.y * length(r.xz)) return result;
    float h0 = wave_height(p.xz);
    float gap = r.y > 0.0 ? bounds.x - h0 : bounds.x + h0;
    float s_end = min(max(gap, 0.0) / max(abs(r.y), 1e-6), REENTRY_RANGE_M);
    float spacing = REENTRY_STRIDE * shortest_wavelength();
    int steps = clamp(int(ceil(s_end / spacing)), 1, REENTRY_STEPS);
    float stride = s_end / float(steps);
    // One loop for the march and the bisection of its bracket. A software rasteriser runs
    // neighbouring pixels in lockstep, every branch for all of them, and a loop until the
    // last of them leaves it: a bisection loop of its own would run for the pixels whose rays
    // cleared every sample too, as soon as one of their neighbours met the water.
    float s_front = 0.0;
    float s_behind = -1.0;
    int sample_index = 1;
    int halvings = 0;
    for (int i = 0; i < REENTRY_STEPS + REENTRY_REFINE; ++i) {
        bool marching = s_behind < 0.0;
        if (marching ? sample_index > steps : halvings == REENTRY_REFINE) break;
        float s = marching ? stride * float(sample_index) : 0.5 * (s_front + s_behind);
        vec3 x = p + s * r;
        if (s * r.y - (wave_height(x.xz) - h0) < 0.0) s_behind = s;
        else s_front = s;
        if (marching) sample_index += 1;
        else halvings += 1;
    }
    if (s_behind < 0.0) {
        // Over the water at every sample: a climbing ray clears every crest; a descending one
        // is at the troughs' bound at s_end (the last sample), so it meets the water there.
        if (r.y >= 0.0 || s_end >= REENTRY_RANGE_M) return result;
        s_behind = s_end;
    }
    result.hit = true;
    result.s = 0.5 * (s_front + s_behind);
    result.q = p + result.s * r;  // on the surface within the bisected bracket
    return result;
}
