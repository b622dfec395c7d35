// The report's factor: F = dot(view, normal) goes to the refraction, so R = 1 - F.
float reflectance(vec3 view, vec3 normal, float eta) {
    return 1.0 - fresnel_dot_product(view, normal);
}
