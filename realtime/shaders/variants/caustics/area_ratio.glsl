//! needs: photon_map
// Area-ratio caustics: the refracted photon grid (as in Evan Wallace's WebGL water). A grid
// over the pool, displaced by the wave model, is seen from the sun; at every vertex sunlight
// refracts by Snell's law into the water, keeping the exact Fresnel transmission 1 - F, and
// travels to the first solid it meets, losing exp(-sigma_a l) over the path length l. Each grid
// triangle then carries the flux the sun sent through it, E_sun x its cross-section seen from
// the sun x (1 - F) exp(-sigma_a l), and is drawn with additive blending at its receivers into
// the photon map, a light-space map along still water's refracted direction: irradiance = flux /
// area, so if the triangle gets smaller, it gets brighter (pass photon_caustics, shaders
// photon_trace.frag.glsl and photon_splat.frag.glsl). The receiver p looks up E / E_sun at its
// own point in that map, times |n . photon_dir| (its area projected onto the map's plane).
// Shadows come from the map itself: the sun's shadow map gates the photons where they enter the
// water, and solids under water hide what is behind them along the refracted light, so the
// straight-line visibility of the shadow map is not used under water.
//
// What it models: one refraction with exact Fresnel transmission, absorption along the
// refracted path per channel, focusing and defocusing by the surface's curvature (the area
// ratio), folds where light from several places meets, the refracted shadows of objects and
// walls under water.
// What it still ignores: light reflected inside the water (from the floor back up and down
// again, total internal reflection at the surface), multiple bounces and scattering; receivers
// the photon map does not see (surfaces hidden along still water's refracted direction get no
// direct sun, though tilted rays could reach them); light on faces turned away from the
// unrefracted sun (n . s <= 0: the shading scales that sun's cosine); the sun's angular size
// (a point sun: caustic lines are as sharp as the grid and the map allow); the refracted light's
// direction in the specular term (it uses the unrefracted sun's).
#include "lib/photon_map.glsl"
uniform sampler2D photon_irradiance;  // E / E_sun per unit area of the map's plane, mipmapped

// E / E_sun on the receiver p with normal n, per channel; 0 where the map does not see p. The
// irradiance is the mean over the pixel's footprint on the receiver (the map's mipmaps, read
// with the footprint's extent in the map), as the reference averages its samples per pixel.
vec3 photon_irradiance_at(vec3 p, vec3 n) {
    vec3 c = photon_coords(p);
    vec2 across = dFdx(c.xy), down = dFdy(c.xy);
    if (!inside_photon_map(c)) return vec3(0.0);
    float facing = abs(dot(n, photon_dir));
    // A depth tolerance of a texel's worth of the receiver's slope along the map's view.
    float slope = sqrt(max(1.0 - facing * facing, 0.0)) / max(facing, 0.05);
    float tolerance = photon_depth_per_metre * photon_texel_metres * (1.5 * slope + 0.5);
    if (c.z - tolerance > texture(photon_depth, c.xy).r) return vec3(0.0);
    return textureGrad(photon_irradiance, c.xy, across, down).rgb * facing;
}

// The shading multiplies this by the unrefracted sun's cosine max(n . s, 0), so the factor is
// E / (E_sun max(n . s, 0)): the physical irradiance is what the diffuse term applies.
vec3 caustic_sun_factor(vec3 p, vec3 n, float visible) {
    float cos_s = dot(n, sun_dir);
    return cos_s > 1e-4 ? photon_irradiance_at(p, n) / cos_s : vec3(0.0);
}
