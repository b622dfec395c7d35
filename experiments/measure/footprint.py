"""How far the reference's per-pixel terms are from what a pixel shows.

The reference's final image averages its rays over each pixel (a box filter), while its
decomposed terms (reflection, refraction, Fresnel, transmittance, caustics, shadows) are taken
along the one ray through each pixel's centre (``reference.terms``). Where a quantity varies
inside a pixel (a tile joint thinner than a pixel, ripples near the horizon, a caustic line),
the centre sample aliases: two seeds sample the same centre, so they agree, and the
seed-to-seed noise floor does not see it. This module measures it. A render of F x F times
as many pixels, box-averaged over each F x F block (over the block's sub-pixels inside the
effect's mask), stands in for the pixel's average; the centre-sampled term is scored against
it, next to the seed-to-seed floor of the centre-sampled terms.

``box_average`` is exact for what it does: the mean of the block's weighted sub-pixels. The
average of F x F centre samples approaches the pixel's average as F grows (for F = 2 the four
sub-pixel centres sit at a quarter pixel from the centre in each direction).

Example::

    >>> rows = footprint_rows([seed0, seed1], big, factor=2)   # dicts of buffers
    >>> rows[0]["effect"], rows[0]["centre_vs_footprint"], rows[0]["seed_floor"]
"""

from __future__ import annotations

import numpy as np

from experiments.measure.effects import EFFECTS, compare

# The reference's per-pixel quantities that a pixel's footprint averages, and the final image
# (already averaged by the renderer: its row is the check that the block average is the
# pixel's).
FOOTPRINT_EFFECTS = ("reflection", "refraction", "fresnel", "absorption", "caustics", "shadows",
                     "composite")
MASKS = ("water_mask", "caustic_mask", "solid_mask")


def box_average(image, weights, factor: int) -> tuple[np.ndarray, np.ndarray]:
    """The weighted mean of each ``factor`` x ``factor`` block of ``image`` ((H F, W F) or
    (H F, W F, C)) and each block's share of weight ((H, W), in [0, 1] for 0/1 weights);
    a block without weight averages to 0."""
    image = np.asarray(image, np.float64)
    weights = np.asarray(weights, np.float64)
    if factor < 1:
        raise ValueError(f"the footprint factor must be 1 or more, got {factor}")
    if weights.shape != image.shape[:2]:
        raise ValueError(f"weights {weights.shape} do not match the image {image.shape[:2]}")
    rows, cols = image.shape[0] // factor, image.shape[1] // factor
    if rows * factor != image.shape[0] or cols * factor != image.shape[1]:
        raise ValueError(f"an image of {image.shape[1]}x{image.shape[0]} is no whole number "
                         f"of {factor}x{factor} blocks")
    channels = image.reshape(image.shape[0], image.shape[1], -1)
    blocks = channels.reshape(rows, factor, cols, factor, channels.shape[2])
    w = weights.reshape(rows, factor, cols, factor, 1)
    total = w.sum((1, 3))
    mean = (blocks * w).sum((1, 3)) / np.where(total > 0, total, 1.0)
    mean = mean.reshape((rows, cols) + image.shape[2:])
    return mean, total[..., 0] / factor**2


def footprint_buffers(big: dict[str, np.ndarray], factor: int) -> dict[str, np.ndarray]:
    """``big``'s buffers averaged over the footprints of the pixels of a render ``factor``
    times smaller: each effect's buffer over the sub-pixels its mask covers, each mask set
    where it covers at least half of the footprint."""
    out = {}
    for mask in MASKS:
        if mask in big:
            plane = (_plane(big[mask]) > 0.5).astype(np.float64)
            share = box_average(plane, np.ones(plane.shape), factor)[0]
            out[mask] = (share >= 0.5).astype(np.float32)
    for name in FOOTPRINT_EFFECTS:
        effect = EFFECTS[name]
        if effect.buffer not in big:
            continue
        weights = (_plane(big[effect.mask]) > 0.5 if effect.mask in big
                   else np.ones(big[effect.buffer].shape[:2], bool))
        out[effect.buffer] = box_average(big[effect.buffer], weights, factor)[0].astype(
            np.float32)
    return out


def _plane(mask) -> np.ndarray:
    mask = np.asarray(mask)
    return mask[..., 0] if mask.ndim == 3 else mask


def footprint_rows(small: list[dict], big: dict, factor: int) -> list[dict]:
    """Per effect and metric (the primary one, and FLIP for images): the centre-sampled
    term of ``small[0]`` against ``big``'s footprint average, and the seed-to-seed floor
    (``small[1]`` against ``small[0]``)."""
    if len(small) < 2:
        raise ValueError("the seed floor needs two renders of the small size")
    average = footprint_buffers(big, factor)
    rows = []
    for name in FOOTPRINT_EFFECTS:
        effect = EFFECTS[name]
        if effect.buffer not in average:
            continue
        names = tuple(dict.fromkeys((effect.primary_metric,) + (
            ("flip",) if effect.kind == "image" else ())))
        centre = compare(effect, small[0], average, names)
        floor = compare(effect, small[1], small[0], names)
        rows += [{"effect": name, "metric": metric, "centre_vs_footprint": float(centre[metric]),
                  "seed_floor": float(floor[metric])} for metric in names]
    return rows
