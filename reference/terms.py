"""Per-pixel decomposed terms and AOVs of the reference, at pixel centres (Dr.Jit + numpy).

For each pixel the camera ray through its centre (Mitsuba's own sensor, so pixels land where
the view's do) is intersected with the full scene (first visible surface: ``position``,
``normal`` (shading normal; the water's are the analytic ones), ``depth`` (distance, m),
``shape_id``, ``water_mask``) and with the solids alone (the straight ray that ignores the
water: ``solid_mask``, ``caustic_mask``, ``caustics``, ``shadows``). On water pixels:

- ``fresnel``: exact unpolarized R(view . normal) from ``scene.optics.fresnel_dielectric``;
- ``reflection``: radiance along the exact mirror direction (``reference.water_path``
  samples, plus the sun's disk radiance where that ray escapes towards it);
- ``refraction``: radiance arriving from below along the exact Snell direction, *before*
  absorption: the path tracer's attenuated estimate divided by T (below);
- ``refraction_exiting``: what reaches the camera through the surface per unit (1 - R):
  T * L / eta^2 (the radiance scaling of crossing into the thinner medium);
- ``absorption``: T = exp(-sigma_a l), l the length of the refracted ray to its first hit.

Stochastic terms are estimated as two independent halves; each comes back with its
half-difference so noise can be reported. Example::

    out = pixel_terms(scene, hybrid, solids, parts, grids, caustics, size, spp=16, seed=0)
    out["fresnel"].shape       # (h, w)
"""

from __future__ import annotations

import math

import drjit as dr  # imported after reference.backend.activate()
import mitsuba as mi
import numpy as np

from reference.arrays import bools, floats, uints
from reference.dielectric import interface
from reference.light_tracer import CausticResult
from reference.mitsuba_scene import Handles
from reference.parts import Part, TexelGrid
from reference.water_path import WaterPathIntegrator, shape_key
from scene.model import Scene
from scene.optics import (
    beer_lambert,
    fresnel_dielectric,
    reflect,
    refract,
    sun_disk_radiance,
)
from scene.waves import surface_height

MAX_LANES = 1 << 21  # rays per path-tracing call


def to_np(v) -> np.ndarray:
    """A Dr.Jit 3-vector or colour -> (n, 3) float64; a scalar array -> (n,)."""
    if hasattr(v, "x"):
        return np.stack([np.asarray(v.x), np.asarray(v.y), np.asarray(v.z)], -1).astype(float)
    return np.asarray(v, np.float64)


def vec3(a: np.ndarray):
    return mi.Vector3f(floats(a[:, 0]), floats(a[:, 1]), floats(a[:, 2]))


def pixel_rays(sensor, size: tuple[int, int]):
    """Camera rays through every pixel centre, row-major from the top-left pixel."""
    w, h = size
    idx = dr.arange(mi.UInt32, w * h)
    x, y = idx % w, idx // w
    pos = mi.Point2f((mi.Float(x) + 0.5) / w, (mi.Float(y) + 0.5) / h)
    ray, _ = sensor.sample_ray(0.0, 0.5, pos, mi.Point2f(0.5, 0.5))
    return mi.Ray3f(ray)


def shape_index(handles: Handles, names: list[str], si) -> np.ndarray:
    """Part index of every hit, len(names) for water, -1 for no hit."""
    ids = np.asarray(dr.reinterpret_array(mi.UInt32, si.shape), np.int64)
    lookup = {shape_key(handles.parts[n]): i for i, n in enumerate(names)}
    if handles.water is not None:
        lookup[shape_key(handles.water)] = len(names)
    table = -np.ones(max(max(lookup), int(ids.max(initial=0))) + 1, np.int64)
    for key, value in lookup.items():
        table[key] = value
    out = table[ids]
    out[~np.asarray(si.is_valid())] = -1
    return out


def estimate_radiance(handles: Handles, integrator: WaterPathIntegrator, rays, in_water: bool,
                      active: np.ndarray, spp: int, seed: int,
                      use_half=None) -> tuple[np.ndarray, np.ndarray, int]:
    """Mean radiance (n, 3) along ``rays`` (starting in the air or in the water) in two
    halves; (mean, half difference, non-finite samples).

    ``use_half(k)`` is called before the samples of half k (it swaps in that half's caustic
    emission, so the half difference holds the photon noise too)."""
    sampler = mi.load_dict({"type": "independent"})
    n = len(active)
    # only the active rays (the water pixels) get lanes: the others would cost a lane each
    lanes = np.flatnonzero(active).astype(np.uint32)
    k = len(lanes)
    halves = [np.zeros((k, 3)), np.zeros((k, 3))]
    per_half = max(1, spp // 2)
    chunk = max(1, min(per_half, MAX_LANES // max(k, 1)))
    bad = 0
    call = 0
    for half in range(2):
        if use_half is not None:
            use_half(half)
        done = 0
        while done < per_half and k > 0:
            m = min(chunk, per_half - done)
            # k opaque: one kernel for every call, whatever its number of lanes
            index = dr.gather(mi.UInt32, uints(lanes),
                              dr.arange(mi.UInt32, k * m) % dr.opaque(mi.UInt32, k))
            tiled = mi.Ray3f(dr.gather(mi.Point3f, rays.o, index),
                             dr.gather(mi.Vector3f, rays.d, index))
            sampler.seed(dr.opaque(mi.UInt32, (seed * 7919 + call * 104729 + 17) % 2**32), k * m)
            value = integrator.radiance(handles.scene, sampler, tiled, in_water, True)
            dr.eval(value)  # one kernel for all three channels
            value = to_np(value).reshape(m, k, 3)
            finite = np.isfinite(value).all(-1)
            bad += int((~finite).sum())
            halves[half] += np.where(finite[..., None], value, 0.0).sum(0)
            done += m
            call += 1
    a, b = np.zeros((n, 3)), np.zeros((n, 3))
    a[lanes], b[lanes] = halves[0] / per_half, halves[1] / per_half
    return (a + b) / 2.0, np.abs(a - b) / 2.0, bad


def pixel_terms(scene: Scene, hybrid: Handles, solids: Handles, parts: list[Part],
                grids: dict[str, TexelGrid], caustics: CausticResult, size: tuple[int, int],
                *, spp: int, shadow_rays: int, max_depth: int, seed: int,
                use_half=None) -> dict[str, np.ndarray]:
    w, h = size
    names = [p.name for p in parts]
    out: dict[str, np.ndarray] = {}
    noise: dict[str, np.ndarray] = {}
    rays = pixel_rays(hybrid.scene.sensors()[0], size)
    ray_d = to_np(rays.d)
    si = hybrid.scene.ray_intersect(rays)
    dr.eval(si)
    hit = np.asarray(si.is_valid())
    sid = shape_index(hybrid, names, si)
    water = sid == len(names)
    position = np.where(hit[:, None], to_np(si.p), 0.0)
    normal = np.where(hit[:, None], to_np(si.sh_frame.n), 0.0)
    out.update(position=position, normal=normal, water_mask=water.astype(float),
               depth=np.where(hit, np.asarray(si.t), np.inf), shape_id=sid.astype(float))
    out["depth"] = np.where(hit, out["depth"], 0.0)

    ior = scene.water.ior
    view = -ray_d
    cos_v = np.clip(np.sum(view * normal, -1), 0.0, 1.0)
    out["fresnel"] = np.where(water, fresnel_dielectric(cos_v, ior), 0.0)
    safe_n = np.where(water[:, None], normal, np.array([0.0, 1.0, 0.0]))
    mirror = reflect(ray_d, safe_n)
    refracted, _ = refract(ray_d, safe_n, ior)

    refl_rays = si.spawn_ray(vec3(mirror))
    paths = WaterPathIntegrator(hybrid.water, scene.water, max_depth=max_depth,
                                split_first=False)
    # a mirror ray that meets nothing sees the sky in every sample: one sample per half
    # gives it exactly; only the others are path traced with ``spp`` samples
    escapes = ~np.asarray(hybrid.scene.ray_test(refl_rays, bools(water)))
    refl_l, refl_noise, bad1 = estimate_radiance(hybrid, paths, refl_rays, False,
                                                 water & ~escapes, spp, seed, use_half)
    sky_l = estimate_radiance(hybrid, paths, refl_rays, False, water & escapes, 2, seed + 2,
                              use_half)[0]
    refl_l = np.where((water & escapes)[:, None], sky_l, refl_l)
    refl_l += water[:, None] * sun_disk(scene, hybrid, refl_rays, mirror)
    out["reflection"] = np.where(water[:, None], refl_l, 0.0)
    noise["reflection"] = refl_noise

    refr_rays = si.spawn_ray(vec3(refracted))
    first = hybrid.scene.ray_intersect(refr_rays)
    dr.eval(first.t, first.shape)
    reached = np.asarray(first.is_valid()) & water
    length = np.where(reached, np.asarray(first.t), 0.0)
    transmittance = beer_lambert(scene.water.absorption, length)
    transmittance = np.where(reached[:, None], transmittance, 0.0)
    att_l, att_noise, bad2 = estimate_radiance(hybrid, paths, refr_rays, True, water, spp,
                                               seed + 1, use_half)
    safe_t = np.where(transmittance > 1e-12, transmittance, 1.0)
    out["refraction"] = np.where(transmittance > 1e-12, att_l / safe_t, 0.0)
    noise["refraction"] = np.where(transmittance > 1e-12, att_noise / safe_t, 0.0)
    out["refraction_exiting"] = att_l / ior**2
    noise["refraction_exiting"] = att_noise / ior**2
    out["absorption"] = transmittance

    ssi = solids.scene.ray_intersect(rays)
    dr.eval(ssi)
    solid = np.asarray(ssi.is_valid())
    spid = shape_index(solids, names, ssi)
    sp = to_np(ssi.p)
    pool = scene.pool
    inside = (np.abs(sp[:, 0]) <= pool.size[0] / 2) & (np.abs(sp[:, 2]) <= pool.size[1] / 2)
    under = solid & inside & (sp[:, 1] < surface_height(scene.water, sp[:, 0], sp[:, 2]))
    out["solid_mask"] = solid.astype(float)
    out["caustic_mask"] = under.astype(float)
    uv = np.stack([np.asarray(ssi.uv.x), np.asarray(ssi.uv.y)], -1).astype(np.float64)
    caustic = np.zeros(len(solid))
    caustic_a, caustic_b = np.zeros(len(solid)), np.zeros(len(solid))
    for i, name in enumerate(names):
        sel = under & (spid == i)
        if sel.any():
            grid = grids[name]
            caustic[sel] = grid.sample_bilinear(caustics.relative[name], uv[sel]).mean(-1)
            caustic_a[sel] = grid.sample_bilinear(caustics.halves[0][name], uv[sel]).mean(-1)
            caustic_b[sel] = grid.sample_bilinear(caustics.halves[1][name], uv[sel]).mean(-1)
    out["caustics"] = caustic
    noise["caustics"] = np.abs(caustic_a - caustic_b) / 2.0
    out["shadows"], noise["shadows"] = sun_visibility(scene, solids, ssi, solid, shadow_rays,
                                                      seed)
    out["non_finite_samples"] = np.array([bad1 + bad2], float)
    images = {k: v.reshape(h, w, *v.shape[1:]) for k, v in out.items()
              if k != "non_finite_samples"}
    images["non_finite_samples"] = out["non_finite_samples"]
    return images | {f"{k}.noise": v.reshape(h, w, *v.shape[1:]) for k, v in noise.items()}


def sun_disk(scene: Scene, handles: Handles, rays, directions: np.ndarray) -> np.ndarray:
    """Sun radiance (n, 3) for rays that escape the scene inside the sun's disk."""
    escaped = ~np.asarray(handles.scene.ray_test(rays))
    sun = np.asarray(scene.sun.direction)
    alpha = scene.sun.angular_radius
    inside = escaped & (directions @ sun >= math.cos(alpha))
    radiance = sun_disk_radiance(scene.sun.irradiance, alpha)
    return inside[:, None] * radiance[None, :]


def sun_visibility(scene: Scene, solids: Handles, si, solid: np.ndarray, rays_per_pixel: int,
                   seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Fraction of the sun's disk visible from the straight-ray solid point (water ignored);
    0 where the surface faces away from the sun. Returns (visibility, half difference)."""
    n = len(solid)
    sampler = mi.load_dict({"type": "independent"})
    frame = mi.Frame3f(mi.Vector3f(*[float(c) for c in scene.sun.direction]))
    cos_cut = float(math.cos(scene.sun.angular_radius))
    faces_sun = solid & (to_np(si.n) @ np.asarray(scene.sun.direction) > 0.0)
    mask = bools(faces_sun)
    per_half = max(1, rays_per_pixel // 2)
    halves = [np.zeros(n), np.zeros(n)]
    for k in range(2 * per_half):
        sampler.seed(dr.opaque(mi.UInt32, (seed * 31 + k * 7 + 3) % 2**32), n)
        omega = frame.to_world(mi.warp.square_to_uniform_cone(sampler.next_2d(), cos_cut))
        blocked = np.asarray(solids.scene.ray_test(si.spawn_ray(omega), mask))
        halves[k % 2] += faces_sun & ~blocked
    a, b = halves[0] / per_half, halves[1] / per_half
    return (a + b) / 2.0, np.abs(a - b) / 2.0


def glint_image(scene: Scene, hybrid: Handles, size: tuple[int, int], *, spp: int,
                seed: int) -> np.ndarray:
    """The sun seen in the water's mirror (camera -> water -> sun disk), box-filtered over each
    pixel: R * L_sun where the mirrored ray escapes inside the sun's disk; (h, w, 3)."""
    w, h = size
    n = w * h
    sensor = hybrid.scene.sensors()[0]
    sampler = mi.load_dict({"type": "independent"})
    water_key = shape_key(hybrid.water)
    sun = mi.Vector3f(*[float(c) for c in scene.sun.direction])
    cos_alpha = float(math.cos(scene.sun.angular_radius))
    ior = float(scene.water.ior)
    total = np.zeros(n)
    chunk = max(1, min(spp, MAX_LANES // n))
    done = 0
    while done < spp:
        m = min(chunk, spp - done)
        idx = dr.arange(mi.UInt32, n * m)
        pixel = idx % n
        sampler.seed(dr.opaque(mi.UInt32, (seed * 131 + done * 977 + 5) % 2**32), n * m)
        jitter = sampler.next_2d()
        pos = mi.Point2f((mi.Float(pixel % w) + jitter.x) / w,
                         (mi.Float(pixel // w) + jitter.y) / h)
        ray, _ = sensor.sample_ray(0.0, 0.5, pos, mi.Point2f(0.5, 0.5))
        si = hybrid.scene.ray_intersect(mi.Ray3f(ray))
        face = interface(ray.d, si.sh_frame.n, ior)
        water = si.is_valid() & (dr.reinterpret_array(mi.UInt32, si.shape) == water_key)
        towards = water & face.entering & (dr.dot(face.reflected, sun) >= cos_alpha)
        escaped = towards & ~hybrid.scene.ray_test(si.spawn_ray(face.reflected), towards)
        value = np.asarray(dr.select(escaped, face.fresnel, 0.0), np.float64)
        total += value.reshape(m, n).sum(0)
        done += m
    alpha = scene.sun.angular_radius
    radiance = sun_disk_radiance(scene.sun.irradiance, alpha)
    return (total / spp).reshape(h, w, 1) * radiance
