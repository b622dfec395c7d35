// The report's shadow map: one depth comparison per point (PCF only if the knob asks for it).
float sun_visibility(vec3 p) {
    return shadow_filtered(p, shadow_pcf);
}
