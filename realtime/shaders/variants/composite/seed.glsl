//! twin: mix
// The report's blend: reflectance R to the reflection, 1 - R to the murky refraction.
vec3 compose_water(vec3 reflection, vec3 murky_refraction, float reflectance) {
    return mix(murky_refraction, reflection, reflectance);
}
