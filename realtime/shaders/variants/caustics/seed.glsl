//! needs: caustic_map
// The report's caustic map. Each texel of the map holds the refracted light direction T (x, z;
// y < 0 implied) and the height of the water point W the sun sees there (W lies on the texel's
// sun ray, so W = its still-water point + (W.y - level) / sun.y * sun). A receiver p is projected into the
// map through the point where still water would refract sunlight towards it, and sums Gaussian
// weights exp(-|normalize(p - W) - T|^2 / (2 sigma^2)) over the neighbourhood of that texel. The
// sum is divided by the same sum for still water (W on the level, T the refracted sun; at least
// 1, the weight of one exact match, which keeps receivers just below the surface finite), so
// still water gives 1 and focused light more; Fresnel transmission is ignored.
uniform sampler2D caustic_map;   // (T.x, T.z, W.y, coverage)
uniform mat4 caustic_view_proj;
uniform vec3 still_origin;  // still-water point of texel (0, 0)'s centre
uniform vec3 still_step_x;  // and its change per texel along x and y of the map
uniform vec3 still_step_y;
uniform float caustic_sigma;
uniform int caustic_neighbourhood;
uniform float caustic_gain;
uniform float water_ior;

// The sum runs over the texels row by row, carrying p - W0 (W0 the texel's still-water point,
// affine in the texel) from one texel to the next; W lies on W0's sun ray, so p - W is that
// minus the height of W above still water along the ray.
float caustic_factor(vec3 p) {
    vec3 t_still = refract_dir(-sun_dir, vec3(0.0, 1.0, 0.0), water_ior);
    vec3 entry = p + t_still * ((water_level - p.y) / t_still.y);
    vec4 c = caustic_view_proj * vec4(entry, 1.0);
    vec2 uv = c.xy / c.w * 0.5 + 0.5;
    ivec2 size = textureSize(caustic_map, 0);
    ivec2 centre = ivec2(floor(uv * vec2(size)));
    float inv = 1.0 / (2.0 * caustic_sigma * caustic_sigma);
    vec3 along_sun = sun_dir / sun_dir.y;  // W - W0 per metre of W above the level
    float lit = 0.0, still = 0.0;
    int r = caustic_neighbourhood;
    ivec2 first = centre - ivec2(r);
    vec3 row_start = p - (still_origin + float(first.x) * still_step_x
                          + float(first.y) * still_step_y);
    for (int dy = -r; dy <= r; ++dy) {
        vec3 to_still = row_start;  // p - W0
        int ty = centre.y + dy;
        bool row_inside = ty >= 0 && ty < size.y;
        for (int dx = -r; dx <= r; ++dx) {
            vec3 e0 = normalize(to_still) - t_still;
            still += exp(-dot(e0, e0) * inv);
            int tx = centre.x + dx;
            vec4 d = row_inside && tx >= 0 && tx < size.x
                ? texelFetch(caustic_map, ivec2(tx, ty), 0) : vec4(0.0);
            if (d.w >= 0.5) {
                vec3 dir = vec3(d.x, -sqrt(max(1.0 - d.x * d.x - d.y * d.y, 0.0)), d.y);
                vec3 e = normalize(to_still - (d.z - water_level) * along_sun) - dir;
                lit += exp(-dot(e, e) * inv);
            }
            to_still -= still_step_x;
        }
        row_start -= still_step_y;
    }
    return caustic_gain * lit / max(still, 1.0);
}

// What the shading asks of every caustics variant: the factor, per channel, that scales the
// direct sun (diffuse and specular, with the unrefracted sun's cosine) on a receiver p under
// water with normal n, given the shadow map's visibility. The report's: visibility times the
// caustic factor, the same in every channel. Where the shadow map hides the sun, or the face
// turns away from it (the shading's sun terms are 0 there whatever the factor), the factor
// does not matter and the sum is skipped.
vec3 caustic_sun_factor(vec3 p, vec3 n, float visible) {
    if (visible <= 0.0 || dot(n, sun_dir) <= 0.0) return vec3(0.0);
    return vec3(visible * caustic_factor(p));
}
