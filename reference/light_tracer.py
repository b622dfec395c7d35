"""Light-traced sun irradiance through the water onto every diffuse receiver (Dr.Jit).

Sun directions are sampled uniformly over the sun's disk (cone of half-angle
``sun.angular_radius``), and each photon is born where that light meets the water surface
(``reference.photon_kernel``: uniform over the surface's horizontal projection, in spatial
order, carrying the flux E_sun (omega . n) / n_y * area / N of its piece of surface, zero where
a shadow ray finds the sun hidden). Sunlight that reaches a receiver without meeting the water
is direct sunlight, which ``reference.direct_light`` handles. At the water the photon is
reflected with the exact unpolarized Fresnel probability R and refracted otherwise (up to
``max_bounces`` specular interactions, total internal reflection included); inside the water its
weight is multiplied by exp(-sigma_a t) per segment. At the first diffuse receiver it is
accumulated in that receiver's texel grid, divided by the surface area of a texel (the uv
Jacobian of Mitsuba's mesh parametrisation, per face, so spheres are exact too); each photon
deposits at most once, (texel, weight), scatter-added at the end of the same kernel (float32
atomics: a texel gets a few thousand deposits, far below float32's resolution of 1e-7).
Every photon's energy ends in one tally: deposited under water, deposited in air, absorbed,
escaped (to the sky), truncated.

The water is the same triangle mesh the renders use (``Quality.water_resolution`` quads per
side, 1024 in ``standard``: four times finer than the real-time grid's default 256), with its
analytic vertex normals interpolated; the tracer walks its grid (``reference.heightfield``)
instead of asking Embree, and asks Embree only about the receivers. One kernel per batch of 4 M
photons does everything (births, one receiver query, Fresnel, the grid walks, skipped for most
rays; the deposits and the tallies), so nothing per photon goes through memory.

Photons alternate between two independent halves (even and odd batches) so that every texel has
a noise estimate: ``E = (A + B) / 2``, ``sigma(E) ~ |A - B| / 2``. Irradiance is returned relative
to the sun's perpendicular irradiance per channel, E / E_sun. Example::

    result = trace_caustics(scene, handles, parts, grids, photons=2**24, seed=0)
    result.relative["floor"]          # (h, w, 3) E / E_sun
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import drjit as dr  # imported after reference.backend.activate() (it sets DRJIT_LIBLLVM_PATH)
import mitsuba as mi
import numpy as np

from reference.mitsuba_scene import Handles
from reference.parts import Part, TexelGrid
from reference.photon_kernel import Tables, spatial_starts, trace_batch
from scene.model import Scene
from scene.optics import sun_disk_mean_cosine

TALLIES = ("incident", "deposited_water", "deposited_air", "absorbed", "escaped", "truncated")


@dataclass
class CausticResult:
    relative: dict[str, np.ndarray]  # part -> (h, w, 3) E / E_sun, both halves averaged
    halves: tuple[dict[str, np.ndarray], dict[str, np.ndarray]]
    tallies: dict[str, list[float]]  # name -> RGB flux (W-like), mean of the two halves
    photons: int
    seconds: float
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def paths_per_second(self) -> float:
        return self.photons / max(self.seconds, 1e-9)

    def noise(self, name: str) -> np.ndarray:
        a, b = self.halves[0][name], self.halves[1][name]
        return np.abs(a - b) / 2.0


def trace_caustics(scene: Scene, handles: Handles, parts: list[Part],
                   grids: dict[str, TexelGrid], *, photons: int, seed: int = 0,
                   batch: int = 1 << 22, max_bounces: int = 8) -> CausticResult:
    start = time.perf_counter()
    names = [p.name for p in parts]
    sizes = np.array([grids[n].width * grids[n].height for n in names], np.int64)
    offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
    total = int(sizes.sum())
    buffers = [dr.zeros(mi.Float, 3 * total) for _ in range(2)]
    tallies = {name: np.zeros(3) for name in TALLIES}

    tables = Tables.build(handles, grids, names, scene.sun.direction, scene.sun.angular_radius)
    sun_dir = mi.Vector3f(*[float(c) for c in scene.sun.direction])
    frame = mi.Frame3f(sun_dir)
    cos_cut = float(np.cos(scene.sun.angular_radius))
    # E_sun is the disk's perpendicular irradiance: a uniform-radiance disk sampled uniformly
    e_sun = mi.Color3f(*[float(c) / sun_disk_mean_cosine(scene.sun.angular_radius)
                         for c in scene.sun.irradiance])
    sigma = mi.Color3f(*[float(c) for c in scene.water.absorption])
    ior = float(scene.water.ior)
    n_batches = max(2, int(np.ceil(photons / batch)))
    n_batches += n_batches % 2
    per_batch = int(np.ceil(photons / n_batches))
    per_half = per_batch * n_batches // 2
    sampler = mi.load_dict({"type": "independent"})

    for k in range(n_batches):
        rng = np.random.default_rng([seed % 2**32, k])
        cells = spatial_starts(rng, per_batch)
        sampler.seed(dr.opaque(mi.UInt32, (seed * 1_000_003 + k) % 2**32), per_batch)
        local = mi.warp.square_to_uniform_cone(sampler.next_2d(), cos_cut)
        omega = frame.to_world(local)
        out = trace_batch(sampler, omega, cells, tables, e_sun * (tables.area / per_half),
                          sigma, ior, max_bounces)
        _accumulate(out, buffers[k % 2], tallies)
    seconds = time.perf_counter() - start
    ratio_rgb = np.where(np.asarray(scene.sun.irradiance) > 0, np.asarray(scene.sun.irradiance),
                         1.0)
    halves = []
    for b in buffers:
        flat = np.asarray(b, np.float64).reshape(3, total).T / ratio_rgb
        maps = {}
        for i, name in enumerate(names):
            g = grids[name]
            maps[name] = flat[offsets[i]:offsets[i] + sizes[i]].reshape(g.height, g.width, 3)
        halves.append(maps)
    relative = {n: (halves[0][n] + halves[1][n]) / 2.0 for n in names}
    return CausticResult(relative, (halves[0], halves[1]),
                         {k: [float(x) / 2.0 for x in v] for k, v in tallies.items()},
                         per_batch * n_batches, seconds)


def _accumulate(out, buffer, tallies: dict[str, np.ndarray]) -> None:
    """Add one batch's deposits to the texel buffer and its flux to the tallies, in the
    tracing kernel itself: nothing per photon is written to memory. The tallies are summed
    per thread in float64 (``ReduceMode.Expand``: each thread its own copy, no atomics), so a
    batch of millions of small fluxes keeps its precision."""
    *fluxes, dep_index, dep_value = out
    total = dr.width(buffer) // 3
    deposit = dr.max(dep_value) > 0.0
    for channel, values in enumerate((dep_value.x, dep_value.y, dep_value.z)):
        dr.scatter_reduce(dr.ReduceOp.Add, buffer, values, dep_index + channel * total, deposit)
    sums = dr.zeros(mi.Float64, 3 * len(TALLIES))
    for i, tally in enumerate(fluxes):
        for channel, values in enumerate((tally.x, tally.y, tally.z)):
            dr.scatter_reduce(dr.ReduceOp.Add, sums, mi.Float64(values),
                              mi.UInt32(3 * i + channel), mode=dr.ReduceMode.Expand)
    dr.eval(buffer, sums)  # one kernel: the photons, their deposits and the tallies
    dr.sync_thread()  # waiting here keeps every core on the kernel until it is done
    flat = np.asarray(sums, np.float64).reshape(len(TALLIES), 3)
    for name, value in zip(TALLIES, flat):
        tallies[name] += value
