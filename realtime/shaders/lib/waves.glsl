// The wave model of scene/waves.py (sum of polysines), in GLSL. Needs the uniforms below.
// Per wave i: wave_a[i] = (kind: 0 directional / 1 circular, amplitude A, kappa, omega),
// wave_b[i] = (peak power k, phase speed psi, phase offset phi, unused),
// wave_c[i] = (direction D.x, D.z, centre C.x, C.z). Heights are relative to the level (m).
#define MAX_WAVES 16
uniform int wave_count;
uniform vec4 wave_a[MAX_WAVES];
uniform vec4 wave_b[MAX_WAVES];
uniform vec4 wave_c[MAX_WAVES];
uniform float water_time;
uniform float water_level;

// The loops over the waves run to WAVE_COUNT. A pipeline builds its programs for its scene's
// number of waves (realtime/pipeline.py defines it): a loop of a constant count unrolls, and
// each wave's uniforms are then read at a constant index, the same for every pixel. Where the
// count is only known at run time (the uniform, for a program built without it) a software
// rasteriser reads the arrays pixel by pixel at every index, which costs more than the
// wave's own arithmetic.
#ifndef WAVE_COUNT
#define WAVE_COUNT wave_count
#endif

// s(p) and grad(s) for wave i.
void wave_phase(int i, vec2 p, out float s, out vec2 grad_s) {
    if (wave_a[i].x < 0.5) {
        grad_s = wave_c[i].xy;
        s = dot(grad_s, p);
    } else {
        vec2 r = p - wave_c[i].zw;
        s = length(r);
        grad_s = s > 0.0 ? r / s : vec2(0.0);
    }
}

float wave_modulation(int i) {
    return (cos(wave_b[i].y * water_time + wave_b[i].z) + 3.0) / 4.0;
}

// Sum of W_i at horizontal position p = (x, z), relative to the water level (m).
float wave_height(vec2 p) {
    float total = 0.0;
    for (int i = 0; i < WAVE_COUNT; ++i) {
        float s; vec2 gs;
        wave_phase(i, p, s, gs);
        float theta = wave_a[i].z * s - wave_a[i].w * water_time;
        float crest = (sin(theta) + 1.0) / 2.0;
        total += 2.0 * wave_a[i].y * (pow(crest, wave_b[i].x) - 0.5) * wave_modulation(i);
    }
    return total;
}

// Analytic (dW/dx, dW/dz) of the summed waves.
vec2 wave_gradient(vec2 p) {
    vec2 g = vec2(0.0);
    for (int i = 0; i < WAVE_COUNT; ++i) {
        float s; vec2 gs;
        wave_phase(i, p, s, gs);
        float theta = wave_a[i].z * s - wave_a[i].w * water_time;
        float crest = (sin(theta) + 1.0) / 2.0;
        float k = wave_b[i].x;
        // pow(0, 0) is undefined in GLSL; k = 1 means a plain sine.
        float crest_pow = k == 1.0 ? 1.0 : pow(crest, k - 1.0);
        g += wave_a[i].y * k * wave_a[i].z * crest_pow * cos(theta) * wave_modulation(i) * gs;
    }
    return g;
}

vec3 wave_normal(vec2 p) {
    vec2 g = wave_gradient(p);
    return normalize(vec3(-g.x, 1.0, -g.y));
}
