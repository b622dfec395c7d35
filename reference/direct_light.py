"""Direct sunlight on every receiver texel (no specular interaction), for the hybrid view.

Each part's texel grid is rasterised in its own (u, v) space: a texel centre inside a triangle
gets the barycentric position and (shading) normal of that point. Its direct irradiance,
relative to the sun's, is the mean over ``rays`` directions sampled uniformly on the sun's
disk of max(0, n . omega) * V, over the disk's mean cosine (``scene.optics``), where V is a
shadow ray against the full scene *with* the water: the dielectric surface blocks it, so points
under water get nothing here (their sunlight comes from the light tracer), and no sun path is
counted twice.
Example::

    rel = direct_irradiance(scene, tracer, part, grid, rays=4)     # (h, w) E_direct / E_sun
"""

from __future__ import annotations

import math

import drjit as dr  # imported after reference.backend.activate()
import mitsuba as mi
import numpy as np

from reference.arrays import floats
from reference.mitsuba_scene import Handles
from reference.parts import Part, TexelGrid
from scene.model import Scene
from scene.optics import sun_disk_mean_cosine


def texel_surface(part: Part, grid: TexelGrid, jitter: np.ndarray | None = None):
    """World positions, normals and geometric normals (h, w, 3) of the texel centres (plus
    ``jitter`` in texels), and the mask of texels that lie on the part."""
    h, w = grid.height, grid.width
    ju, jv = (0.0, 0.0) if jitter is None else jitter
    u = (np.arange(w) + 0.5 + ju) / w
    v = (np.arange(h) + 0.5 + jv) / h
    uu, vv = np.meshgrid(u, v)
    position = np.zeros((h, w, 3))
    normal = np.zeros((h, w, 3))
    geo = np.zeros((h, w, 3))
    covered = np.zeros((h, w), bool)
    uv = part.normalised_uvs()
    for tri in part.faces:
        a, b, c = uv[tri]
        lo, hi = np.minimum(np.minimum(a, b), c), np.maximum(np.maximum(a, b), c)
        c0, c1 = max(int(lo[0] * w - 1), 0), min(int(hi[0] * w + 2), w)
        r0, r1 = max(int(lo[1] * h - 1), 0), min(int(hi[1] * h + 2), h)
        if c0 >= c1 or r0 >= r1:
            continue
        pu, pv = uu[r0:r1, c0:c1], vv[r0:r1, c0:c1]
        det = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1])
        if abs(det) < 1e-14:
            continue
        l0 = ((b[1] - c[1]) * (pu - c[0]) + (c[0] - b[0]) * (pv - c[1])) / det
        l1 = ((c[1] - a[1]) * (pu - c[0]) + (a[0] - c[0]) * (pv - c[1])) / det
        l2 = 1.0 - l0 - l1
        inside = (l0 >= -1e-9) & (l1 >= -1e-9) & (l2 >= -1e-9) & ~covered[r0:r1, c0:c1]
        if not inside.any():
            continue
        bary = np.stack([l0, l1, l2], -1)[inside]
        p3 = part.positions[tri]
        n3 = part.normals[tri]
        sub = (slice(r0, r1), slice(c0, c1))
        position[sub][inside] = bary @ p3
        n = bary @ n3
        normal[sub][inside] = n / np.linalg.norm(n, axis=-1, keepdims=True)
        g = np.cross(p3[1] - p3[0], p3[2] - p3[0])
        g = g / max(np.linalg.norm(g), 1e-30)
        geo[sub][inside] = g if np.dot(g, n3.mean(0)) >= 0 else -g
        covered[sub] |= inside
    return position, normal, geo, covered


def direct_irradiance(scene: Scene, tracer: Handles, part: Part, grid: TexelGrid, *,
                      rays: int = 4, seed: int = 0) -> np.ndarray:
    """E_direct / E_sun (h, w) on the part's texels (0 off the part)."""
    return direct_irradiance_halves(scene, tracer, part, grid, rays=rays, seed=seed,
                                    halves=1)[0]


def direct_irradiance_halves(scene: Scene, tracer: Handles, part: Part, grid: TexelGrid, *,
                             rays: int, seed: int, halves: int = 2) -> list[np.ndarray]:
    """``halves`` independent estimates of E_direct / E_sun (h, w), ``rays`` each."""
    sun = np.asarray(scene.sun.direction, np.float64)
    frame = mi.Frame3f(mi.Vector3f(*[float(c) for c in sun]))
    cos_cut = float(math.cos(scene.sun.angular_radius))
    sampler = mi.load_dict({"type": "independent"})
    totals = [np.zeros((grid.height, grid.width)) for _ in range(halves)]
    if np.max(part.normals @ sun) <= -math.sin(scene.sun.angular_radius):
        # turned away from every direction of the disk (the bottom of the pool's block, a
        # wall that faces away from the sun): max(0, n . omega) is 0 for every ray: E = 0
        return totals
    position, normal, geo, covered = texel_surface(part, grid)
    flat = covered.ravel()
    if not flat.any():
        return totals
    p, n, g = (a.reshape(-1, 3)[flat] for a in (position, normal, geo))
    offset = p + g * (1e-4 * (1.0 + np.abs(p).max(-1, keepdims=True)))
    origin = mi.Point3f(*[floats(offset[:, i]) for i in range(3)])
    shading = mi.Vector3f(*[floats(n[:, i]) for i in range(3)])
    geometric = mi.Vector3f(*[floats(g[:, i]) for i in range(3)])
    for half, total in enumerate(totals):
        lit_sum = dr.zeros(mi.Float, len(p))  # sum over the rays of max(0, n . omega) V
        for k in range(rays):
            key = ((seed * halves + half) * 613 + k * 31 + 1) % 2**32
            sampler.seed(dr.opaque(mi.UInt32, key), len(p))
            omega = frame.to_world(mi.warp.square_to_uniform_cone(sampler.next_2d(), cos_cut))
            cos = dr.dot(shading, omega)
            lit = (cos > 0.0) & (dr.dot(geometric, omega) > 0.0)
            blocked = tracer.scene.ray_test(mi.Ray3f(origin, omega), lit)
            lit_sum += dr.select(lit & ~blocked, cos, 0.0)
            dr.eval(lit_sum)  # one kernel per ray: the sampling, the shadow ray, the sum
        value = np.zeros(flat.shape)
        value[flat] = np.asarray(lit_sum, np.float64)
        total += value.reshape(total.shape)
    return [t / (rays * sun_disk_mean_cosine(scene.sun.angular_radius)) for t in totals]
