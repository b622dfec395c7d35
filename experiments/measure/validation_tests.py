"""Welch's t-test of the hybrid reference against a plain path tracer, region by region.

Both renderers come as samples of independent batches of one image: ``hybrid`` (K, h, w, 3),
one render per seed, and ``plain`` (B, h, w, 3), B renders of spp / B samples each with seeds
of their own. The statistic of a batch, per region (a boolean (h, w) mask) and channel, is its
mean radiance over the region's pixels; Welch's test (``experiments.measure.hypothesis.welch``,
after Jung, Hanika and Dachsbacher, JCGT 2020) compares the K hybrid values with the B plain
ones and gives t, Welch's degrees of freedom and the two-sided p. Sidak over every region x
channel tested turns the family-wise ``alpha`` into a per-test level: a region agrees when each
of its channels has p above that level, the two renderers agree when every region does.
Regions without pixels are left out.

Beside the tests each region keeps descriptive numbers (radiance in the renders' units): the
mean of each renderer per channel, the RMS over the region's pixels and channels of the
difference of the two mean images, the RMS of that difference's per-pixel standard error
(``rms_noise``, from the spread of the batches: var_hybrid / K + var_plain / B), each side's
share of it, and ``ratio`` = rms_difference / rms_noise (about 1 when noise alone separates
the images).

Example::

    report = region_tests(hybrid, plain, {"all": np.ones(water.shape, bool), "water": water})
    report["agree"], report["level"]          # True, 0.00167 (alpha 0.01 over 6 tests)
    report["regions"]["water"]["p"]           # [0.41, 0.73, 0.18], one per channel
"""

from __future__ import annotations

import numpy as np

from experiments.measure.hypothesis import sidak, welch

DEFAULT_ALPHA = 0.01


def _region_means(batches: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(batches, channels): each batch's mean radiance over the pixels of ``mask``."""
    return batches[:, mask, :].mean(axis=1)


def _standard_error_squared(batches: np.ndarray) -> np.ndarray:
    """Per pixel and channel, the squared standard error of the mean over the batches."""
    return batches.var(axis=0, ddof=1) / batches.shape[0]


def _floats(values) -> list[float]:
    return [float(v) for v in np.asarray(values).ravel()]


def _descriptive(hybrid, plain, se2_hybrid, se2_plain, mask) -> dict:
    difference = (hybrid.mean(axis=0) - plain.mean(axis=0))[mask]
    rms_difference = float(np.sqrt(np.mean(difference**2)))
    rms_noise = float(np.sqrt(np.mean((se2_hybrid + se2_plain)[mask])))
    return {"pixels": int(mask.sum()),
            "mean_hybrid": _floats(hybrid[:, mask, :].mean(axis=(0, 1))),
            "mean_plain": _floats(plain[:, mask, :].mean(axis=(0, 1))),
            "rms_difference": rms_difference, "rms_noise": rms_noise,
            "rms_noise_hybrid": float(np.sqrt(np.mean(se2_hybrid[mask]))),
            "rms_noise_plain": float(np.sqrt(np.mean(se2_plain[mask]))),
            "ratio": rms_difference / rms_noise if rms_noise > 0.0 else float("inf")}


def region_tests(hybrid, plain, regions: dict[str, np.ndarray], *,
                 alpha: float = DEFAULT_ALPHA) -> dict:
    """Welch's test per region and channel of ``hybrid`` (K, h, w, c) against ``plain``
    (B, h, w, c), K and B >= 2; returns the report described in the module docstring."""
    hybrid = np.asarray(hybrid, np.float64)
    plain = np.asarray(plain, np.float64)
    if hybrid.ndim != 4 or hybrid.shape[1:] != plain.shape[1:]:
        raise ValueError(f"batches must be (n, h, w, channels) of one image size, not "
                         f"{hybrid.shape} and {plain.shape}")
    tested = {name: np.asarray(mask, bool) for name, mask in regions.items()
              if np.asarray(mask, bool).any()}
    for name, mask in tested.items():
        if mask.shape != hybrid.shape[1:3]:
            raise ValueError(f"region {name!r} is {mask.shape}, the images {hybrid.shape[1:3]}")
    channels = hybrid.shape[3]
    tests = len(tested) * channels
    level = sidak(alpha, tests)
    se2_hybrid, se2_plain = _standard_error_squared(hybrid), _standard_error_squared(plain)
    report_regions = {}
    for name, mask in tested.items():
        t, dof, p = welch(_region_means(hybrid, mask), _region_means(plain, mask))
        # a NaN p (a NaN in a render) fails the comparison: only p above the level agrees
        agree = bool(np.all(p > level))
        report_regions[name] = {**_descriptive(hybrid, plain, se2_hybrid, se2_plain, mask),
                                "t": _floats(t), "dof": _floats(dof), "p": _floats(p),
                                "p_min": float(np.min(p)), "agree": agree}
    return {"test": "welch", "alpha": float(alpha), "tests": tests, "level": level,
            "hybrid_batches": int(hybrid.shape[0]), "plain_batches": int(plain.shape[0]),
            "agree": all(r["agree"] for r in report_regions.values()),
            "regions": report_regions}
