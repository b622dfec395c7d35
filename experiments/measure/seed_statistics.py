"""Intervals from K reference seeds: a score's, a noise floor's, a paired difference's.

A study renders the reference with K independent seeds R_1..R_K (``seeds`` in the study file,
K >= 2). For one real-time render X and one metric m:

- the *score* is the mean over the seeds of m(X, R_k): an estimate of the score against a
  reference of this quality, whose spread over seeds is the reference's noise;
- the *noise floor* is the mean over the K(K-1)/2 pairs i < j of m(R_j, R_i) (R_j scored
  against R_i as the reference): the error that noise alone makes;
- a *paired difference* (variant minus seed, on the metric's error scale) is taken seed by
  seed, so that the noise both share cancels.

Every interval is the estimate +/- t(K - 1, 0.975) times its leave-one-seed-out jackknife
standard error, sqrt((K-1)/K sum_k (theta_(-k) - theta_(.))^2). For a mean over seeds (the
score and the paired difference) this is exactly Student's t interval, mean +/- t s / sqrt(K),
exact when the per-seed values are normal. The noise floor and the debiased squared errors
(``experiments.measure.debiased``) are U-statistics over pairs of seeds, for which the
jackknife is the standard variance estimate; leaving one of K seeds out needs two seeds left,
so with K = 2 their intervals are undefined (NaN) and the floor counts as a point.

Where every per-seed value is the same (an analytic reference term, a deterministic real-time
render scored against it) the interval is that value, of width 0. An infinite per-seed value
(the PSNR of identical images) makes the estimate infinite and the interval undefined unless
every value is the same infinity.

Example::

    >>> estimate, low, high = mean_interval([0.91, 0.92, 0.90, 0.93])
    >>> floor, low, high = pair_mean_interval({(0, 1): 0.96, (0, 2): 0.95, (1, 2): 0.97}, 3)
"""

from __future__ import annotations

import math
from itertools import combinations

import numpy as np
import scipy.stats

LEVEL = 0.95


def t_quantile(count: int, level: float = LEVEL) -> float:
    """t(count - 1) quantile of a two-sided ``level`` interval from ``count`` values."""
    return float(scipy.stats.t.ppf((1.0 + level) / 2.0, count - 1))


def _constant(values: np.ndarray) -> bool:
    """Two values or more, all the same (one value alone says nothing of its spread)."""
    return values.size >= 2 and bool(np.all(values == values[0]))


def mean_interval(values, level: float = LEVEL) -> tuple[float, float, float]:
    """(mean, low, high): Student's t interval of the mean of independent per-seed values."""
    values = np.asarray(values, np.float64).ravel()
    if values.size == 0 or np.isnan(values).any():
        return math.nan, math.nan, math.nan
    if _constant(values):
        return float(values[0]), float(values[0]), float(values[0])
    if not np.isfinite(values).all():
        with np.errstate(invalid="ignore"):
            return float(values.mean()), math.nan, math.nan
    mean = float(values.mean())
    if values.size < 2:
        return mean, math.nan, math.nan
    half = t_quantile(values.size, level) * float(values.std(ddof=1)) / math.sqrt(values.size)
    return mean, mean - half, mean + half


def jackknife_interval(estimate: float, leave_one_out, level: float = LEVEL
                       ) -> tuple[float, float]:
    """(low, high): ``estimate`` +/- t(K-1) times the jackknife standard error of the K
    leave-one-seed-out estimates ``leave_one_out``."""
    leave_one_out = np.asarray(leave_one_out, np.float64).ravel()
    count = leave_one_out.size
    if count < 2 or not math.isfinite(estimate) or not np.isfinite(leave_one_out).all():
        return math.nan, math.nan
    spread = leave_one_out - leave_one_out.mean()
    se = math.sqrt((count - 1) / count * float(np.sum(spread**2)))
    half = t_quantile(count, level) * se
    return estimate - half, estimate + half


def seed_pairs(count: int) -> list[tuple[int, int]]:
    """The pairs (i, j), i < j, of ``count`` seeds, in order."""
    return list(combinations(range(count), 2))


def pair_mean_interval(pair_values: dict[tuple[int, int], float], count: int,
                       level: float = LEVEL) -> tuple[float, float, float]:
    """(mean over pairs, low, high) of a statistic of seed pairs (the noise floor): the
    jackknife over seeds, each leave-one-out mean over the pairs without that seed; K = 2
    has one pair and no interval."""
    values = np.array([pair_values[pair] for pair in seed_pairs(count)], np.float64)
    if values.size == 0 or np.isnan(values).any():
        return math.nan, math.nan, math.nan
    if _constant(values):
        return float(values[0]), float(values[0]), float(values[0])
    with np.errstate(invalid="ignore"):
        estimate = float(values.mean())
    if count < 3:
        return estimate, math.nan, math.nan
    leave_one_out = [np.mean([pair_values[(i, j)] for i, j in seed_pairs(count)
                              if left_out not in (i, j)]) for left_out in range(count)]
    return (estimate, *jackknife_interval(estimate, leave_one_out, level))


def paired_difference_interval(a, b, level: float = LEVEL) -> tuple[float, float, float]:
    """(mean, low, high) of the per-seed differences ``a - b`` (same seeds, same order)."""
    a = np.asarray(a, np.float64).ravel()
    b = np.asarray(b, np.float64).ravel()
    if a.shape != b.shape:
        return math.nan, math.nan, math.nan
    with np.errstate(invalid="ignore"):
        return mean_interval(a - b, level)


def format_values(values) -> str:
    """Per-seed values as one text field (space-separated, each as Python writes a float, so
    that reading it back gives the same numbers): the results' ``seed_scores`` column."""
    return " ".join(repr(float(v)) for v in np.asarray(values, np.float64).ravel())


def parse_values(text) -> np.ndarray:
    """The per-seed values of a ``seed_scores`` field; an empty or missing field gives an
    empty array."""
    if not isinstance(text, str) or not text.strip():
        return np.empty(0)
    return np.array([float(v) for v in text.split()], np.float64)
