"""Light-traced sun irradiance through the water onto every diffuse receiver (Dr.Jit).

Sun rays are sampled uniformly over the sun's disk (cone of half-angle ``sun.angular_radius``)
and uniformly over a horizontal rectangle just above the highest wave, covering the pool (with
a margin for slanted rays). Only rays whose first hit is the water surface are kept: everything
else is direct sunlight, which ``reference.direct_light`` handles. Each photon carries the
flux E_sun * cos(theta_sun) * area / N (RGB). At the water the photon is reflected with the exact
unpolarized Fresnel probability R and refracted otherwise (up to ``max_bounces`` specular
interactions, total internal reflection included); inside the water its weight is multiplied by
exp(-sigma_a t) per segment. At the first diffuse receiver it is accumulated in that receiver's
texel grid, divided by the surface area of a texel (the uv Jacobian is taken from Mitsuba's
dp/du, dp/dv, so spheres are exact too); each photon deposits at most once, so the kernel
returns (texel, weight) per photon and ``np.bincount`` sums them in float64 (faster here than
``dr.scatter_reduce`` atomics on the LLVM back end). Every photon's energy ends in one
tally: deposited under water, deposited in air, absorbed, escaped (to the sky), truncated.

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
    n_parts = len(names)
    water_id, none_id = n_parts, n_parts + 1
    water_key = int(dr.reinterpret_array(mi.UInt32, mi.ShapePtr(handles.water))[0])
    receiver_key = int(dr.reinterpret_array(mi.UInt32, mi.ShapePtr(handles.receivers))[0])
    face_part = mi.UInt32(handles.face_part)
    sizes = np.array([grids[n].width * grids[n].height for n in names], np.int64)
    offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.uint32)
    total = int(sizes.sum())
    off_d = mi.UInt32(offsets)
    w_d = mi.UInt32(np.array([grids[n].width for n in names], np.uint32))
    h_d = mi.UInt32(np.array([grids[n].height for n in names], np.uint32))
    buffers = [[np.zeros(total) for _ in range(3)] for _ in range(2)]
    tallies = {name: np.zeros(3) for name in TALLIES}

    rect, y0 = emission_rectangle(scene)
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
        half = k % 2
        sampler.seed(dr.opaque(mi.UInt32, (seed * 1_000_003 + k) % 2**32), per_batch)
        local = mi.warp.square_to_uniform_cone(sampler.next_2d(), cos_cut)
        omega = frame.to_world(local)
        s = sampler.next_2d()
        origin = mi.Point3f(rect[0] + s.x * (rect[1] - rect[0]), y0,
                            rect[2] + s.y * (rect[3] - rect[2]))
        weight = e_sun * (omega.y * area / per_half)
        sums = _trace_batch(handles.scene, sampler, mi.Ray3f(origin, -omega), weight,
                            buffers[half], (water_key, receiver_key, face_part), off_d, w_d,
                            h_d, sigma, ior, water_id, none_id, n_parts, max_bounces)
        for name, value in zip(TALLIES, sums):
            tallies[name] += value
    seconds = time.perf_counter() - start
    ratio_rgb = np.where(np.asarray(scene.sun.irradiance) > 0, np.asarray(scene.sun.irradiance),
                         1.0)
    halves = []
    for b in buffers:
        flat = np.stack(b, -1) / ratio_rgb
        maps = {}
        for i, name in enumerate(names):
            g = grids[name]
            maps[name] = flat[offsets[i]:offsets[i] + sizes[i]].reshape(g.height, g.width, 3)
        halves.append(maps)
    relative = {n: (halves[0][n] + halves[1][n]) / 2.0 for n in names}
    return CausticResult(relative, (halves[0], halves[1]),
                         {k: [float(x) / 2.0 for x in v] for k, v in tallies.items()},
                         per_batch * n_batches, seconds)


def _texel_index(si, pid, mask, off_d, w_d, h_d):
    """Flat texel index of a receiver hit and the factor texels / surface area (1/m^2)."""
    width = dr.gather(mi.UInt32, w_d, pid, mask)
    height = dr.gather(mi.UInt32, h_d, pid, mask)
    offset = dr.gather(mi.UInt32, off_d, pid, mask)
    col = mi.UInt32(dr.clip(mi.Int32(dr.floor(si.uv.x * mi.Float(width))), 0,
                            mi.Int32(width) - 1))
    row = mi.UInt32(dr.clip(mi.Int32(dr.floor(si.uv.y * mi.Float(height))), 0,
                            mi.Int32(height) - 1))
    jacobian = dr.norm(dr.cross(si.dp_du, si.dp_dv))
    scale = mi.Float(width) * mi.Float(height) / dr.maximum(jacobian, 1e-6)
    return offset + row * width + col, scale

@dr.syntax
def _trace_batch(mi_scene, sampler, ray, weight, buffer, keys, off_d, w_d, h_d, sigma, ior,
                 water_id, none_id, n_parts, max_bounces):
    """One wavefront of photons, traced in a single symbolic loop; returns the RGB tallies."""
    active = mi.Bool(True)
    inside = mi.Bool(False)
    depth = mi.UInt32(0)
    incident = dr.zeros(mi.Color3f, dr.width(weight))
    absorbed = dr.zeros(mi.Color3f, dr.width(weight))
    escaped = dr.zeros(mi.Color3f, dr.width(weight))
    dep_water = dr.zeros(mi.Color3f, dr.width(weight))
    dep_air = dr.zeros(mi.Color3f, dr.width(weight))
    dep_value = dr.zeros(mi.Color3f, dr.width(weight))
    dep_index = dr.zeros(mi.UInt32, dr.width(weight))
    while active:
        si = mi_scene.ray_intersect(ray, active)
        valid = active & si.is_valid()
        key = dr.reinterpret_array(mi.UInt32, si.shape)
        pid = dr.gather(mi.UInt32, keys[2], si.prim_index, valid & (key == keys[1]))
        pid = dr.select(valid & (key == keys[1]), pid, dr.select(valid & (key == keys[0]),
                                                                   water_id, none_id))
        is_water = valid & (pid == water_id)
        if depth == 0:
            active &= is_water
            incident = dr.select(active, weight, 0.0)
        seg = dr.select(valid & inside & active, si.t, 0.0)
        transmittance = dr.exp(-sigma * seg)
        absorbed += weight * (1.0 - transmittance)
        weight = weight * transmittance
        escaped += dr.select(active & ~valid, weight, 0.0)
        receiver = valid & active & (pid < n_parts)
        texel, scale = _texel_index(si, pid, receiver, off_d, w_d, h_d)
        dep_index = dr.select(receiver, texel, dep_index)
        dep_value = dr.select(receiver, weight * scale, dep_value)
        dep_water += dr.select(receiver & inside, weight, 0.0)
        dep_air += dr.select(receiver & ~inside, weight, 0.0)
        active &= is_water
        d = ray.d
        n = si.sh_frame.n
        cos_i = -dr.dot(d, n)
        entering = cos_i > 0.0
        n_f = dr.select(entering, n, -n)
        c = dr.abs(cos_i)
        ratio = dr.select(entering, 1.0 / ior, ior)
        sin_t2 = ratio * ratio * (1.0 - c * c)
        cos_t = dr.safe_sqrt(1.0 - sin_t2)
        eta = 1.0 / ratio
        r_s = (c - eta * cos_t) / (c + eta * cos_t)
        r_p = (eta * c - cos_t) / (eta * c + cos_t)
        fresnel = dr.select(sin_t2 >= 1.0, 1.0, 0.5 * (r_s * r_s + r_p * r_p))
        reflect = sampler.next_1d(active) < fresnel
        new_d = dr.select(reflect, d + 2.0 * c * n_f, ratio * d + (ratio * c - cos_t) * n_f)
        new_d = dr.normalize(new_d)
        inside = dr.select(active, dr.dot(new_d, si.n) < 0.0, inside)
        ray = dr.select(active, si.spawn_ray(new_d), ray)
        depth += 1
        if depth > max_bounces:
            active = mi.Bool(False)
    truncated = dr.select(active, weight, 0.0)
    dr.eval(incident, dep_water, dep_air, absorbed, escaped, truncated, dep_index, dep_value)
    index = np.asarray(dep_index, np.int64)
    for channel, values in enumerate((dep_value.x, dep_value.y, dep_value.z)):
        buffer[channel] += np.bincount(index, np.asarray(values, np.float64),
                                       minlength=len(buffer[channel]))
    out = []
    for tally in (incident, dep_water, dep_air, absorbed, escaped, truncated):
        out.append(np.array([dr.sum(tally.x)[0], dr.sum(tally.y)[0], dr.sum(tally.z)[0]],
                            np.float64))
    return out
