"""Does a new render come from the same distribution as a blessed set? Two tests per buffer.

A buffer is an (h, w) or (h, w, C) image; a set of renders of it is an array (K, h, w, C)
(``as_channels`` adds the channel axis to scalar buffers). The blessed set is kept as its
per-pixel moments (count K_b, mean, variance with ddof = 1) and its per-render tile means.

- ``pixel_test``: Mitsuba 3's render-test rule. Each pixel and channel is tested with the
  pooled t-test (``hypothesis.pooled_moments``: a single new render against the blessed
  moments has K_b - 1 degrees of freedom, K_a renders K_a + K_b - 2) at the Sidak level that
  keeps the family-wise level ``alpha`` over pixels x channels; the buffer passes when at
  least ``PASS_FRACTION`` of them pass.
- ``tile_test``: the mean of each ``tile`` x ``tile`` pixel block per render (tiles at the
  right and bottom edges hold what is left), tested with ``hypothesis.two_sample`` (Welch's
  test when the new set has two renders or more, else the pooled test) at the Sidak level over
  tiles x channels; the buffer fails when any tile rejects. Averaging over a tile makes the
  statistic close to normal even where single pixels are heavy-tailed, and gives the test the
  power to see a shift of a few percent that no single pixel resolves.

Where the blessed and the new variance are both zero (an analytic buffer, a mask, or a pixel
that every seed leaves black) ``hypothesis`` compares the means exactly, within its
``EXACT_TOLERANCE``.

Example::

    >>> new = as_channels(render_image)[None]                    # (1, h, w, C)
    >>> pixel = pixel_test(new, mean, variance, 16, alpha=0.01)
    >>> tiles = tile_test(tile_means(new, 8), blessed_tiles, alpha=0.01)
    >>> pixel.passed and tiles.passed
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from experiments.measure.hypothesis import pooled_moments, sidak, two_sample

PASS_FRACTION = 0.9975
DEFAULT_ALPHA = 0.01
DEFAULT_TILE = 8  # pixels per tile side


@dataclass(frozen=True)
class Verdict:
    """One test of one buffer. ``p_values`` has the tested shape ((h, w, C) pixels or
    (rows, columns, C) tiles); an element fails where its p-value is below ``level``."""

    test: str  # "pixel" or "tile"
    method: str  # "pooled", "welch", or "exact" where every variance is zero
    passed: bool
    pass_fraction: float
    worst_p: float
    level: float
    p_values: np.ndarray

    @property
    def failed(self) -> np.ndarray:
        return self.p_values < self.level

    def summary(self) -> dict:
        return {"test": self.test, "method": self.method, "passed": self.passed,
                "pass_fraction": self.pass_fraction, "worst_p": self.worst_p,
                "level": self.level, "elements": int(self.p_values.size),
                "failed": int(np.count_nonzero(self.failed))}


def as_channels(image) -> np.ndarray:
    """(h, w) -> (h, w, 1); (h, w, C) unchanged; float64."""
    image = np.asarray(image, np.float64)
    return image[..., None] if image.ndim == 2 else image


def tile_means(samples, tile: int) -> np.ndarray:
    """(K, h, w, C) -> (K, ceil(h / tile), ceil(w / tile), C): each tile's mean per render."""
    samples = np.asarray(samples, np.float64)
    h, w = samples.shape[1:3]
    rows, columns = np.arange(0, h, tile), np.arange(0, w, tile)
    sums = np.add.reduceat(np.add.reduceat(samples, rows, axis=1), columns, axis=2)
    heights = np.diff(np.append(rows, h)).astype(np.float64)
    widths = np.diff(np.append(columns, w)).astype(np.float64)
    return sums / (heights[:, None, None] * widths[None, :, None])


def _result(test: str, method: str, p, alpha: float, need: float) -> Verdict:
    p = np.asarray(p, np.float64)
    level = sidak(alpha, p.size)
    fraction = float(np.mean(p >= level)) if p.size else 1.0
    return Verdict(test=test, method=method, passed=fraction >= need,
                      pass_fraction=fraction, worst_p=float(p.min()) if p.size else 1.0,
                      level=level, p_values=p)


def _moments(samples):
    samples = np.asarray(samples, np.float64)
    count = samples.shape[0]
    variance = samples.var(axis=0, ddof=1) if count > 1 else np.zeros(samples.shape[1:])
    return count, samples.mean(axis=0), variance


def pixel_test(samples, blessed_mean, blessed_variance, blessed_count: int,
               alpha: float = DEFAULT_ALPHA) -> Verdict:
    """The per-pixel test of the new renders ``samples`` (K_a, h, w, C) against the blessed
    per-pixel moments ((h, w, C) each, from ``blessed_count`` renders)."""
    count, mean, variance = _moments(samples)
    blessed_variance = np.asarray(blessed_variance, np.float64)
    _, _, p = pooled_moments(count, mean, variance, int(blessed_count),
                             np.asarray(blessed_mean, np.float64), blessed_variance)
    exact = not (variance > 0).any() and not (blessed_variance > 0).any()
    return _result("pixel", "exact" if exact else "pooled", p, alpha, PASS_FRACTION)


def tile_test(tiles, blessed_tiles, alpha: float = DEFAULT_ALPHA) -> Verdict:
    """The tile-wise test of the new renders' tile means (K_a, rows, columns, C) against the
    blessed renders' (K_b, rows, columns, C)."""
    tiles = np.asarray(tiles, np.float64)
    blessed_tiles = np.asarray(blessed_tiles, np.float64)
    _, _, p, method = two_sample(tiles, blessed_tiles)
    spread = [np.ptp(t, axis=0) for t in (tiles, blessed_tiles) if t.shape[0] > 1]
    if not any((s > 0).any() for s in spread):
        method = "exact"
    return _result("tile", method, p, alpha, 1.0)
