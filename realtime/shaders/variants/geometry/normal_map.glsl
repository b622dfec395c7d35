// A flat quad at the water level; only the normals come from the wave model.
float water_displacement(vec2 p) {
    return 0.0;
}
