"""Light-traced sun irradiance through the water onto every diffuse receiver (Dr.Jit).

Sun rays are sampled uniformly over the sun's disk (cone of half-angle ``sun.angular_radius``)
and uniformly over a horizontal rectangle just above the highest wave, covering the pool (with
a margin for slanted rays); the origins are i.i.d. but issued in spatial order
(``reference.photon_kernel``), which makes the closest-hit queries coherent. Only rays whose
first hit is the water surface are kept: everything else is direct sunlight, which
``reference.direct_light`` handles. Each photon carries the flux
E_sun * cos(theta_sun) * area / N (RGB). At the water the photon is reflected with the exact
unpolarized Fresnel probability R and refracted otherwise (up to ``max_bounces`` specular
interactions, total internal reflection included); inside the water its weight is multiplied by
exp(-sigma_a t) per segment. At the first diffuse receiver it is accumulated in that receiver's
texel grid, divided by the surface area of a texel (the uv Jacobian of Mitsuba's mesh
parametrisation, per face, so spheres are exact too); each photon deposits at most once, so
the kernel returns (texel, weight) per photon and ``np.bincount`` sums them in float64 (faster
here than ``dr.scatter_reduce`` atomics on the LLVM back end). Every photon's energy ends in one
tally: deposited under water, deposited in air, absorbed, escaped (to the sky), truncated.

The water is the same triangle mesh the renders use (``Quality.water_resolution`` quads per
side, 1024 in ``standard``: four times finer than the real-time grid's default 256), with its
analytic vertex normals interpolated; the tracer walks its grid (``reference.heightfield``)
instead of asking Embree, and asks Embree only about the receivers. Where the time goes on two
cores (2 M photons per batch, ~0.4 s): the symbolic loop's kernel (grid walks, one or two
receiver queries, Fresnel) ~90 %, the float64 ``np.bincount`` and the transfer ~10 %.

Photons alternate between two independent halves (even and odd batches) so that every texel has
a noise estimate: ``E = (A + B) / 2``, ``sigma(E) ~ |A - B| / 2``. Irradiance is returned relative
to the sun's perpendicular irradiance per channel, E / E_sun. Example::

    result = trace_caustics(scene, handles, parts, grids, photons=2**24, seed=0)
    result.relative["floor"]          # (h, w, 3) E / E_sun
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import drjit as dr  # imported after reference.variant.activate() (it sets DRJIT_LIBLLVM_PATH)
import mitsuba as mi
import numpy as np

from reference.mitsuba_scene import Handles
from reference.parts import Part, TexelGrid
from reference.photon_kernel import Tables, cell_sample, spatial_starts, trace_batch
from scene.model import Scene
from scene.waves import surface_height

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


def emission_rectangle(scene: Scene, grid_n: int = 257) -> tuple[np.ndarray, float]:
    """(x0, x1, z0, z1) and height y0 of the plane the photons start from."""
    pool = scene.pool
    hx, hz = pool.size[0] / 2.0, pool.size[1] / 2.0
    x, z = np.meshgrid(np.linspace(-hx, hx, grid_n), np.linspace(-hz, hz, grid_n))
    heights = surface_height(scene.water, x, z)
    amplitude = sum(w.amplitude for w in scene.water.waves)
    y0 = max(float(heights.max()), scene.water.level) + 1.05 * amplitude + 1e-3
    y_low = min(float(heights.min()), scene.water.level) - 1.05 * amplitude
    d = np.asarray(scene.sun.direction, np.float64)
    slope = np.hypot(d[0], d[2]) / d[1] + np.tan(scene.sun.angular_radius)
    margin = (y0 - y_low) * slope + 1e-3
    return np.array([-hx - margin, hx + margin, -hz - margin, hz + margin]), y0


def trace_caustics(scene: Scene, handles: Handles, parts: list[Part],
                   grids: dict[str, TexelGrid], *, photons: int, seed: int = 0,
                   batch: int = 1 << 21, max_bounces: int = 8) -> CausticResult:
    start = time.perf_counter()
    names = [p.name for p in parts]
    sizes = np.array([grids[n].width * grids[n].height for n in names], np.int64)
    offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
    total = int(sizes.sum())
    buffers = [np.zeros((3, total)) for _ in range(2)]
    tallies = {name: np.zeros(3) for name in TALLIES}

    rect, y0 = emission_rectangle(scene)
    tables = Tables.build(handles, grids, names, rect, y0, _first_reach(scene, y0))
    area = float((rect[1] - rect[0]) * (rect[3] - rect[2]))
    sun_dir = mi.Vector3f(*[float(c) for c in scene.sun.direction])
    frame = mi.Frame3f(sun_dir)
    cos_cut = float(np.cos(scene.sun.angular_radius))
    e_sun = mi.Color3f(*[float(c) for c in scene.sun.irradiance])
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
        s = cell_sample(cells, sampler.next_2d())
        origin = mi.Point3f(rect[0] + s.x * (rect[1] - rect[0]), y0,
                            rect[2] + s.y * (rect[3] - rect[2]))
        weight = e_sun * (omega.y * area / per_half)
        out = trace_batch(sampler, mi.Ray3f(origin, -omega), weight, cells, tables,
                          sigma, ior, max_bounces)
        _accumulate(out, buffers[k % 2], tallies)
    seconds = time.perf_counter() - start
    ratio_rgb = np.where(np.asarray(scene.sun.irradiance) > 0, np.asarray(scene.sun.irradiance),
                         1.0)
    halves = []
    for b in buffers:
        flat = b.T / ratio_rgb
        maps = {}
        for i, name in enumerate(names):
            g = grids[name]
            maps[name] = flat[offsets[i]:offsets[i] + sizes[i]].reshape(g.height, g.width, 3)
        halves.append(maps)
    relative = {n: (halves[0][n] + halves[1][n]) / 2.0 for n in names}
    return CausticResult(relative, (halves[0], halves[1]),
                         {k: [float(x) / 2.0 for x in v] for k, v in tallies.items()},
                         per_batch * n_batches, seconds)


def _first_reach(scene: Scene, y0: float) -> float:
    """Farthest sideways (m) a sun photon moves from y0 down to the lowest wave."""
    d = np.asarray(scene.sun.direction, np.float64)
    slope = np.hypot(d[0], d[2]) / d[1] + np.tan(scene.sun.angular_radius)
    amplitude = sum(w.amplitude for w in scene.water.waves)
    return float((y0 - scene.water.level + 1.05 * amplitude + 1e-3) * slope * 1.01 + 1e-3)


def _accumulate(out, buffer: np.ndarray, tallies: dict[str, np.ndarray]) -> None:
    """Add one batch's deposits to the texel buffer (float64) and its flux to the tallies."""
    *fluxes, dep_index, dep_value = out
    dr.eval(*fluxes, dep_index, dep_value)  # one kernel (each reduction would run its own)
    sums = [dr.sum(c) for tally in fluxes for c in (tally.x, tally.y, tally.z)]
    dr.eval(*sums)
    index = np.asarray(dep_index).astype(np.intp)
    for channel, values in enumerate((dep_value.x, dep_value.y, dep_value.z)):
        buffer[channel] += np.bincount(index, np.asarray(values, np.float64),
                                       minlength=buffer.shape[1])
    flat = np.array([s[0] for s in sums], np.float64).reshape(len(TALLIES), 3)
    for name, value in zip(TALLIES, flat):
        tallies[name] += value
