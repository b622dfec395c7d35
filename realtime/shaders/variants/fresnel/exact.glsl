// The exact unpolarized Fresnel reflectance of a smooth dielectric, air to water.
float reflectance(vec3 view, vec3 normal, float eta) {
    return fresnel_dielectric(dot(view, normal), eta);
}
