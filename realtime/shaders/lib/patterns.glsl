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
