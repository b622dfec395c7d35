// Optics helpers of scene/optics.py in GLSL. `incident` points towards the surface, `eta` is
// n_transmitted / n_incident, `cos_i` the cosine of the angle of incidence.

float fresnel_dielectric(float cos_i, float eta) {
    cos_i = clamp(abs(cos_i), 0.0, 1.0);
    float sin_t2 = (1.0 - cos_i * cos_i) / (eta * eta);
    if (sin_t2 >= 1.0) return 1.0;
    float cos_t = sqrt(max(1.0 - sin_t2, 0.0));
    float r_s = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    float r_p = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    return 0.5 * (r_s * r_s + r_p * r_p);
}

float fresnel_schlick(float cos_i, float eta) {
    cos_i = clamp(abs(cos_i), 0.0, 1.0);
    float r0 = (eta - 1.0) / (eta + 1.0);
    r0 *= r0;
    float sin_t2 = (1.0 - cos_i * cos_i) / (eta * eta);
    if (sin_t2 >= 1.0) return 1.0;
    float cos_t = sqrt(max(1.0 - sin_t2, 0.0));
    float c = eta < 1.0 ? cos_t : cos_i;
    return r0 + (1.0 - r0) * pow(1.0 - c, 5.0);
}

// The report's factor F = dot(view, normal), clamped; `view` points to the eye.
float fresnel_dot_product(vec3 view, vec3 normal) {
    return clamp(dot(view, normal), 0.0, 1.0);
}

// Snell refraction with the normal on either side; mirror direction past the critical angle.
vec3 refract_dir(vec3 incident, vec3 normal, float eta) {
    float cos_i = -dot(incident, normal);
    if (cos_i < 0.0) { normal = -normal; cos_i = -cos_i; }
    float ratio = 1.0 / eta;
    float sin_t2 = ratio * ratio * (1.0 - cos_i * cos_i);
    if (sin_t2 >= 1.0) return incident + 2.0 * cos_i * normal;
    float cos_t = sqrt(1.0 - sin_t2);
    return ratio * incident + (ratio * cos_i - cos_t) * normal;
}

vec3 beer_lambert(vec3 absorption, float length_m) {
    return exp(-absorption * length_m);
}
