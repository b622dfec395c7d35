"""More camera samples where the view is noisiest: the region a second pass refines.

The view is rendered in two independent halves; their difference gives each pixel's standard
error. On a water scene that error is far from uniform: the sunlit deck is lit by next-event
estimation and converges fast, while what is seen through the water (paths that bounce under
the surface, with no emitter sampling there) stays noisy. So a second pass spends samples on
the rectangle that holds the pixels with the highest relative error, and each half's pixels
there become the sample-count-weighted mean of its own first and second pass.

A region chosen from the very samples it then re-weights would bias them: a pixel whose own
first pass came out high would pull the region over itself and be scaled down. So the region
is chosen from a pilot: two small renders of ``PILOT_SPP`` samples of their own (one per
photon half), whose difference is the pilot's error, independent of every sample the region
re-weights. Each pixel stays an unbiased estimate (more samples of the same integrand;
nothing is denoised or filtered), and the halves' difference still estimates the error of
their mean. The pilot's own samples are not kept.

Relative error: sigma / (L + 0.05), the error as the tone-mapped image sees it (in linear
units near 1); its square is smoothed over a window of about a thirty-second of the image's
side, so that the choice follows regions, not single noisy pixels. The region: the bounding box
of the pixels whose smoothed squared error is above the image's mean (those contribute more
than their share of the total), grown by half a window; it is refined only if it holds at
least ``CONCENTRATION`` times the share of the total error that its share of the pixels would
give (a uniformly noisy image gains nothing from a region).

Example::

    box = noisiest_region(pilot_a, pilot_b)    # (x, y, width, height) or None
"""

from __future__ import annotations

import numpy as np

CONCENTRATION = 1.25
FLOOR = 0.05
PILOT_SPP = 4  # per pilot render: 2 x 2 strata


def window(shape) -> int:
    """The smoothing window (odd, pixels) for an image of ``shape``."""
    return max(3, (min(shape[:2]) // 32) | 1)


def _box_mean(values: np.ndarray, window: int) -> np.ndarray:
    """Mean over a window x window box (clamped at the image's edges), by summed areas."""
    h, w = values.shape
    r = window // 2
    table = np.pad(np.cumsum(np.cumsum(values, 0), 1), ((1, 0), (1, 0)))
    y0, y1 = np.clip(np.arange(h) - r, 0, h), np.clip(np.arange(h) + r + 1, 0, h)
    x0, x1 = np.clip(np.arange(w) - r, 0, w), np.clip(np.arange(w) + r + 1, 0, w)
    total = (table[y1][:, x1] - table[y0][:, x1] - table[y1][:, x0] + table[y0][:, x0])
    return total / ((y1 - y0)[:, None] * (x1 - x0)[None, :])


def noisiest_region(half_a: np.ndarray, half_b: np.ndarray) -> tuple[int, int, int, int] | None:
    """(x, y, width, height) of the rectangle to refine, judged from two independent renders
    of the same view, or None where their error is uniform, zero or not finite (a NaN is left
    for the render's own check to name)."""
    a, b = np.asarray(half_a, np.float64), np.asarray(half_b, np.float64)
    if not (np.isfinite(a).all() and np.isfinite(b).all()):
        return None
    sigma = np.abs(a - b).mean(-1) / 2.0
    radiance = 0.5 * (a + b).mean(-1)
    size = window(sigma.shape)
    error = _box_mean((sigma / (radiance + FLOOR)) ** 2, size)
    total = float(error.sum())
    if total <= 0.0:
        return None
    noisy = error > error.mean()
    rows, cols = np.flatnonzero(noisy.any(1)), np.flatnonzero(noisy.any(0))
    h, w = noisy.shape
    grow = size // 2
    y0, y1 = max(0, rows[0] - grow), min(h, rows[-1] + grow + 1)
    x0, x1 = max(0, cols[0] - grow), min(w, cols[-1] + grow + 1)
    share = float(error[y0:y1, x0:x1].sum()) / total
    if share < CONCENTRATION * (y1 - y0) * (x1 - x0) / (h * w):
        return None
    return int(x0), int(y0), int(x1 - x0), int(y1 - y0)


def merge(first: np.ndarray, first_spp: int, second: np.ndarray, second_spp: int,
          region: tuple[int, int, int, int]) -> np.ndarray:
    """``first`` with the ``region`` replaced by the sample-weighted mean of both passes."""
    x, y, w, h = region
    out = np.array(first, np.float64, copy=True)
    total = first_spp + second_spp
    out[y:y + h, x:x + w] = (first_spp * out[y:y + h, x:x + w] + second_spp * second) / total
    return out
