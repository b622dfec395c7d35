"""Light trapped under the water: the indirect irradiance of the pool's floor and walls.

Light that a receiver under water sends back up meets the surface from below. Past the
critical angle (48.6 degrees for n = 1.333) all of it is reflected back down, and below it the
Fresnel reflectance returns a few per cent more: a Lambertian floor gets back the fraction

    r_i = int_0^1 F_water->air(mu) 2 mu dmu = 0.475   (n = 1.333)

of what it sends up. Under an endless calm surface over a floor of albedo a its irradiance is
therefore E_0 / (1 - a r_i), 1.31 times the first-hit light at a = 0.5 (``endless_floor_gain``).
A pool is no endless floor: most of what a floor point sends past the critical angle lands on
the walls first, which the sun lights differently. This module solves the pool's cavity as
an enclosure, in the radiosity sense:

- the floor and the four walls under the still surface are cut into patches (``patch_size``,
  at most half the water's depth so that the reflected lobe, which starts 2.27 depths away,
  is resolved); each patch has its material's mean albedo (tiles and grout, or the checker's
  two squares, weighted by area) and emission;
- patches exchange light directly (the cavity is convex: every pair sees each other) and by one
  mirror reflection at the still surface (the image of the source patch above the surface,
  weighted by the exact Fresnel reflectance at that angle, 1 past the critical angle), with
  exp(-sigma_a l) along the unfolded path;
- the first-hit light of a patch is the direct sun through the still surface (exact Fresnel
  transmission, Snell direction, absorption along it; blocked where the refracted ray meets a
  wall or the air ray meets the walls above the water) and the sky seen through the surface
  (radiance n^2 (1 - F) L_sky inside the critical cone);
- E = E_0 + K (a E + pi L_emitted) is solved per colour channel.

What it ignores: the waves (the surface is taken still and flat, so caustics are not traced
into the trapped light; it is spread over metres anyway), objects in the pool (neither their
shadows nor their light), the sun's angular size, and light that leaves the water and comes
back in (from the deck or the walls above the surface). A receiver off the floor and walls
(an object under water) reads the floor's value below it. The patches are capped at
``MAX_PATCHES``: in a pool so large and shallow that they must grow past the water's depth,
the reflected lobe (which starts 2.27 depths away) falls inside a patch and the trapped light
comes out too low.

``TrappedLight.indirect`` is what the real-time ``enclosure`` trapping variant adds to the
diffuse shading, through a small texture: everything but the direct sun. Example::

    light = trapped_light(scene)
    light.floor_indirect.shape        # (nz, nx, 3): E at the floor patches, the sun's excluded
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from scene.model import Material, Scene
from scene.optics import fresnel_dielectric

MAX_PATCHES = 2400  # floor and walls together; the solve is dense


@dataclass(frozen=True)
class TrappedLight:
    """Irradiance per patch, in the scene's unit. ``floor_*`` have shape (nz, nx, 3), row j at
    z = -hz + (j + 0.5) dz; each wall's (ny, n_along, 3), row k at y = floor + (k + 0.5) dy.
    Walls are ordered -x, +x, -z, +z; along a +-x wall the coordinate is z, along a +-z wall x,
    both increasing. ``direct``: the sun alone; ``indirect``: the rest (sky through the surface,
    every bounce); ``first_hit``: the sun and the sky, no bounce."""

    floor_direct: np.ndarray
    floor_indirect: np.ndarray
    floor_first_hit: np.ndarray
    walls_direct: tuple[np.ndarray, ...]
    walls_indirect: tuple[np.ndarray, ...]
    walls_first_hit: tuple[np.ndarray, ...]
    half_extent: tuple[float, float]
    floor: float
    level: float


def internal_diffuse_reflectance(ior: float, samples: int = 4096) -> float:
    """r_i: the fraction of Lambertian light from under a still surface that the surface
    reflects back down (total internal reflection included)."""
    mu = (np.arange(samples) + 0.5) / samples
    return float(np.sum(fresnel_dielectric(mu, 1.0 / ior) * 2.0 * mu) / samples)


def endless_floor_gain(albedo: float, ior: float) -> float:
    """E / E_0 of a floor of ``albedo`` under an endless still, clear surface: 1 / (1 - a r_i)."""
    return 1.0 / (1.0 - albedo * internal_diffuse_reflectance(ior))


def mean_albedo(material: Material) -> np.ndarray:
    """The material's albedo averaged over its pattern, weighted by area (3,)."""
    base = np.asarray(material.albedo, np.float64)
    pattern = material.pattern
    if pattern is None:
        return base
    second = np.asarray(pattern.second_albedo, np.float64)
    if pattern.kind == "checker":
        return 0.5 * (base + second)
    clear = max(0.0, 1.0 - pattern.grout_width / pattern.tile_size)
    grout = 1.0 - clear * clear
    return base * (1.0 - grout) + second * grout


@dataclass(frozen=True)
class _Patches:
    centre: np.ndarray  # (N, 3)
    normal: np.ndarray  # (N, 3), into the cavity
    area: np.ndarray  # (N,)
    albedo: np.ndarray  # (N, 3)
    emission: np.ndarray  # (N, 3) radiance
    blocks: tuple  # (start, rows, columns) of the floor and the four walls


def _grid(n_rows, n_cols, origin, row_axis, col_axis, row_step, col_step):
    rows, cols = np.meshgrid(np.arange(n_rows) + 0.5, np.arange(n_cols) + 0.5, indexing="ij")
    return (np.asarray(origin, np.float64) + rows[..., None] * row_step * np.asarray(row_axis)
            + cols[..., None] * col_step * np.asarray(col_axis)).reshape(-1, 3)


def _cuts(extent: float, size: float) -> int:
    """Patches of at most ``size`` along ``extent``, and at least two."""
    return max(2, int(np.ceil(extent / size)))


def _patches(scene: Scene, patch_size: float) -> _Patches:
    pool, level = scene.pool, scene.water.level
    hx, hz = 0.5 * pool.size[0], 0.5 * pool.size[1]
    depth = level - pool.floor
    nx, nz, ny = (_cuts(extent, patch_size) for extent in (2.0 * hx, 2.0 * hz, depth))
    dx, dz, dy = 2.0 * hx / nx, 2.0 * hz / nz, depth / ny
    y0 = pool.floor
    parts = [  # (centres, normal, patch area, material, rows, columns)
        (_grid(nz, nx, (-hx, y0, -hz), (0, 0, 1), (1, 0, 0), dz, dx), (0, 1, 0), dx * dz,
         pool.floor_material, nz, nx),
        (_grid(ny, nz, (-hx, y0, -hz), (0, 1, 0), (0, 0, 1), dy, dz), (1, 0, 0), dy * dz,
         pool.wall_material, ny, nz),
        (_grid(ny, nz, (hx, y0, -hz), (0, 1, 0), (0, 0, 1), dy, dz), (-1, 0, 0), dy * dz,
         pool.wall_material, ny, nz),
        (_grid(ny, nx, (-hx, y0, -hz), (0, 1, 0), (1, 0, 0), dy, dx), (0, 0, 1), dy * dx,
         pool.wall_material, ny, nx),
        (_grid(ny, nx, (-hx, y0, hz), (0, 1, 0), (1, 0, 0), dy, dx), (0, 0, -1), dy * dx,
         pool.wall_material, ny, nx),
    ]
    centres, normals, areas, albedos, emissions, blocks, start = [], [], [], [], [], [], 0
    for points, normal, area, material_name, rows, cols in parts:
        material = scene.material(material_name)
        n = len(points)
        centres.append(points)
        normals.append(np.tile(np.asarray(normal, np.float64), (n, 1)))
        areas.append(np.full(n, area))
        albedos.append(np.tile(mean_albedo(material), (n, 1)))
        emissions.append(np.tile(np.asarray(material.emission, np.float64), (n, 1)))
        blocks.append((start, rows, cols))
        start += n
    return _Patches(np.concatenate(centres), np.concatenate(normals), np.concatenate(areas),
                    np.concatenate(albedos), np.concatenate(emissions), tuple(blocks))


def _form_factors(points, normals, sources, source_normals, source_areas, soften=1.0):
    """(N, M): the irradiance at each point per unit exitance of each source patch,
    cos cos A / (pi r^2 + soften A). With ``soften`` = 1 that is what a point gets from a
    coaxial disk of the same area, A / (pi r^2 + A) at normal incidence, which keeps
    neighbouring patches finite; 0 is the point kernel (for small sources that are never
    neighbours). Also returns the path lengths and the vectors to the sources."""
    r = sources[None, :, :] - points[:, None, :]
    dist2 = np.sum(r * r, axis=-1)
    dist = np.sqrt(np.maximum(dist2, 1e-30))
    cos_p = np.sum(r * normals[:, None, :], axis=-1) / dist
    cos_s = -np.sum(r * source_normals[None, :, :], axis=-1) / dist
    visible = (cos_p > 0.0) & (cos_s > 0.0)
    denominator = np.maximum(np.pi * dist2 + soften * source_areas[None, :],
                             source_areas[None, :])
    factor = np.where(visible, cos_p * cos_s * source_areas[None, :] / denominator, 0.0)
    return factor, dist, r


def _sun_direct(scene: Scene, patches: _Patches) -> np.ndarray:
    """(N, 3): the sun's irradiance through the still surface at the patch centres."""
    sun, water, pool = scene.sun, scene.water, scene.pool
    s = np.asarray(sun.direction, np.float64)
    s = s / np.linalg.norm(s)
    if s[1] <= 0.0:
        return np.zeros((len(patches.area), 3))
    eta = water.ior
    cos_air = s[1]
    sin_t = np.sqrt(max(0.0, 1.0 - cos_air**2)) / eta
    cos_t = np.sqrt(1.0 - sin_t**2)
    horizontal = s[[0, 2]] / max(np.linalg.norm(s[[0, 2]]), 1e-30)
    up = np.array([sin_t * horizontal[0], cos_t, sin_t * horizontal[1]])  # towards the entry
    transmitted = (1.0 - fresnel_dielectric(cos_air, eta)) * cos_air / cos_t
    p = patches.centre
    length = (water.level - p[:, 1]) / cos_t
    entry = p + length[:, None] * up
    hx, hz = 0.5 * pool.size[0], 0.5 * pool.size[1]
    lit = (np.abs(entry[:, 0]) <= hx) & (np.abs(entry[:, 2]) <= hz)
    above = max(0.0, pool.rim - water.level)
    top = entry + (above / cos_air) * s
    lit &= (np.abs(top[:, 0]) <= hx) & (np.abs(top[:, 2]) <= hz)
    facing = np.maximum(patches.normal @ up, 0.0)
    sigma = np.asarray(water.absorption, np.float64)
    return (np.asarray(sun.irradiance, np.float64)[None, :] * transmitted
            * (facing * lit)[:, None] * np.exp(-sigma[None, :] * length[:, None]))


def _sky_through_surface(scene: Scene, patches: _Patches, lid_step: float) -> np.ndarray:
    """(N, 3): the sky's irradiance through the still surface at the patch centres."""
    pool, water = scene.pool, scene.water
    hx, hz = 0.5 * pool.size[0], 0.5 * pool.size[1]
    nx, nz = (_cuts(2.0 * h, lid_step) for h in (hx, hz))
    lid = _grid(nz, nx, (-hx, water.level, -hz), (0, 0, 1), (1, 0, 0), 2 * hz / nz, 2 * hx / nx)
    area = np.full(len(lid), 4.0 * hx * hz / len(lid))
    down = np.tile([0.0, -1.0, 0.0], (len(lid), 1))
    sky = np.asarray(scene.sky.radiance, np.float64)
    sigma = np.asarray(water.absorption, np.float64)
    total = np.zeros((len(patches.area), 3))
    for chunk in np.array_split(np.arange(len(patches.area)), max(1, len(patches.area) // 256)):
        factor, dist, r = _form_factors(patches.centre[chunk], patches.normal[chunk], lid, down,
                                        area, soften=0.0)
        cos_lid = np.abs(r[..., 1]) / dist
        # radiance under the surface: n^2 (1 - F) L_sky inside the critical cone, 0 outside
        weight = factor * (1.0 - fresnel_dielectric(cos_lid, 1.0 / water.ior)) * water.ior**2
        total[chunk] = np.pi * np.einsum("nm,nmc->nc", weight,
                                         np.exp(-sigma[None, None, :] * dist[..., None])) * sky
    return total


def _transfer(scene: Scene, patches: _Patches) -> np.ndarray:
    """(3, N, N): irradiance at patch i per unit exitance of patch j, directly and by one
    mirror reflection at the still surface, with absorption along the way."""
    water = scene.water
    sigma = np.asarray(water.absorption, np.float64)
    p, n, a = patches.centre, patches.normal, patches.area
    direct, dist, _ = _form_factors(p, n, p, n, a)
    image = p.copy()
    image[:, 1] = 2.0 * water.level - image[:, 1]
    image_normal = n * np.array([1.0, -1.0, 1.0])
    mirrored, image_dist, r = _form_factors(p, n, image, image_normal, a)
    mirrored *= fresnel_dielectric(np.abs(r[..., 1]) / np.maximum(image_dist, 1e-30),
                                   1.0 / water.ior)
    return np.stack([direct * np.exp(-s * dist) + mirrored * np.exp(-s * image_dist)
                     for s in sigma])


def patch_size_for(scene: Scene, patch_size: float | None = None) -> float:
    """Half the water's depth (or ``patch_size``), grown until the floor and walls take at
    most ``MAX_PATCHES`` patches: the dense solve stays bounded for a large, shallow pool."""
    pool = scene.pool
    depth = scene.water.level - pool.floor
    if depth <= 0.0:
        raise ValueError("no water in the pool: nothing is trapped")
    size = 0.5 * depth if patch_size is None else float(patch_size)
    while True:
        nx, nz, ny = (_cuts(extent, size) for extent in (pool.size[0], pool.size[1], depth))
        if nx * nz + 2 * (nx + nz) * ny <= MAX_PATCHES:
            return size
        size *= 1.1


def trapped_light(scene: Scene, patch_size: float | None = None) -> TrappedLight:
    """Solve the pool's cavity under the still surface (see the module's text)."""
    pool, water = scene.pool, scene.water
    hx, hz = 0.5 * pool.size[0], 0.5 * pool.size[1]
    patch_size = patch_size_for(scene, patch_size)
    patches = _patches(scene, patch_size)
    direct = _sun_direct(scene, patches)
    first_hit = direct + _sky_through_surface(scene, patches, 0.5 * patch_size)
    transfer = _transfer(scene, patches)
    total = np.empty_like(first_hit)
    identity = np.eye(len(patches.area))
    for c in range(3):
        # E = E0 + K (a E + pi L_e)  ->  (I - K diag(a)) E = E0 + K pi L_e
        k = transfer[c]
        rhs = first_hit[:, c] + k @ (np.pi * patches.emission[:, c])
        total[:, c] = np.linalg.solve(identity - k * patches.albedo[None, :, c], rhs)
    indirect = total - direct

    def block(values, i):
        start, rows, cols = patches.blocks[i]
        return values[start:start + rows * cols].reshape(rows, cols, 3)

    return TrappedLight(block(direct, 0), block(indirect, 0), block(first_hit, 0),
                        tuple(block(direct, i) for i in range(1, 5)),
                        tuple(block(indirect, i) for i in range(1, 5)),
                        tuple(block(first_hit, i) for i in range(1, 5)),
                        (hx, hz), pool.floor, water.level)
