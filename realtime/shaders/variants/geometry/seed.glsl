// The report's surface: the grid or the tessellated patches displaced by the wave model.
float water_displacement(vec2 p) {
    return wave_height(p);
}
