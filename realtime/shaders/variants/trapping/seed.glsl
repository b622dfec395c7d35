// The report's shading: a receiver under water gets the sun (through the caustics variant)
// and the sky's ambient term as if no surface were above it. Nothing that the surface sends
// back down is added.
vec3 underwater_indirect(int material, vec3 p, vec3 n) {
    return vec3(0.0);
}
