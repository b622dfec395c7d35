"""The scene's solids cut into *receiver parts*, each with its own texture space (pure numpy).

A receiver part is one connected piece of a solid mesh (a box face, a cylinder cap, a wall),
so that its texture coordinates (metres, from ``scene.geometry``) are one-to-one. Each part has
a texel grid of ``texels_per_metre`` (times the part's ``texel_scale``: coarser on the outside
of the pool's block) over its (u, v) box, capped at ``max_side`` texels per side; the light
tracer accumulates irradiance on that grid and Mitsuba reads the albedo and the caustic
emission from textures on it. Mitsuba sees the normalised coordinates
``(u - u0) / (u1 - u0)``, row 0 of a texture at v = v0. Example::

    parts = receiver_parts(scene)
    grid = TexelGrid.for_part(parts[0], texels_per_metre=64)
    albedo = albedo_texture(scene, parts[0], grid)      # (h, w, 3)
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from scene.geometry import Mesh, solid_meshes
from scene.model import Scene
from scene.patterns import albedo_at


@dataclass(frozen=True)
class Part:
    name: str
    material: str
    positions: np.ndarray  # (n, 3)
    normals: np.ndarray  # (n, 3)
    uvs: np.ndarray  # (n, 2) metres
    faces: np.ndarray  # (m, 3)
    uv_min: np.ndarray  # (2,)
    uv_max: np.ndarray  # (2,)
    texel_scale: float = 1.0  # relative texel density (``scene.geometry.Mesh.texel_scale``)

    @property
    def uv_size(self) -> np.ndarray:
        return np.maximum(self.uv_max - self.uv_min, 1e-6)

    def normalised_uvs(self) -> np.ndarray:
        return (self.uvs - self.uv_min) / self.uv_size


MIN_SIDE = 2  # texels: the smallest bitmap Mitsuba's textures take


@dataclass(frozen=True)
class TexelGrid:
    width: int
    height: int
    uv_min: np.ndarray
    uv_size: np.ndarray

    @classmethod
    def for_part(cls, part: Part, texels_per_metre: float, max_side: int = 2048) -> TexelGrid:
        """The grid of ``texels_per_metre`` over the part, at least ``MIN_SIDE`` texels a side:
        a part narrower than a texel (a thin box's face) still becomes a Mitsuba bitmap,
        which takes no image under 2 x 2."""
        density = texels_per_metre * part.texel_scale
        w, h = (int(np.clip(np.ceil(s * density), MIN_SIDE, max_side)) for s in part.uv_size)
        return cls(w, h, part.uv_min, part.uv_size)

    @property
    def texel_area(self) -> float:
        """Area of one texel in (u, v) metres squared."""
        return float(self.uv_size[0] * self.uv_size[1] / (self.width * self.height))

    def centres(self) -> tuple[np.ndarray, np.ndarray]:
        """(u, v) in metres of every texel centre, each (h, w)."""
        u = self.uv_min[0] + (np.arange(self.width) + 0.5) * self.uv_size[0] / self.width
        v = self.uv_min[1] + (np.arange(self.height) + 0.5) * self.uv_size[1] / self.height
        return np.meshgrid(u, v)

    def sample_bilinear(self, texture: np.ndarray, uv_norm: np.ndarray) -> np.ndarray:
        """Bilinear lookup of a (h, w[, c]) texture at normalised (u, v) (n, 2), clamped."""
        x0, x1, fx = bilinear_axis(uv_norm[:, 0], self.width)
        y0, y1, fy = bilinear_axis(uv_norm[:, 1], self.height)
        if texture.ndim == 3:
            fx, fy = fx[:, None], fy[:, None]
        top = texture[y0, x0] * (1 - fx) + texture[y0, x1] * fx
        bottom = texture[y1, x0] * (1 - fx) + texture[y1, x1] * fx
        return top * (1 - fy) + bottom * fy


def bilinear_axis(coordinate: np.ndarray, texels: int):
    """Along one axis of ``texels`` texels: the two texels a bilinear lookup at the normalised
    ``coordinate`` blends (clamped at the edges), and the weight of the second."""
    x = np.clip(coordinate * texels - 0.5, 0.0, texels - 1.0)
    x0 = np.floor(x).astype(int)
    return x0, np.minimum(x0 + 1, texels - 1), x - x0


def split_mesh(mesh: Mesh) -> list[Part]:
    """Connected components of a mesh (faces sharing vertices), as parts."""
    n = len(mesh.positions)
    rows = np.repeat(mesh.faces[:, 0], 2)
    cols = mesh.faces[:, 1:].ravel()
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    count, labels = connected_components(graph, directed=False)
    used = np.zeros(n, bool)
    used[mesh.faces.ravel()] = True
    parts = []
    for k in range(count):
        keep = (labels == k) & used
        if not keep.any():
            continue
        index = -np.ones(n, np.int64)
        index[keep] = np.arange(keep.sum())
        faces = mesh.faces[keep[mesh.faces[:, 0]]]
        uvs = mesh.uvs[keep]
        name = mesh.name if count == 1 else f"{mesh.name}_{len(parts)}"
        parts.append(Part(name, mesh.material, mesh.positions[keep], mesh.normals[keep], uvs,
                          index[faces].astype(np.int32), uvs.min(0), uvs.max(0),
                          mesh.texel_scale))
    return parts


def receiver_parts(scene: Scene, segments: int = 64) -> list[Part]:
    """Every diffuse solid of the scene (pool and objects) as receiver parts, in a fixed order.

    A part with a coarser ``texel_scale`` (the outside of the pool's block) gets the full
    density back when the camera is in front of one of its faces, so that whatever the camera
    sees directly is resolved as finely as the rest."""
    parts = [p for mesh in solid_meshes(scene, segments) for p in split_mesh(mesh)]
    eye = np.asarray(scene.camera.position, np.float64)
    return [replace(p, texel_scale=1.0) if p.texel_scale < 1.0 and faces_towards(p, eye) else p
            for p in parts]


def faces_towards(part: Part, point: np.ndarray) -> bool:
    """Whether ``point`` lies in front of the plane of at least one of the part's faces."""
    p = part.positions[part.faces]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    return bool(np.any(np.einsum("ij,ij->i", point - p[:, 0], cross) > 0.0))


def albedo_texture(scene: Scene, part: Part, grid: TexelGrid) -> np.ndarray:
    """The part's albedo at its texel centres (h, w, 3), from ``scene.patterns``."""
    u, v = grid.centres()
    return albedo_at(scene.material(part.material), u, v)


def has_pattern(scene: Scene, part: Part) -> bool:
    return scene.material(part.material).pattern is not None
