#version 450 core
// Area-ratio caustics, step 2: each triangle of the photon grid carries the flux the sun sent
// through its piece of water surface, E_sun x (its area seen from the sun) x (1 - F) x
// exp(-sigma_a l), and spreads it over the area it covers in the photon map. Irradiance is
// flux / area: if the triangle gets smaller, it gets brighter. A texel receives the part of
// the triangle that overlaps it, exactly, so however small the triangle gets, all of its light
// lands, and only where the triangle is. Past the focus, where the grid folds and triangles
// turn over, each still spreads its own flux over its own area (the overlap and the area turn
// sign together), and additive blending sums the layers of the fold (light from several places
// meets there). The texel value is E / E_sun per unit area of the map's plane; a receiver with
// normal n gets that times |n . photon_dir| (its area projected onto the map's plane).
uniform float photon_texel_area;  // m^2 of one texel, perpendicular to photon_dir
flat in vec2 v_corner[6];         // the quad's two triangles, in texels of the map
flat in vec3 v_flux[4];           // the light of the quad's corners a, b, a + 1, b + 1
flat in vec2 v_sun_area;          // m^2 of sunlight, seen from the sun, per triangle
layout(location = 0) out vec4 out_irradiance;

float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// Antiderivative of clamp(u, 0, 1): 0, then u^2 / 2, then u - 1/2.
vec2 clamped_integral(vec2 u) {
    vec2 c = clamp(u, 0.0, 1.0);
    return 0.5 * c * c + max(u - 1.0, 0.0);
}

// The edge a -> b's part of the overlap of a triangle with the unit square: by Green's
// theorem the overlap's area is the sum over the edges of the integral of clamp(x, 0, 1) dy
// along the part of each edge whose y lies in [0, 1] (signed by the triangle's orientation).
// Straight-line code: a software rasteriser runs every branch anyway.
float edge_area(vec2 a, vec2 b) {
    vec2 d = b - a;
    float dy = abs(d.y) > 1e-30 ? d.y : 1e-30;  // a level edge spans no y
    vec2 t = clamp(vec2(-a.y, 1.0 - a.y) / dy, 0.0, 1.0);  // where y = 0 and y = 1
    float t0 = min(t.x, t.y), t1 = max(t.x, t.y);
    vec2 u = a.x + vec2(t0, t1) * d.x;
    vec2 integral = clamped_integral(u);
    float du = u.y - u.x;
    float mean = abs(du) > 1e-6 ? (integral.y - integral.x) / du
                                : clamp(0.5 * (u.x + u.y), 0.0, 1.0);
    return d.y * (t1 - t0) * mean;
}

// E / E_sun per unit area of the map that the triangle (corners q, relative to this texel,
// whose square is [0, 1]^2) puts on this texel: its flux times the share of its area that
// lies here, over the texel's area.
vec3 triangle_light(vec2 q0, vec2 q1, vec2 q2, vec3 f0, vec3 f1, vec3 f2, float sun_area) {
    float twice_area = cross2(q1 - q0, q2 - q0);
    float overlap = edge_area(q0, q1) + edge_area(q1, q2) + edge_area(q2, q0);
    // The corners' light varies linearly over the triangle: over a texel inside it, its mean
    // is its value at the texel's centre (the nearest weights for a texel on its edge).
    vec3 w = max(vec3(cross2(q1 - 0.5, q2 - 0.5), cross2(q2 - 0.5, q0 - 0.5),
                      cross2(q0 - 0.5, q1 - 0.5)) / twice_area, 0.0);
    vec3 flux = (w.x * f0 + w.y * f1 + w.z * f2) / (w.x + w.y + w.z);
    return flux * (2.0 * sun_area * max(overlap / twice_area, 0.0) / photon_texel_area);
}

void main() {
    vec2 texel = floor(gl_FragCoord.xy);
    vec2 q[6];
    for (int k = 0; k < 6; ++k) q[k] = v_corner[k] - texel;  // exact: both near each other
    vec3 light = triangle_light(q[0], q[1], q[2], v_flux[0], v_flux[1], v_flux[2], v_sun_area.x)
               + triangle_light(q[3], q[4], q[5], v_flux[1], v_flux[2], v_flux[3], v_sun_area.y);
    if (light == vec3(0.0)) discard;
    out_irradiance = vec4(light, 1.0);
}
