"""Emission textures of the hybrid view: radiance albedo / pi * E on each receiver texel.

E = E_sun * (direct + traced): the direct sunlight of ``reference.direct_light`` (no specular
interaction) plus the light tracer's irradiance through or off the water (at least one),
bilinearly resampled from the caustic grid onto the part's finer emission grid, so that the
product with the albedo pattern is taken texel by texel and the pattern stays sharp. A part's
own constant emission (``Material.emission``) is added. Example::

    textures = emission_textures(scene, parts, caustic_grids, grids, albedos, relative, direct)
"""

from __future__ import annotations

import math

import numpy as np

from reference.parts import Part, TexelGrid, bilinear_axis
from scene.model import Scene


def resample(source: TexelGrid, image: np.ndarray, target: TexelGrid) -> np.ndarray:
    """A (h, w, c) texture on ``source`` bilinearly resampled at ``target``'s texel centres:
    ``source.sample_bilinear`` at every centre, computed one axis at a time (the centres form
    a grid, so each column shares its x weights and each row its y weights)."""
    image = np.asarray(image, np.float64).reshape(source.height, source.width, -1)
    x0, x1, fx = bilinear_axis((np.arange(target.width) + 0.5) / target.width, source.width)
    y0, y1, fy = bilinear_axis((np.arange(target.height) + 0.5) / target.height, source.height)
    rows = image[:, x0] * (1 - fx)[None, :, None] + image[:, x1] * fx[None, :, None]
    return rows[y0] * (1 - fy)[:, None, None] + rows[y1] * fy[:, None, None]


def emission_textures(scene: Scene, parts: list[Part], caustic_grids: dict[str, TexelGrid],
                      grids: dict[str, TexelGrid], albedos: dict[str, np.ndarray],
                      relative: dict[str, np.ndarray],
                      direct: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Part name -> (h, w, 3) emitted radiance on ``grids``; parts that get no light are
    left out."""
    e_sun = np.asarray(scene.sun.irradiance, np.float64)
    out = {}
    for part in parts:
        material = scene.material(part.material)
        grid = grids[part.name]
        if (not np.any(relative[part.name] > 0.0) and not np.any(direct[part.name] > 0.0)
                and max(material.emission) <= 0.0):
            continue  # no light reaches it (the bottom of the pool's block): no emitter
        e_rel = resample(caustic_grids[part.name], relative[part.name], grid)
        e_rel = e_rel + direct[part.name][..., None]
        if not np.any(e_rel > 0.0) and max(material.emission) <= 0.0:
            continue
        albedo = albedos.get(part.name, np.asarray(material.albedo, np.float64))
        out[part.name] = albedo / math.pi * e_rel * e_sun + np.asarray(material.emission)
    return out
