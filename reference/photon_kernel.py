"""The light tracer's wavefront kernel: photon origins in spatial order, and the symbolic loop.

Origins: the emission rectangle is cut into ``CELLS`` x ``CELLS`` cells visited in Morton
order; a batch draws its per-cell photon counts from a multinomial (uniform cell
probabilities) and places each photon uniformly inside its cell. That is exactly the law of
the same number of i.i.d. uniform points (only their order differs), but neighbouring lanes now
start next to each other and read the same triangles and BVH nodes (Embree's closest-hit
queries on the 2 M triangle water mesh ran ~2.7x faster in this order than in random order).

Intersections: the water through ``reference.heightfield`` (a walk over its grid of quads),
the receivers through Embree on a scene of the receivers alone, clipped to the water hit; a
first segment (emission plane to water) skips the receiver query where no receiver face comes
within its reach. The few attributes a photon needs are computed with Mitsuba's formulas: on
the water the barycentric position, the geometric normal and the interpolated (analytic)
vertex normal; on a receiver its part, texture coordinates and texel-per-area factor,
tabulated per face (a mesh's dp/du x dp/dv is constant over a face). Example::

    tables = Tables.build(handles, grids, names, rect, y0, reach)
    cells = spatial_starts(rng, per_batch)           # (cell x, cell y) per photon
    out = trace_batch(sampler, ray, weight, cells, tables, sigma, ior, max_bounces)
"""

from __future__ import annotations

from dataclasses import dataclass

import drjit as dr  # imported after reference.variant.activate() (it sets DRJIT_LIBLLVM_PATH)
import mitsuba as mi
import numpy as np

from reference.heightfield import WaterGrid

CELLS = 256  # emission cells per side (power of two, for the Morton order)


def _morton_table(n: int) -> tuple[np.ndarray, np.ndarray]:
    code = np.arange(n * n, dtype=np.int64)
    x, y = np.zeros_like(code), np.zeros_like(code)
    for bit in range(int(np.log2(n))):
        x |= ((code >> (2 * bit)) & 1) << bit
        y |= ((code >> (2 * bit + 1)) & 1) << bit
    return x, y


_MORTON = _morton_table(CELLS)


def spatial_starts(rng: np.random.Generator, count: int) -> mi.UInt32:
    """Cell of each of ``count`` photons (x | y << 16), cells in Morton order, counts drawn
    from the multinomial of ``count`` uniform points."""
    counts = rng.multinomial(count, np.full(CELLS * CELLS, 1.0 / (CELLS * CELLS)))
    packed = (_MORTON[0] | (_MORTON[1] << 16)).astype(np.uint32)
    return mi.UInt32(np.repeat(packed, counts))


def cell_sample(cells: mi.UInt32, jitter: mi.Point2f) -> mi.Point2f:
    """Uniform point in [0, 1)^2 inside each photon's cell."""
    x = mi.Float(cells & 0xFFFF)
    y = mi.Float(cells >> 16)
    return mi.Point2f((x + jitter.x) / CELLS, (y + jitter.y) / CELLS)


@dataclass
class Tables:
    """Device buffers of the water mesh and per-face receiver tables."""

    grid: WaterGrid
    receiver_scene: object  # the receivers alone, for Embree
    water_faces: mi.UInt32
    water_positions: mi.Float
    water_normals: mi.Float
    face_part: mi.UInt32
    face_uv: mi.Float  # per face: u0, v0, u1 - u0, v1 - v0, u2 - u0, v2 - v0
    face_scale: mi.Float  # per face: texels / m^2 of its part
    offsets: mi.UInt32
    widths: mi.UInt32
    heights: mi.UInt32
    clear: mi.Bool  # per emission cell: no receiver within reach of a first segment

    @classmethod
    def build(cls, handles, grids, names, rect, y0: float, reach: float) -> Tables:
        """The tables of a ``tracer`` flavour scene and the receivers' texel grids; ``rect``,
        ``y0`` are the emission rectangle and height, ``reach`` the farthest a photon moves
        sideways before it meets the water."""
        water = mi.traverse(handles.water)
        recv = mi.traverse(handles.receivers)
        faces = np.asarray(recv["faces"], np.int64).reshape(-1, 3)
        pos = np.asarray(recv["vertex_positions"], np.float64).reshape(-1, 3)[faces]
        uv = np.asarray(recv["vertex_texcoords"], np.float64).reshape(-1, 2)[faces]
        part = np.asarray(handles.face_part, np.int64)
        widths = np.array([grids[n].width for n in names], np.int64)
        heights = np.array([grids[n].height for n in names], np.int64)
        sizes = widths * heights
        offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        d1, d2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
        # |dp/du x dp/dv| = |dp1 x dp2| / |det(duv)|: Mitsuba's mesh parametrisation
        area3 = np.linalg.norm(np.cross(pos[:, 1] - pos[:, 0], pos[:, 2] - pos[:, 0]), axis=-1)
        det = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
        jacobian = np.where(det > 0, area3 / np.maximum(det, 1e-30), 0.0)
        scale = (widths * heights)[part] / np.maximum(jacobian, 1e-6)
        face_uv = np.concatenate([uv[:, 0], d1, d2], -1)
        return cls(
            handles.water_grid, handles.receiver_scene,
            water["faces"], water["vertex_positions"], water["vertex_normals"],
            mi.UInt32(part.astype(np.uint32)), mi.Float(face_uv.astype(np.float32).ravel()),
            mi.Float(scale.astype(np.float32)), mi.UInt32(offsets.astype(np.uint32)),
            mi.UInt32(widths.astype(np.uint32)), mi.UInt32(heights.astype(np.uint32)),
            mi.Bool(_clear_cells(pos, rect, y0, handles.water_grid.lo[1], reach)))


def _clear_cells(tri: np.ndarray, rect, y0: float, y_low: float, reach: float) -> np.ndarray:
    """Per emission cell (index z * CELLS + x): True where its photons cannot meet a receiver
    before the water, as no receiver face's box reaches heights [y_low, y0] within ``reach``."""
    size = np.array([rect[1] - rect[0], rect[3] - rect[2]]) / CELLS
    near = (tri[:, :, 1].min(1) <= y0) & (tri[:, :, 1].max(1) >= y_low)
    lo = tri[near][:, :, [0, 2]].min(1) - reach - np.array([rect[0], rect[2]])
    hi = tri[near][:, :, [0, 2]].max(1) + reach - np.array([rect[0], rect[2]])
    blocked = np.zeros((CELLS, CELLS), bool)  # [z cell, x cell]
    first = np.clip(np.floor(lo / size).astype(np.int64) - 1, 0, CELLS)
    last = np.clip(np.floor(hi / size).astype(np.int64) + 2, 0, CELLS)
    for (x0, z0), (x1, z1) in zip(first, last):
        blocked[z0:z1, x0:x1] = True
    return ~blocked.ravel()


def _water_hit(t: Tables, prim, bary, mask):
    """Position, geometric normal and interpolated shading normal on the water mesh."""
    idx = [dr.gather(mi.UInt32, t.water_faces, prim * 3 + k, mask) for k in range(3)]
    p = [dr.gather(mi.Point3f, t.water_positions, i, mask) for i in idx]
    n = [dr.gather(mi.Normal3f, t.water_normals, i, mask) for i in idx]
    b0 = 1.0 - bary.x - bary.y
    point = dr.fma(p[0], b0, dr.fma(p[1], bary.x, p[2] * bary.y))
    geo = dr.normalize(dr.cross(p[1] - p[0], p[2] - p[0]))
    shading = dr.normalize(dr.fma(n[0], b0, dr.fma(n[1], bary.x, n[2] * bary.y)))
    return point, mi.Normal3f(geo), mi.Normal3f(shading)


def _texel(t: Tables, prim, bary, mask):
    """Part, flat texel index and texels / m^2 of a receiver hit."""
    pid = dr.gather(mi.UInt32, t.face_part, prim, mask)
    uv = [dr.gather(mi.Point2f, t.face_uv, prim * 3 + k, mask) for k in range(3)]
    u = dr.fma(uv[1].x, bary.x, dr.fma(uv[2].x, bary.y, uv[0].x))
    v = dr.fma(uv[1].y, bary.x, dr.fma(uv[2].y, bary.y, uv[0].y))
    width = dr.gather(mi.UInt32, t.widths, pid, mask)
    height = dr.gather(mi.UInt32, t.heights, pid, mask)
    offset = dr.gather(mi.UInt32, t.offsets, pid, mask)
    col = mi.UInt32(dr.clip(mi.Int32(dr.floor(u * mi.Float(width))), 0, mi.Int32(width) - 1))
    row = mi.UInt32(dr.clip(mi.Int32(dr.floor(v * mi.Float(height))), 0, mi.Int32(height) - 1))
    return pid, offset + row * width + col, dr.gather(mi.Float, t.face_scale, prim, mask)


@dr.syntax
def trace_batch(sampler, ray, weight, cells, tables: Tables, sigma, ior, max_bounces):
    """One wavefront of photons in a single symbolic loop. Returns the device arrays
    (incident, deposited under water, deposited in air, absorbed, escaped, truncated, texel
    index, deposited value); a photon that deposits nothing has value 0."""
    n = dr.width(weight)
    active = mi.Bool(True)
    inside = mi.Bool(False)
    depth = mi.UInt32(0)
    incident = dr.zeros(mi.Color3f, n)
    absorbed = dr.zeros(mi.Color3f, n)
    escaped = dr.zeros(mi.Color3f, n)
    dep_water = dr.zeros(mi.Color3f, n)
    dep_air = dr.zeros(mi.Color3f, n)
    dep_value = dr.zeros(mi.Color3f, n)
    dep_index = dr.zeros(mi.UInt32, n)
    clear = dr.gather(mi.Bool, tables.clear, (cells >> 16) * CELLS + (cells & 0xFFFF))
    while active:
        t_water, face, bary, hit_water = tables.grid.intersect(ray, active)
        probe = mi.Ray3f(ray)
        probe.maxt = dr.select(hit_water, t_water, ray.maxt)
        probe_mask = active & ~(clear & (depth == 0))
        pr = tables.receiver_scene.ray_intersect_preliminary(probe, False, probe_mask)
        receiver = active & pr.is_valid()
        is_water = active & hit_water & ~receiver
        valid = receiver | is_water
        dist = dr.select(receiver, pr.t, t_water)
        prim = dr.select(receiver, pr.prim_index, face)
        bary = dr.select(receiver, pr.prim_uv, bary)
        if depth == 0:
            active &= is_water
            incident = dr.select(active, weight, 0.0)
            receiver &= active
        seg = dr.select(valid & inside & active, dist, 0.0)
        transmittance = dr.exp(-sigma * seg)
        absorbed += weight * (1.0 - transmittance)
        weight = weight * transmittance
        escaped += dr.select(active & ~valid, weight, 0.0)
        _, texel, scale = _texel(tables, prim, bary, receiver)
        dep_index = dr.select(receiver, texel, dep_index)
        dep_value = dr.select(receiver, weight * scale, dep_value)
        dep_water += dr.select(receiver & inside, weight, 0.0)
        dep_air += dr.select(receiver & ~inside, weight, 0.0)
        active &= is_water
        point, geo, shading = _water_hit(tables, prim, bary, active)
        d = ray.d
        cos_i = -dr.dot(d, shading)
        entering = cos_i > 0.0
        n_f = dr.select(entering, shading, -shading)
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
        inside = dr.select(active, dr.dot(new_d, geo) < 0.0, inside)
        hit = mi.Interaction3f(dist, ray.time, ray.wavelengths, point, geo)
        ray = dr.select(active, hit.spawn_ray(new_d), ray)
        depth += 1
        if depth > max_bounces:
            active = mi.Bool(False)
    truncated = dr.select(active, weight, 0.0)
    return incident, dep_water, dep_air, absorbed, escaped, truncated, dep_index, dep_value
