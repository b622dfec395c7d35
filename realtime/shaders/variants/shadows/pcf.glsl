// Percentage-closer filtering: always averages a neighbourhood (radius max(1, shadow_pcf)).
float sun_visibility(vec3 p) {
    return shadow_filtered(p, max(shadow_pcf, 1));
}
