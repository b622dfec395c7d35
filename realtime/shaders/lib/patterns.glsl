// Procedural albedo of scene/patterns.py and the material table, in GLSL.
// Per material m: mat_albedo[m] = (albedo rgb, pattern: 0 none / 1 tiles / 2 checker),
// mat_second[m] = (second albedo rgb, tile size m), mat_emission[m] = (emission rgb, grout m),
// mat_phong[m] = (specular, shininess, ambient scale, unused).
#define MAX_MATERIALS 32
uniform vec4 mat_albedo[MAX_MATERIALS];
uniform vec4 mat_second[MAX_MATERIALS];
uniform vec4 mat_emission[MAX_MATERIALS];
uniform vec4 mat_phong[MAX_MATERIALS];

// 0 where the base albedo applies, 1 where the second albedo does.
float pattern_mask(int m, vec2 uv) {
    float kind = mat_albedo[m].w;
    if (kind < 0.5) return 0.0;
    vec2 s = uv / mat_second[m].w;
    if (kind > 1.5) return mod(floor(s.x) + floor(s.y), 2.0);
    float half_width = 0.5 * mat_emission[m].w / mat_second[m].w;
    vec2 d = abs(s - roundEven(s));
    return (d.x < half_width || d.y < half_width) ? 1.0 : 0.0;
}

vec3 albedo_at(int m, vec2 uv) {
    return mix(mat_albedo[m].rgb, mat_second[m].rgb, pattern_mask(m, uv));
}

// A pixel sees a patch of the surface, not a point: the reference averages the albedo over
// it (a box filter, many samples per pixel), so a grout line thinner than a pixel comes out
// as a faint line, not as a dashed one where pixel centres happen to land on it. The same box
// average, in closed form: each 1D pulse train is integrated by its antiderivative, and the
// 2D masks are products of 1D ones, whose box average is the product of the 1D averages.
// `width` is the footprint's extent in metres along u and v (fwidth of the coordinates).

// Antiderivative of the grout pulses of period 1: 1 within h of an integer, else 0.
float grout_integral(float s, float h) {
    float f = fract(s);
    return floor(s) * 2.0 * h + min(f, h) + max(f - (1.0 - h), 0.0);
}

// Antiderivative of the checker's square wave of period 2: 1 on [1, 2), else 0.
float square_integral(float s) {
    return floor(0.5 * s) + max(mod(s, 2.0) - 1.0, 0.0);
}

float box_average(float s, float w, float h, bool checker) {
    float a = s - 0.5 * w, b = s + 0.5 * w;
    return checker ? (square_integral(b) - square_integral(a)) / w
                   : (grout_integral(b, h) - grout_integral(a, h)) / w;
}

float filtered_pattern_mask(int m, vec2 uv, vec2 width) {
    float kind = mat_albedo[m].w;
    if (kind < 0.5) return 0.0;
    vec2 s = uv / mat_second[m].w;
    vec2 w = width / mat_second[m].w;
    if (w.x < 1e-4 || w.y < 1e-4) return pattern_mask(m, uv);
    if (kind > 1.5) {
        // the checker is the exclusive or of two square waves: x + y - 2 x y
        float x = box_average(s.x, w.x, 0.0, true), y = box_average(s.y, w.y, 0.0, true);
        return x + y - 2.0 * x * y;
    }
    float h = min(0.5 * mat_emission[m].w / mat_second[m].w, 0.5);
    // grout where either coordinate is within h of a boundary: 1 - (1 - x)(1 - y)
    float x = box_average(s.x, w.x, h, false), y = box_average(s.y, w.y, h, false);
    return 1.0 - (1.0 - x) * (1.0 - y);
}

vec3 albedo_over(int m, vec2 uv, vec2 width) {
    return mix(mat_albedo[m].rgb, mat_second[m].rgb, filtered_pattern_mask(m, uv, width));
}
