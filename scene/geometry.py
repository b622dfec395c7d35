"""Triangle meshes of the scene's solids and of the water surface, shared by both renderers.

Every mesh has per-vertex positions (m), unit normals (pointing out of solids, or into the
pool for its floor, walls and deck: towards where light comes from), and texture coordinates
in metres (so a procedural pattern has the same scale on every surface). Both renderers draw
these same triangles, so their pixels see the same geometry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from scene.model import Pool, Scene, SceneObject, Water
from scene.waves import surface_height, surface_normal


@dataclass(frozen=True)
class Mesh:
    name: str
    material: str
    positions: np.ndarray  # (n, 3) float64
    normals: np.ndarray  # (n, 3) float64, unit
    uvs: np.ndarray  # (n, 2) float64, metres
    faces: np.ndarray  # (m, 3) int32, counter-clockwise seen from the normal's side


def _quad(name, material, origin, edge_u, edge_v, normal, uv_origin=(0.0, 0.0)) -> Mesh:
    """A rectangle origin + a edge_u + b edge_v, a, b in [0, 1], facing ``normal``."""
    origin, edge_u, edge_v = (np.asarray(a, np.float64) for a in (origin, edge_u, edge_v))
    corners = np.array([origin, origin + edge_u, origin + edge_u + edge_v, origin + edge_v])
    lu, lv = np.linalg.norm(edge_u), np.linalg.norm(edge_v)
    uvs = np.array([[0, 0], [lu, 0], [lu, lv], [0, lv]], np.float64) + uv_origin
    faces = np.array([[0, 1, 2], [0, 2, 3]], np.int32)
    normal = np.asarray(normal, np.float64) / np.linalg.norm(normal)
    if np.dot(np.cross(edge_u, edge_v), normal) < 0:
        faces = faces[:, ::-1].copy()
    return Mesh(name, material, corners, np.tile(normal, (4, 1)), uvs, faces)


def pool_meshes(pool: Pool) -> list[Mesh]:
    """Floor, four inner walls and the deck ring around the pool."""
    hx, hz = pool.size[0] / 2.0, pool.size[1] / 2.0
    f, r, d = pool.floor, pool.rim, pool.deck_width
    depth = r - f
    fm, wm, dm = pool.floor_material, pool.wall_material, pool.deck_material
    meshes = [
        _quad("floor", fm, (-hx, f, -hz), (2 * hx, 0, 0), (0, 0, 2 * hz), (0, 1, 0)),
        _quad("wall_west", wm, (-hx, f, -hz), (0, 0, 2 * hz), (0, depth, 0), (1, 0, 0)),
        _quad("wall_east", wm, (hx, f, -hz), (0, 0, 2 * hz), (0, depth, 0), (-1, 0, 0)),
        _quad("wall_north", wm, (-hx, f, -hz), (2 * hx, 0, 0), (0, depth, 0), (0, 0, 1)),
        _quad("wall_south", wm, (-hx, f, hz), (2 * hx, 0, 0), (0, depth, 0), (0, 0, -1)),
    ]
    if d > 0:
        up = (0, 1, 0)
        meshes += [
            _quad("deck_west", dm, (-hx - d, r, -hz - d), (d, 0, 0), (0, 0, 2 * (hz + d)), up),
            _quad("deck_east", dm, (hx, r, -hz - d), (d, 0, 0), (0, 0, 2 * (hz + d)), up),
            _quad("deck_north", dm, (-hx, r, -hz - d), (2 * hx, 0, 0), (0, 0, d), up),
            _quad("deck_south", dm, (-hx, r, hz), (2 * hx, 0, 0), (0, 0, d), up),
        ]
    return meshes


def _sphere(obj: SceneObject, name: str, segments: int) -> Mesh:
    rings = max(4, segments // 2)
    theta = np.linspace(0.0, np.pi, rings + 1)
    phi = np.linspace(0.0, 2.0 * np.pi, segments + 1)
    tt, pp = np.meshgrid(theta, phi, indexing="ij")
    n = np.stack([np.sin(tt) * np.cos(pp), np.cos(tt), np.sin(tt) * np.sin(pp)], -1)
    n = n.reshape(-1, 3)
    uvs = np.stack([pp * obj.radius, tt * obj.radius], -1).reshape(-1, 2)
    faces = _grid_faces(rings, segments, flip=True)
    return Mesh(name, obj.material, np.asarray(obj.center) + obj.radius * n, n, uvs, faces)


def _cylinder(obj: SceneObject, name: str, segments: int) -> Mesh:
    phi = np.linspace(0.0, 2.0 * np.pi, segments + 1)
    ring = np.stack([np.cos(phi), np.zeros_like(phi), np.sin(phi)], -1)
    base = np.asarray(obj.center, np.float64)
    top = base + (0.0, obj.height, 0.0)
    side_p = np.concatenate([base + obj.radius * ring, top + obj.radius * ring])
    side_n = np.concatenate([ring, ring])
    side_uv = np.concatenate([np.stack([phi * obj.radius, np.zeros_like(phi)], -1),
                              np.stack([phi * obj.radius, np.full_like(phi, obj.height)], -1)])
    side_f = _grid_faces(1, segments)
    parts = [(side_p, side_n, side_uv, side_f)]
    for centre, sign in ((base, -1.0), (top, 1.0)):
        p = np.concatenate([[centre], centre + obj.radius * ring[:-1]])
        nrm = np.tile((0.0, sign, 0.0), (len(p), 1))
        uv = (p[:, [0, 2]] - centre[[0, 2]]) + obj.radius
        k = np.arange(1, segments + 1)
        f = np.stack([np.zeros(segments, int), k, k % segments + 1], -1)
        parts.append((p, nrm, uv, f if sign < 0 else f[:, ::-1]))
    return _merge(name, obj.material, parts)


def _box(obj: SceneObject, name: str) -> Mesh:
    c, s = np.asarray(obj.center, np.float64), np.asarray(obj.size, np.float64) / 2.0
    parts = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            normal = np.zeros(3)
            normal[axis] = sign
            u_axis, v_axis = [a for a in range(3) if a != axis]
            origin = c - s
            origin[axis] = c[axis] + sign * s[axis]
            edge_u, edge_v = np.zeros(3), np.zeros(3)
            edge_u[u_axis], edge_v[v_axis] = 2 * s[u_axis], 2 * s[v_axis]
            q = _quad(name, obj.material, origin, edge_u, edge_v, normal)
            parts.append((q.positions, q.normals, q.uvs, q.faces))
    return _merge(name, obj.material, parts)


def object_mesh(obj: SceneObject, index: int, segments: int = 64) -> Mesh:
    name = f"object{index}_{obj.kind}"
    if obj.kind == "sphere":
        return _sphere(obj, name, segments)
    if obj.kind == "cylinder":
        return _cylinder(obj, name, segments)
    return _box(obj, name)


def solid_meshes(scene: Scene, segments: int = 64) -> list[Mesh]:
    """Every solid of the scene (pool and objects), without the water."""
    meshes = pool_meshes(scene.pool)
    meshes += [object_mesh(o, i, segments) for i, o in enumerate(scene.objects)]
    return meshes


def water_grid(pool: Pool, resolution: int) -> tuple[np.ndarray, np.ndarray]:
    """Horizontal (x, z) grid of (resolution + 1)^2 vertices over the pool's interior."""
    hx, hz = pool.size[0] / 2.0, pool.size[1] / 2.0
    xs = np.linspace(-hx, hx, resolution + 1)
    zs = np.linspace(-hz, hz, resolution + 1)
    return np.meshgrid(xs, zs)


def water_mesh(water: Water, pool: Pool, resolution: int) -> Mesh:
    """The displaced water surface as a heightfield with the analytic normals."""
    x, z = water_grid(pool, resolution)
    y = surface_height(water, x, z)
    positions = np.stack([x, y, z], -1).reshape(-1, 3)
    normals = surface_normal(water, x, z).reshape(-1, 3)
    uvs = np.stack([x, z], -1).reshape(-1, 2)
    return Mesh("water", "water", positions, normals, uvs, _grid_faces(resolution, resolution))


def _grid_faces(rows: int, cols: int, flip: bool = False) -> np.ndarray:
    """Two triangles per cell of a (rows + 1) x (cols + 1) vertex grid, facing +y for a grid
    laid out along (x, z), or reversed with ``flip``."""
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    a = (r * (cols + 1) + c).ravel()
    b, d = a + 1, a + cols + 1
    e = d + 1
    faces = np.concatenate([np.stack([a, d, b], -1), np.stack([b, d, e], -1)])
    return (faces[:, ::-1] if flip else faces).astype(np.int32)


def _merge(name, material, parts) -> Mesh:
    positions, normals, uvs, faces, offset = [], [], [], [], 0
    for p, n, uv, f in parts:
        positions.append(p)
        normals.append(n)
        uvs.append(uv)
        faces.append(np.asarray(f) + offset)
        offset += len(p)
    return Mesh(name, material, np.concatenate(positions), np.concatenate(normals),
                np.concatenate(uvs), np.concatenate(faces).astype(np.int32))
