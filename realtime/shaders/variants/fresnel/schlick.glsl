// Schlick's approximation of the Fresnel reflectance, air to water.
float reflectance(vec3 view, vec3 normal, float eta) {
    return fresnel_schlick(dot(view, normal), eta);
}
