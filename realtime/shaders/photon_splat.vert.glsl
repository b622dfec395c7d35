#version 450 core
// Area-ratio caustics, step 2: the photons, as the trace step left them, handed to the quads
// of the photon grid (photon_splat.geom.glsl). Per photon: R in the photon map's texture
// coordinates and W on the plane perpendicular to the sun (m), where it started; the light it
// carries (the sun's share that enters the water there, is not absorbed on the way and is not
// shadowed) and 1 if R was found.
in vec4 in_place;
in vec4 in_light;
out vec4 g_place;
out vec4 g_light;

void main() {
    g_place = in_place;
    g_light = in_light;
}
