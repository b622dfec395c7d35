#version 450 core
// Area-ratio caustics, step 2: each quad of the photon grid drawn where its four photons
// landed, in the photon map's plane; its triangles are (a, b, a + 1) and (b, a + 1, b + 1),
// b being a one row on, as the water grid splits it. A triangle spreads the light it took from
// the surface over the area it covers: if the triangle gets smaller, it gets brighter. It is
// not rasterised as it is: near a focus the refracted grid collapses onto the caustic lines
// and its triangles get thinner than a texel, so a rasteriser that lit only the texels whose
// centres they cover would lose the light of those that cover no centre and multiply that of
// those that cover one. The quad is drawn as the texel-aligned box around it instead, and
// every texel of the box takes the share of each triangle's light that overlaps it, exactly
// (photon_splat.frag.glsl): all of the light lands, and only where the triangles are.
layout(lines_adjacency) in;  // corners a, b, a + 1, b + 1
layout(triangle_strip, max_vertices = 4) out;
in vec4 g_place[];
in vec4 g_light[];
uniform int photon_map_texels;  // texels per side of the map
// The two triangles' receivers in texels of the map, the light of the quad's corners, and
// the area of sunlight each triangle took from the surface, seen from the sun (m^2).
flat out vec2 v_corner[6];
flat out vec3 v_flux[4];
flat out vec2 v_sun_area;

// The least height of a triangle, in texels. A triangle squeezed onto a caustic line or point
// is thinner than that (the map's coordinates resolve about a ten-thousandth of a texel, so
// its area is mostly rounding); widened to THIN, it keeps its light and lands within a
// thousandth of a texel of where it was.
const float THIN = 1e-3;

float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// The triangle p, q, r, at least THIN high: a thinner one has the corner across its longest
// edge moved away from that edge, one shorter than THIN every way becomes a THIN triangle at
// its centre.
void widen(inout vec2 p, inout vec2 q, inout vec2 r) {
    vec3 edges = vec3(distance(p, q), distance(q, r), distance(r, p));
    float longest = max(edges.x, max(edges.y, edges.z));
    if (longest < THIN) {
        vec2 centre = (p + q + r) / 3.0;
        p = centre;
        q = centre + vec2(THIN, 0.0);
        r = centre + vec2(0.0, THIN);
        return;
    }
    int across = edges.x == longest ? 2 : (edges.y == longest ? 0 : 1);  // the corner
    vec2 u = across == 2 ? p : (across == 0 ? q : r), v = across == 2 ? q : (across == 0 ? r : p);
    vec2 w = p + q + r - u - v;
    vec2 normal = vec2(u.y - v.y, v.x - u.x) / longest;
    float height = dot(w - u, normal);
    if (abs(height) >= THIN) return;
    w += normal * ((height < 0.0 ? -THIN : THIN) - height);
    if (across == 0) p = w; else if (across == 1) q = w; else r = w;
}

void main() {
    vec2 c[4], s[4];
    vec3 f[4];
    for (int k = 0; k < 4; ++k) {
        // A corner that found no receiver takes the quad's light out of the map.
        if (g_light[k].w < 0.5) return;
        c[k] = g_place[k].xy * float(photon_map_texels);
        s[k] = g_place[k].zw;
        f[k] = g_light[k].rgb;
    }
    vec2 sun_area = 0.5 * abs(vec2(cross2(s[1] - s[0], s[2] - s[0]),
                                   cross2(s[2] - s[1], s[3] - s[1])));
    vec2 t[6] = vec2[6](c[0], c[1], c[2], c[1], c[2], c[3]);
    widen(t[0], t[1], t[2]);
    widen(t[3], t[4], t[5]);
    // Every texel the quad touches, and no other: the box's edges lie on texel edges.
    vec2 lo = t[0], hi = t[0];
    for (int k = 1; k < 6; ++k) {
        lo = min(lo, t[k]);
        hi = max(hi, t[k]);
    }
    lo = floor(lo);
    hi = floor(hi) + 1.0;
    for (int k = 0; k < 4; ++k) {
        // (every emitted vertex carries the whole quad)
        v_corner = t;
        v_flux = f;
        v_sun_area = sun_area;
        vec2 p = mix(lo, hi, vec2(k & 1, k >> 1));
        gl_Position = vec4(p / float(photon_map_texels) * 2.0 - 1.0, 0.0, 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
