"""Closest-hit queries against the water mesh, walking its grid of cells (Dr.Jit).

The water mesh (``scene.geometry.water_mesh``) is a regular (x, z) grid of ``R`` x ``R``
quads, each split into faces ``[a, d, b]`` (index ``r R + c``) and ``[b, d, e]`` (index
``R^2 + r R + c``), with ``a`` the vertex of row ``r`` (z) and column ``c`` (x), ``b = a + 1``,
``d = a + R + 1``, ``e = d + 1``. A ray is clipped to the box of the mesh (x, z extent and
the min/max height) and walks the cells its (x, z) projection crosses, in order of distance,
testing the two faces of each with a Moller-Trumbore test on the mesh's own float32
vertices; the first cell with a hit holds the closest one. The walk is first narrowed to the
local band: a map of blocks of quads holds the min and max height of the surface within
``REACH`` of each block, so a ray that crosses the whole wave band within that distance can
only hit between those heights. A sun ray crosses the thin wave band in a handful of cells,
where a BVH query of a 2 M triangle mesh costs far more.

The result is Mitsuba's preliminary-intersection data: distance, face index and the
barycentrics (b1, b2) of the face's second and third vertex. ``locate`` gives the same data for
the point of the mesh above (x, z), and ``slope`` is the steepest face's |grad h| (rise over
run): a ray that leaves the surface more steeply than that, up or down, cannot meet it again
(the height along the ray changes faster than the surface can follow), so the tracer skips its
walk. Example::

    grid = WaterGrid.build(handles.water)             # done by build_scene(..., "tracer")
    t, face, bary, hit = grid.intersect(ray, active)
    face, bary, point, normal = grid.locate(x, z, active)
"""

from __future__ import annotations

from dataclasses import dataclass

import drjit as dr  # imported after reference.backend.activate() (it sets DRJIT_LIBLLVM_PATH)
import mitsuba as mi
import numpy as np

from reference.arrays import floats

EDGE_EPS = 1e-6  # barycentric tolerance: a ray through a shared edge hits one of the faces
MAP_BLOCKS = 256  # blocks per side of the local band map (at most)
REACH = 0.06  # m: rays crossing the whole wave band within this distance use the local band


@dataclass
class WaterGrid:
    resolution: int
    lo: tuple[float, float, float]  # box of the mesh (x, y, z)
    hi: tuple[float, float, float]
    cell: tuple[float, float]  # quad size along x and z
    quads: mi.Float  # per quad: heights of a, b, d, e, then x of a, b and z of a, d
    block: int  # quads per side of a block of the local band map
    blocks: int  # blocks per side
    reach: float  # horizontal reach (m) the local band map covers around a block
    band: mi.Float  # per block: min and max height within ``reach`` of it
    slope: float  # max |grad h| over the faces, rounded up

    @classmethod
    def build(cls, water_mesh) -> WaterGrid:
        params = mi.traverse(water_mesh)
        pos = np.asarray(params["vertex_positions"], np.float64).reshape(-1, 3)
        res = int(round(np.sqrt(len(pos)))) - 1
        if (res + 1) ** 2 != len(pos) or len(params["faces"]) != 3 * 2 * res * res:
            raise ValueError("the water mesh is not a square grid of quads")
        a = (np.arange(res)[:, None] * (res + 1) + np.arange(res)[None, :]).ravel()
        b, d = a + 1, a + res + 1
        corners = pos[np.stack([a, b, d, d + 1])]  # (4, quads, 3)
        if not (np.array_equal(corners[0, :, 0], corners[2, :, 0])
                and np.array_equal(corners[1, :, 0], corners[3, :, 0])
                and np.array_equal(corners[0, :, 2], corners[1, :, 2])
                and np.array_equal(corners[2, :, 2], corners[3, :, 2])):
            raise ValueError("the water mesh is not an axis-aligned (x, z) grid")
        quads = np.concatenate([corners[:, :, 1].T, corners[0, :, 0:1], corners[1, :, 0:1],
                                corners[0, :, 2:3], corners[2, :, 2:3]], -1)
        lo, hi = pos.min(0), pos.max(0)
        pad = 1e-4 * (1.0 + np.abs(pos).max())
        cell = ((hi[0] - lo[0]) / res, (hi[2] - lo[2]) / res)
        block = max(1, res // MAP_BLOCKS)
        band, reach = _band_map(quads[:, :4].reshape(res, res, 4), block, min(cell) * block)
        rise = _steepest_rise(quads)
        return cls(res, (float(lo[0]), float(lo[1] - pad), float(lo[2])),
                   (float(hi[0]), float(hi[1] + pad), float(hi[2])),
                   (float(cell[0]), float(cell[1])),
                   floats(quads), block, band.shape[0], reach,
                   floats(band + np.array([-pad, pad])),
                   rise * 1.01 + 1e-4)

    @property
    def rect(self) -> tuple[float, float, float, float]:
        """(x0, x1, z0, z1) of the mesh's horizontal extent."""
        return self.lo[0], self.hi[0], self.lo[2], self.hi[2]

    def steep(self, d: mi.Vector3f) -> mi.Bool:
        """Directions that leave any point of the surface for good (steeper than ``slope``)."""
        return dr.abs(d.y) > self.slope * dr.sqrt(dr.fma(d.x, d.x, d.z * d.z))

    def locate(self, x: mi.Float, z: mi.Float, active: mi.Bool):
        """(face, (b1, b2), point, geometric normal) of the mesh above (x, z), which must lie
        in the mesh's (x, z) box: the quad's diagonal b-d splits it into [a, d, b] and
        [b, d, e]."""
        res = self.resolution
        fx = (x - self.lo[0]) / self.cell[0]
        fz = (z - self.lo[2]) / self.cell[1]
        col = dr.clip(mi.Int32(dr.floor(fx)), 0, res - 1)
        row = dr.clip(mi.Int32(dr.floor(fz)), 0, res - 1)
        fu = dr.clip(fx - mi.Float(col), 0.0, 1.0)
        fv = dr.clip(fz - mi.Float(row), 0.0, 1.0)
        quad = mi.UInt32(row * res + col)
        y = dr.gather(mi.Vector4f, self.quads, quad * 2, active)  # heights of a, b, d, e
        xz = dr.gather(mi.Vector4f, self.quads, quad * 2 + 1, active)
        first = fu + fv <= 1.0
        b1 = dr.select(first, fv, 1.0 - fu)
        b2 = dr.select(first, fu, fu + fv - 1.0)
        height = dr.select(first, dr.fma(y.z - y.x, fv, dr.fma(y.y - y.x, fu, y.x)),
                           dr.fma(y.z - y.y, b1, dr.fma(y.w - y.y, b2, y.y)))
        du, dv = xz.y - xz.x, xz.w - xz.z
        # upward normal of the plane through the face: (-dh/du * dv, du * dv, -dh/dv * du)
        slope_u = dr.select(first, y.y - y.x, y.w - y.z)
        slope_v = dr.select(first, y.z - y.x, y.w - y.y)
        normal = dr.normalize(mi.Vector3f(-slope_u * dv, du * dv, -slope_v * du))
        point = mi.Point3f(dr.fma(du, fu, xz.x), height, dr.fma(dv, fv, xz.z))
        face = dr.select(first, quad, quad + res * res)
        return face, mi.Point2f(b1, b2), point, mi.Normal3f(normal)

    @dr.syntax
    def intersect(self, ray: mi.Ray3f, active: mi.Bool):
        """(t, face, (b1, b2), hit) of the closest water hit along ``ray`` within its maxt."""
        res = self.resolution
        box = mi.BoundingBox3f(mi.Point3f(self.lo[0], self.lo[1], self.lo[2]),
                               mi.Point3f(self.hi[0], self.hi[1], self.hi[2]))
        inside, t_in, t_out = box.ray_intersect(ray)
        t_in = dr.maximum(t_in, 0.0)
        t_out = dr.minimum(t_out, ray.maxt)
        o, d = ray.o, ray.d
        # the local band: where the ray enters the mesh's box, the surface within ``reach``
        # lies between the block's min and max height, so the hit does too
        start = dr.fma(d, t_in, o)
        span = self.block * self.cell[0], self.block * self.cell[1]
        bx = dr.clip(mi.Int32(dr.floor((start.x - self.lo[0]) / span[0])), 0, self.blocks - 1)
        bz = dr.clip(mi.Int32(dr.floor((start.z - self.lo[2]) / span[1])), 0, self.blocks - 1)
        local = dr.gather(mi.Point2f, self.band, mi.UInt32(bz * self.blocks + bx), active)
        travel = (self.hi[1] - self.lo[1]) * dr.sqrt(dr.fma(d.x, d.x, d.z * d.z))
        near = travel <= self.reach * dr.abs(d.y)
        t_a = (local.x - o.y) / d.y
        t_b = (local.y - o.y) / d.y
        t_in = dr.select(near, dr.maximum(t_in, dr.minimum(t_a, t_b)), t_in)
        t_out = dr.select(near, dr.minimum(t_out, dr.maximum(t_a, t_b)), t_out)
        walk = active & inside & (t_in <= t_out)
        start = dr.fma(d, t_in, o)
        col = dr.clip(mi.Int32(dr.floor((start.x - self.lo[0]) / self.cell[0])), 0, res - 1)
        row = dr.clip(mi.Int32(dr.floor((start.z - self.lo[2]) / self.cell[1])), 0, res - 1)
        step_c = dr.select(d.x > 0.0, 1, -1)
        step_r = dr.select(d.z > 0.0, 1, -1)
        moves_x = dr.abs(d.x) > 1e-12
        moves_z = dr.abs(d.z) > 1e-12
        inf = dr.inf
        next_x = dr.select(moves_x, (self.lo[0] + mi.Float(col + dr.select(d.x > 0.0, 1, 0))
                                     * self.cell[0] - o.x) / d.x, inf)
        next_z = dr.select(moves_z, (self.lo[2] + mi.Float(row + dr.select(d.z > 0.0, 1, 0))
                                     * self.cell[1] - o.z) / d.z, inf)
        delta_x = dr.select(moves_x, self.cell[0] / dr.abs(d.x), inf)
        delta_z = dr.select(moves_z, self.cell[1] / dr.abs(d.z), inf)
        best_t = mi.Float(inf)
        best_face = mi.UInt32(0)
        best_b = mi.Point2f(0.0, 0.0)
        while walk:
            quad = mi.UInt32(row * res + col)
            y = dr.gather(mi.Vector4f, self.quads, quad * 2, walk)
            xz = dr.gather(mi.Vector4f, self.quads, quad * 2 + 1, walk)
            pa = mi.Point3f(xz.x, y.x, xz.z)
            pb = mi.Point3f(xz.y, y.y, xz.z)
            pd = mi.Point3f(xz.x, y.z, xz.w)
            pe = mi.Point3f(xz.y, y.w, xz.w)
            t1, b1, h1 = _triangle(o, d, pa, pd, pb)
            h1 &= walk & (t1 < best_t) & (t1 <= t_out)
            best_t = dr.select(h1, t1, best_t)
            best_face = dr.select(h1, quad, best_face)
            best_b = dr.select(h1, b1, best_b)
            t2, b2, h2 = _triangle(o, d, pb, pd, pe)
            h2 &= walk & (t2 < best_t) & (t2 <= t_out)
            best_t = dr.select(h2, t2, best_t)
            best_face = dr.select(h2, quad + res * res, best_face)
            best_b = dr.select(h2, b2, best_b)
            leave = dr.minimum(next_x, next_z)
            go_x = next_x <= next_z
            col = dr.select(go_x, col + step_c, col)
            row = dr.select(go_x, row, row + step_r)
            next_x = dr.select(go_x, next_x + delta_x, next_x)
            next_z = dr.select(go_x, next_z, next_z + delta_z)
            walk &= (best_t > leave) & (leave <= t_out)
            walk &= (col >= 0) & (col < res) & (row >= 0) & (row < res)
        hit = active & (best_t < inf)
        return best_t, best_face, best_b, hit


def _steepest_rise(quads: np.ndarray) -> float:
    """max |grad h| over the faces [a, d, b] and [b, d, e] of every quad (rows of ``quads``:
    heights of a, b, d, e, then x of a, b and z of a, d): each face is a plane over its right
    triangle of the (x, z) grid, whose two legs give its slope along x and along z."""
    h_a, h_b, h_d, h_e, x_a, x_b, z_a, z_d = quads.T
    dx, dz = x_b - x_a, z_d - z_a
    first = np.hypot((h_b - h_a) / dx, (h_d - h_a) / dz)
    second = np.hypot((h_e - h_d) / dx, (h_e - h_b) / dz)
    return float(max(first.max(), second.max()))


def _band_map(heights: np.ndarray, block: int, block_size: float):
    """(blocks, blocks, 2) min / max height of the quads within ``REACH`` of each block of
    ``block`` x ``block`` quads, and the reach it guarantees (m)."""
    res = heights.shape[0]
    blocks = -(-res // block)
    padded = np.pad(heights, ((0, blocks * block - res), (0, blocks * block - res), (0, 0)),
                    mode="edge").reshape(blocks, block, blocks, block, 4)
    lo = padded.min((1, 3, 4))
    hi = padded.max((1, 3, 4))
    k = int(np.ceil(REACH / block_size))
    for axis in (0, 1):
        lo = _sliding(lo, k, axis, np.minimum)
        hi = _sliding(hi, k, axis, np.maximum)
    return np.stack([lo, hi], -1), float(k * block_size)


def _sliding(a: np.ndarray, k: int, axis: int, op) -> np.ndarray:
    out = a.copy()
    for shift in range(1, k + 1):
        for sign in (-1, 1):
            moved = np.roll(a, sign * shift, axis)
            edge = [slice(None)] * a.ndim
            edge[axis] = slice(0, shift) if sign > 0 else slice(-shift, None)
            moved[tuple(edge)] = a[tuple(edge)]
            out = op(out, moved)
    return out


def _triangle(o, d, p0, p1, p2):
    """Moller-Trumbore: (t, (b1, b2), hit) of the ray (o, d) and the triangle (p0, p1, p2)."""
    e1 = p1 - p0
    e2 = p2 - p0
    pv = dr.cross(d, e2)
    det = dr.dot(e1, pv)
    inv = dr.rcp(det)
    tv = o - p0
    u = dr.dot(tv, pv) * inv
    qv = dr.cross(tv, e1)
    v = dr.dot(d, qv) * inv
    t = dr.dot(e2, qv) * inv
    ok = (dr.abs(det) > 1e-20) & (u >= -EDGE_EPS) & (v >= -EDGE_EPS)
    ok &= (u + v <= 1.0 + EDGE_EPS) & (t > 0.0)
    return t, mi.Point2f(u, v), ok
