//! twin: physical
// The radiance that leaves the surface towards the eye: R L_reflected + (1 - R) L_water / eta^2,
// with R from the Fresnel variant in use (the report's dot-product factor, Schlick or exact).
//
// Radiance crossing an interface is scaled by (n_out / n_in)^2: a beam leaving the water
// spreads into a wider solid angle in the air, so each ray of it carries less radiance, by
// 1 / eta^2 = 0.563 for water (eta = 1.333). The report's blend leaves this factor out, which
// makes everything seen through the surface 1.78 times too bright once R and T are right.
// L_water is the murky refraction of the absorption variant in use: the radiance arriving
// from below along the refracted ray, attenuated, plus (for the murk variants) the water
// colour times (1 - T). That colour term reads as single in-scattering: light scattered
// into the view ray by the water itself, of radiance water_colour where the water is opaque,
// which crosses the surface like any other light from below.
//
// Ignores: light reflected back down at the surface towards the eye (one crossing only), the
// sun's glint (no sun disk in the reflection texture), polarization.
vec3 compose_water(vec3 reflection, vec3 murky_refraction, float reflectance) {
    float crossing = 1.0 / (water_ior * water_ior);
    return reflectance * reflection + (1.0 - reflectance) * crossing * murky_refraction;
}
