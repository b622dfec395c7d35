//! needs: trapped_light
// Light trapped under the surface. What a receiver under water sends up comes back down where
// it meets the surface past the critical angle (all of it) or below it (the Fresnel part): a
// floor of albedo a under an endless calm surface gets E_0 / (1 - a r_i), r_i = 0.475 for
// water, 1.31 times the first-hit light at a = 0.5. In a pool most of that light lands on the
// walls first, so the gain is the cavity's own: `realtime/trapping.py` solves the floor and walls
// under the still surface as a radiosity enclosure (direct exchange and one mirror reflection
// at the surface, exact Fresnel, exp(-sigma_a l) along each path; the sun and the sky through
// the surface as first-hit light), once per scene, and this texture holds the irradiance of
// each patch without the direct sun: the sky seen through the surface and every bounce.
// It replaces the ambient sky term (a receiver under water sees the sky only inside the
// critical cone, through the surface's transmission).
//
// Ignores: the waves (the trapped light is that of the still surface, spread over metres),
// objects in the pool (they neither shadow nor reflect it; a receiver off the floor and the
// walls reads the floor below it), the sun's angular size, and light that leaves the water
// and comes back.
uniform sampler2D trapped_light;   // rows: floor, then the -x, +x, -z, +z walls
uniform vec4 trapped_block[5];     // per block: first row, rows, columns, 0
uniform vec2 trapped_heights;      // floor and still water level (m)

vec3 trapped_lookup(int block, float across, float along) {
    // across, along in [0, 1] over the block's columns and rows; bilinear between patch
    // centres, never across a block's edge
    vec4 b = trapped_block[block];
    vec2 size = vec2(textureSize(trapped_light, 0));
    float column = clamp(across * b.z, 0.5, b.z - 0.5);
    float row = b.x + clamp(along * b.y, 0.5, b.y - 0.5);
    return texture(trapped_light, vec2(column, row) / size).rgb;
}

vec3 underwater_indirect(int material, vec3 p, vec3 n) {
    vec2 h = pool_half;
    float height = (p.y - trapped_heights.x) / (trapped_heights.y - trapped_heights.x);
    float near = 1e-3 * max(h.x, h.y);
    // one lookup: a software rasteriser runs every branch, so the branches pick the block
    // and its coordinates and the texture is read once
    int block = 0;
    vec2 at = vec2((p.x + h.x) / (2.0 * h.x), (p.z + h.y) / (2.0 * h.y));
    if (n.x > 0.5 && p.x < -h.x + near) {
        block = 1;
        at = vec2((p.z + h.y) / (2.0 * h.y), height);
    } else if (n.x < -0.5 && p.x > h.x - near) {
        block = 2;
        at = vec2((p.z + h.y) / (2.0 * h.y), height);
    } else if (n.z > 0.5 && p.z < -h.y + near) {
        block = 3;
        at = vec2((p.x + h.x) / (2.0 * h.x), height);
    } else if (n.z < -0.5 && p.z > h.y - near) {
        block = 4;
        at = vec2((p.x + h.x) / (2.0 * h.x), height);
    }
    vec3 indirect = trapped_lookup(block, at.x, at.y);
    // the ambient term phong() already applied, as irradiance: pi * ambient * L_sky
    return indirect - PI * mat_phong[material].z * sky_radiance;
}
