// A ray traced against the displaced water grid (grid path): the same surface the grid's
// triangles are, found per pixel instead of rasterised.
//
// The grid is `water_grid_cells`^2 quads over the pool, vertex (row i along z, column j along
// x) at index i (cells + 1) + j of `water_grid_xyz`, the vertex buffer the water surface pass
// displaces (x, y, z per vertex, m). Each quad is split as the row's triangle strip splits it:
// from (j, i + 1) to (j + 1, i), so with local coordinates u (along x) and v (along z) in
// [0, 1], triangle A (u + v <= 1) holds corners (0, 0), (1, 0), (0, 1) and triangle B the rest.
// Over each triangle the surface is the plane through its corners, as the rasteriser
// interpolates it.
//
// The ray is cut to the slab water_level +- water_slab (a bound of the displacement) and to the
// grid's rectangle, then walks the quads it crosses in order (a 2-D DDA over x and z); in each
// quad, the part in triangle A and the part in triangle B. Along each part the height of the
// ray above the plane is affine in t, so the crossing is exact: the first change of sign of
// that height is the hit, from above (the usual case) or from below (a ray that enters the
// grid's rectangle under the surface sees its underside, as the rasteriser, which culls
// nothing, draws it). The nearest hit is the first: the quads are walked from the ray's start.
#include "lib/waves.glsl"

layout(std430, binding = 0) readonly buffer WaterGrid { float water_grid_xyz[]; };
uniform int water_grid_cells;    // quads per side
uniform vec2 water_grid_origin;  // (x, z) of vertex (0, 0), m
uniform vec2 water_grid_step;    // quad size along x and z, m
uniform float water_slab;        // the displacement never exceeds this (m)

struct WaterHit {
    bool hit;
    float t;  // ray parameter of the hit (the ray's direction need not be unit)
};

float grid_height(ivec2 cell, int dj, int di) {
    int index = (cell.y + di) * (water_grid_cells + 1) + cell.x + dj;
    return water_grid_xyz[3 * index + 1];
}

// Height of the plane of the quad's triangle A (u + v <= 1) or B at local (u, v), from the
// quad's corner heights h = ((0, 0), (1, 0), (0, 1), (1, 1)).
float plane_height(vec4 h, vec2 uv, bool in_a) {
    return in_a ? h.x + uv.x * (h.y - h.x) + uv.y * (h.z - h.x)
                : h.w + (1.0 - uv.x) * (h.z - h.w) + (1.0 - uv.y) * (h.y - h.w);
}

float surface_at(ivec2 cell, vec2 uv) {
    vec4 h = vec4(grid_height(cell, 0, 0), grid_height(cell, 1, 0),
                  grid_height(cell, 0, 1), grid_height(cell, 1, 1));
    return plane_height(h, uv, uv.x + uv.y < 1.0);
}

// Cut [t0, t1] to where origin + t dir has x (a = 0) or z (a = 1) grid coordinate in [0, n].
bool clip_axis(float g0, float gd, float n, inout float t0, inout float t1) {
    if (abs(gd) > 1e-20) {
        float ta = -g0 / gd, tb = (n - g0) / gd;
        t0 = max(t0, min(ta, tb));
        t1 = min(t1, max(ta, tb));
        return true;
    }
    return g0 >= 0.0 && g0 <= n;
}

WaterHit trace_water_grid(vec3 origin, vec3 dir, float t_min, float t_max) {
    WaterHit result = WaterHit(false, 0.0);
    float t0 = t_min, t1 = t_max;
    float lo = water_level - water_slab, hi = water_level + water_slab;
    if (abs(dir.y) > 1e-20) {
        float ta = (lo - origin.y) / dir.y, tb = (hi - origin.y) / dir.y;
        t0 = max(t0, min(ta, tb));
        t1 = min(t1, max(ta, tb));
    } else if (origin.y < lo || origin.y > hi) {
        return result;
    }
    int cells = water_grid_cells;
    float n = float(cells);
    vec2 g0 = (origin.xz - water_grid_origin) / water_grid_step;  // grid units (quads)
    vec2 gd = dir.xz / water_grid_step;
    if (!clip_axis(g0.x, gd.x, n, t0, t1) || !clip_axis(g0.y, gd.y, n, t0, t1) || t0 > t1) {
        return result;
    }
    // The DDA: the quad at the start, and the t of the next quad boundary along x and z.
    // (A start on a quad boundary may pick the quad behind it: its part is empty.)
    ivec2 cell = clamp(ivec2(floor(g0 + gd * t0)), ivec2(0), ivec2(cells - 1));
    ivec2 step_cell = ivec2(sign(gd));
    vec2 t_next, t_delta;
    for (int a = 0; a < 2; ++a) {
        if (gd[a] > 1e-20) {
            t_next[a] = (float(cell[a] + 1) - g0[a]) / gd[a];
            t_delta[a] = 1.0 / gd[a];
        } else if (gd[a] < -1e-20) {
            t_next[a] = (float(cell[a]) - g0[a]) / gd[a];
            t_delta[a] = -1.0 / gd[a];
        } else {
            t_next[a] = 1e30;
            t_delta[a] = 1e30;
        }
    }
    float t_start = t0;
    // The ray's height above the surface where the walk has got to (the next part's start);
    // the parts share their end points, so each part evaluates only its end.
    float carried = origin.y + dir.y * t0 - surface_at(cell, g0 + gd * t0 - vec2(cell));
    for (int k = 0; k < 2 * cells + 2; ++k) {
        float t_end = min(min(t_next.x, t_next.y), t1);
        vec4 h = vec4(grid_height(cell, 0, 0), grid_height(cell, 1, 0),
                      grid_height(cell, 0, 1), grid_height(cell, 1, 1));
        vec2 uv0 = g0 + gd * t_start - vec2(cell);
        vec2 uv1 = g0 + gd * t_end - vec2(cell);
        // Where the ray crosses the diagonal u + v = 1, if it does inside this quad: the part
        // before lies in the triangle of the start, the part after in the other one.
        float s0 = uv0.x + uv0.y - 1.0, s1 = uv1.x + uv1.y - 1.0;
        bool split = (s0 < 0.0) != (s1 < 0.0) && s0 != s1;
        float t_split = split ? mix(t_start, t_end, clamp(s0 / (s0 - s1), 0.0, 1.0)) : t_end;
        float f_split = origin.y + dir.y * t_split
                        - plane_height(h, g0 + gd * t_split - vec2(cell), s0 < 0.0);
        float f_end = origin.y + dir.y * t_end - plane_height(h, uv1, s1 < 0.0);
        if ((carried > 0.0) != (f_split > 0.0)) {
            result.hit = true;
            result.t = mix(t_start, t_split, carried != f_split
                           ? clamp(carried / (carried - f_split), 0.0, 1.0) : 0.0);
            return result;
        }
        if ((f_split > 0.0) != (f_end > 0.0)) {
            result.hit = true;
            result.t = mix(t_split, t_end, clamp(f_split / (f_split - f_end), 0.0, 1.0));
            return result;
        }
        carried = f_end;
        if (t_end >= t1) break;
        if (t_next.x < t_next.y) {
            cell.x += step_cell.x;
            t_next.x += t_delta.x;
        } else {
            cell.y += step_cell.y;
            t_next.y += t_delta.y;
        }
        if (any(lessThan(cell, ivec2(0))) || any(greaterThanEqual(cell, ivec2(cells)))) break;
        t_start = t_end;
    }
    return result;
}
