"""Procedural albedo patterns, evaluated identically by both renderers.

A pattern is a function of the texture coordinates (u, v) in metres. ``tiles``: square tiles
of edge ``tile_size`` separated by grout lines of ``grout_width`` (the grout is centred on the
tile boundaries) in ``second_albedo``. ``checker``: alternating squares of ``albedo`` and
``second_albedo``. The GLSL twin is ``realtime/shaders/lib/patterns.glsl``.
"""

from __future__ import annotations

import numpy as np

from scene.model import Material


def pattern_mask(material: Material, u, v) -> np.ndarray:
    """0 where the base albedo applies, 1 where the second albedo does."""
    u, v = np.broadcast_arrays(np.asarray(u, np.float64), np.asarray(v, np.float64))
    pattern = material.pattern
    if pattern is None:
        return np.zeros_like(u)
    su, sv = u / pattern.tile_size, v / pattern.tile_size
    if pattern.kind == "checker":
        return ((np.floor(su) + np.floor(sv)) % 2.0).astype(np.float64)
    half = 0.5 * pattern.grout_width / pattern.tile_size
    du = np.abs(su - np.round(su))
    dv = np.abs(sv - np.round(sv))
    return ((du < half) | (dv < half)).astype(np.float64)


def _grout_integral(s, h):
    f = s - np.floor(s)
    return np.floor(s) * 2.0 * h + np.minimum(f, h) + np.maximum(f - (1.0 - h), 0.0)


def _square_integral(s):
    return np.floor(0.5 * s) + np.maximum(np.mod(s, 2.0) - 1.0, 0.0)


def filtered_pattern_mask(material: Material, u, v, width_u, width_v) -> np.ndarray:
    """``pattern_mask`` averaged over the box [u +- width_u / 2] x [v +- width_v / 2] (m), in
    closed form (the GLSL twin shades each pixel with the average over its footprint)."""
    u, v, wu, wv = np.broadcast_arrays(*(np.asarray(a, np.float64)
                                         for a in (u, v, width_u, width_v)))
    pattern = material.pattern
    if pattern is None:
        return np.zeros_like(u)
    su, sv = u / pattern.tile_size, v / pattern.tile_size
    tu, tv = wu / pattern.tile_size, wv / pattern.tile_size
    point = (tu < 1e-4) | (tv < 1e-4)
    tu, tv = np.where(point, 1.0, tu), np.where(point, 1.0, tv)
    if pattern.kind == "checker":
        x = (_square_integral(su + tu / 2) - _square_integral(su - tu / 2)) / tu
        y = (_square_integral(sv + tv / 2) - _square_integral(sv - tv / 2)) / tv
        filtered = x + y - 2.0 * x * y
    else:
        h = min(0.5 * pattern.grout_width / pattern.tile_size, 0.5)
        x = (_grout_integral(su + tu / 2, h) - _grout_integral(su - tu / 2, h)) / tu
        y = (_grout_integral(sv + tv / 2, h) - _grout_integral(sv - tv / 2, h)) / tv
        filtered = 1.0 - (1.0 - x) * (1.0 - y)
    return np.where(point, pattern_mask(material, u, v), filtered)


def albedo_at(material: Material, u, v) -> np.ndarray:
    """Albedo (..., 3) of the material at texture coordinates (u, v) in metres."""
    mask = pattern_mask(material, u, v)[..., None]
    base = np.asarray(material.albedo, np.float64)
    if material.pattern is None:
        return np.broadcast_to(base, mask.shape[:-1] + (3,)).copy()
    second = np.asarray(material.pattern.second_albedo, np.float64)
    return base * (1.0 - mask) + second * mask


def pattern_texture(material: Material, width_m: float, height_m: float,
                    texels_per_metre: float) -> np.ndarray:
    """The albedo sampled at texel centres over [0, width_m] x [0, height_m]; shape (h, w, 3),
    row 0 at v = 0."""
    w = max(1, int(round(width_m * texels_per_metre)))
    h = max(1, int(round(height_m * texels_per_metre)))
    u = (np.arange(w) + 0.5) * (width_m / w)
    v = (np.arange(h) + 0.5) * (height_m / h)
    uu, vv = np.meshgrid(u, v)
    return albedo_at(material, uu, vv)
