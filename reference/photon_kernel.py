"""The light tracer's wavefront kernel: photons born on the water surface, in spatial order.

Births: the sun's parallel light (directions uniform over its disk) meets the water surface;
instead of shooting rays from a plane above and walking down to the surface, each photon is
placed directly on it, uniformly over the surface's horizontal projection (the rectangle of
the water grid), and carries the flux that falls on its piece of surface: E_sun (omega . n) /
n_y times the rectangle's area over the photon count, n the face's geometric normal (a face
turned away from the sun gets none). That is the same law as the plane above the surface,
wherever the sun reaches the point; whether it does is checked with a shadow ray towards the
sun: against the receivers (the rim, the ball, the pole; skipped in cells of the rectangle
that no receiver can shadow) and against the water itself (skipped when the sun is steeper
than every face, so no wave can shadow another). Points are drawn per cell of a ``CELLS`` x
``CELLS`` grid visited in Morton order (counts from the multinomial, so again exactly the law
of i.i.d. uniform points, only their order differs): neighbouring lanes read the same
triangles and BVH nodes.

After the surface: the water through ``reference.heightfield`` (a walk over its grid of quads,
skipped for rays that leave the surface more steeply than its steepest face), the receivers
through Embree on a scene of the receivers alone, clipped to the water hit. A photon needs few
attributes, computed with Mitsuba's formulas: on the water the barycentric position, the
geometric normal and the interpolated (analytic) vertex normal; on a receiver its part, texture
coordinates and texel-per-area factor, tabulated per face. Example::

    tables = Tables.build(handles, grids, names, sun_direction, sun_radius)
    cells = spatial_starts(rng, per_batch)           # (cell x, cell y) per photon
    out = trace_batch(sampler, omega, cells, tables, flux, sigma, ior, max_bounces)
"""

from __future__ import annotations

from dataclasses import dataclass

import drjit as dr  # imported after reference.backend.activate() (it sets DRJIT_LIBLLVM_PATH)
import mitsuba as mi
import numpy as np

from reference.arrays import bools, floats, uints
from reference.dielectric import interface
from reference.heightfield import WaterGrid

CELLS = 256  # birth cells per side (power of two, for the Morton order)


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
    return uints(np.repeat(packed, counts))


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
    clear: mi.Bool  # per birth cell: no receiver can stand between it and the sun

    @property
    def area(self) -> float:
        """m^2, the horizontal rectangle photons are born over (the water grid's)."""
        x0, x1, z0, z1 = self.grid.rect
        return (x1 - x0) * (z1 - z0)

    @classmethod
    def build(cls, handles, grids, names, sun_direction, sun_radius: float) -> Tables:
        """The tables of a ``tracer`` flavour scene and the receivers' texel grids."""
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
        grid = handles.water_grid
        return cls(
            grid, handles.receiver_scene, water["faces"], water["vertex_positions"],
            water["vertex_normals"],
            uints(part), floats(face_uv), floats(scale), uints(offsets), uints(widths),
            uints(heights),
            bools(_sunlit_cells(pos, grid.rect, grid.lo[1], np.asarray(sun_direction, float),
                                sun_radius)))


def _sunlit_cells(tri: np.ndarray, rect, y_low: float, sun: np.ndarray,
                  radius: float) -> np.ndarray:
    """Per birth cell (index z * CELLS + x): True where no receiver face can lie between a
    water point of the cell (height >= y_low) and the sun's disk. A face shadows the points
    below it displaced away from the sun, by up to (its height - y_low) times tan(zenith)
    (+ the disk's spread); its box so displaced, and widened by a cell, marks the cells."""
    sun = sun / np.linalg.norm(sun)
    size = np.array([rect[1] - rect[0], rect[3] - rect[2]]) / CELLS
    above = tri[:, :, 1].max(1) > y_low
    tri = tri[above]
    rise = np.maximum(tri[:, :, 1] - y_low, 0.0)  # (faces, 3)
    shift = -rise[..., None] * (sun[[0, 2]] / sun[1])  # where each vertex's shadow falls
    zenith = np.arccos(np.clip(sun[1], -1.0, 1.0))
    spread = rise.max(1) * (np.tan(min(zenith + radius, 1.5)) - np.tan(zenith)
                            + np.tan(zenith) * radius + radius) + size.max()
    xz = tri[:, :, [0, 2]]
    lo = np.minimum(xz.min(1), (xz + shift).min(1)) - spread[:, None]
    hi = np.maximum(xz.max(1), (xz + shift).max(1)) + spread[:, None]
    origin = np.array([rect[0], rect[2]])
    first = np.clip(np.floor((lo - origin) / size).astype(np.int64), 0, CELLS)
    last = np.clip(np.floor((hi - origin) / size).astype(np.int64) + 1, 0, CELLS)
    blocked = np.zeros((CELLS, CELLS), bool)  # [z cell, x cell]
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
def births(sampler, omega, cells, tables: Tables, flux: mi.Color3f):
    """Photons on the water surface: (face, barycentrics, point, geometric normal, weight);
    weight 0 where the sun does not reach the point. ``flux`` is E_sun times the rectangle's
    area per photon (RGB)."""
    s = cell_sample(cells, sampler.next_2d())
    x0, x1, z0, z1 = tables.grid.rect
    face, bary, point, geo = tables.grid.locate(dr.fma(s.x, x1 - x0, x0),
                                                dr.fma(s.y, z1 - z0, z0), mi.Bool(True))
    cos_sun = dr.dot(omega, geo)
    lit = cos_sun > 0.0
    towards_sun = mi.Interaction3f(0.0, 0.0, mi.Color0f(), point, geo).spawn_ray(omega)
    clear = dr.gather(mi.Bool, tables.clear, (cells >> 16) * CELLS + (cells & 0xFFFF))
    # (symbolic conditionals: a packet of lanes that needs no shadow ray skips the code)
    near_receiver = lit & ~clear
    if near_receiver:
        lit &= ~tables.receiver_scene.ray_test(towards_sun, near_receiver)
    waves_may_shadow = lit & ~tables.grid.steep(omega)
    if waves_may_shadow:
        lit &= ~tables.grid.intersect(towards_sun, waves_may_shadow)[3]
    return face, bary, point, geo, dr.select(lit, flux * (cos_sun / geo.y), 0.0)


@dr.syntax
def trace_batch(sampler, omega, cells, tables: Tables, flux, sigma, ior, max_bounces):
    """One wavefront of photons in a single symbolic loop. Returns the device arrays
    (incident, deposited under water, deposited in air, absorbed, escaped, truncated, texel
    index, deposited value); a photon that deposits nothing has value 0."""
    face, bary, point, geo, weight = births(sampler, omega, cells, tables, flux)
    n = dr.width(weight)
    active = dr.max(weight) > 0.0
    incident = mi.Color3f(weight)
    shading = _water_hit(tables, face, bary, active)[2]
    d = mi.Vector3f(-omega)
    inside = mi.Bool(False)
    depth = mi.UInt32(0)
    absorbed = dr.zeros(mi.Color3f, n)
    escaped = dr.zeros(mi.Color3f, n)
    dep_water = dr.zeros(mi.Color3f, n)
    dep_air = dr.zeros(mi.Color3f, n)
    dep_value = dr.zeros(mi.Color3f, n)
    dep_index = dr.zeros(mi.UInt32, n)
    while active:
        # at a water vertex: reflect with probability F, else refract (exact Fresnel)
        face_op = interface(d, shading, ior)
        reflect = sampler.next_1d(active) < face_op.fresnel
        d = dr.select(reflect, face_op.reflected, face_op.refracted)
        inside = dr.select(active, dr.dot(d, geo) < 0.0, inside)
        ray = mi.Interaction3f(0.0, 0.0, mi.Color0f(), point, geo).spawn_ray(d)
        # to the next hit: the water (unless the ray leaves it for good), or a receiver
        t_water = mi.Float(dr.inf)
        hit_water = mi.Bool(False)
        walk = active & ~tables.grid.steep(d)
        if walk:
            t_water, face, bary, hit_water = tables.grid.intersect(ray, walk)
        probe = mi.Ray3f(ray)
        probe.maxt = dr.select(hit_water, t_water, ray.maxt)
        pr = tables.receiver_scene.ray_intersect_preliminary(probe, False, active)
        receiver = active & pr.is_valid()
        is_water = active & hit_water & ~receiver
        valid = receiver | is_water
        dist = dr.select(receiver, pr.t, t_water)
        seg = dr.select(valid & inside, dist, 0.0)
        transmittance = dr.exp(-sigma * seg)
        absorbed += weight * (1.0 - transmittance)
        weight = weight * transmittance
        escaped += dr.select(active & ~valid, weight, 0.0)
        texel, scale = _texel(tables, pr.prim_index, pr.prim_uv, receiver)[1:]
        dep_index = dr.select(receiver, texel, dep_index)
        dep_value = dr.select(receiver, weight * scale, dep_value)
        dep_water += dr.select(receiver & inside, weight, 0.0)
        dep_air += dr.select(receiver & ~inside, weight, 0.0)
        active &= is_water
        if active:
            point, geo, shading = _water_hit(tables, face, bary, active)
        depth += 1
        if depth >= max_bounces:
            active = mi.Bool(False)
    truncated = dr.select(active, weight, 0.0)
    return incident, dep_water, dep_air, absorbed, escaped, truncated, dep_index, dep_value
