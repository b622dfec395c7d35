"""Statistics over a sample of scenes: bootstrap intervals, paired differences, the Wilcoxon
signed-rank test, and better / worse / neither beyond each scene's noise floor.

Every function takes plain numpy arrays (one value per scene) and is deterministic: the
bootstrap draws its resamples from ``numpy.random.default_rng(seed)`` with a fixed default
``SEED``, so a table computed twice is the same table. NaN values are missing scenes and are
left out; the functions never warn.

The bootstrap is the percentile bootstrap: ``RESAMPLES`` resamples of the n values with
replacement, the statistic of each, and the ``(1 - level) / 2`` and ``(1 + level) / 2``
percentiles of those as the interval, taken as order statistics (no interpolation, so an
infinite score such as the PSNR of identical images stays infinite).

``RESAMPLES`` is 10,000: each end of a 95% interval then rests on the 250 resampled statistics
beyond it, so that the endpoint's own Monte Carlo error is a small fraction of the interval's
width (Efron and Tibshirani ask for at least 1,000 for percentile intervals), while resampling
runs in chunks of bounded memory (``_CHUNK_VALUES`` values at once).

Example::

    >>> low, high = bootstrap_ci(scores, np.median)
    >>> estimate, low, high = paired_difference_ci(variant_scores, seed_scores)
    >>> wilcoxon_p(variant_scores - seed_scores)
    >>> better, worse, neither = better_worse_neither("ssim", score, seed, floor, seed_floor)
"""

from __future__ import annotations

import math

import numpy as np
import scipy.stats

from experiments.measure.flags import is_worse, is_worse_by_seeds
from experiments.measure.seed_statistics import parse_values

RESAMPLES = 10_000
SEED = 0
LEVEL = 0.95
_CHUNK_VALUES = 1 << 21  # resampled values held at once (16 MiB of float64)


def present(values) -> np.ndarray:
    """``values`` as a 1-D float array without its NaN entries (the missing scenes)."""
    values = np.asarray(values, np.float64).ravel()
    return values[~np.isnan(values)]


def resampled_statistics(statistic, *samples, resamples: int = RESAMPLES,
                         seed: int = SEED) -> np.ndarray:
    """``statistic`` of ``resamples`` bootstrap resamples of the paired ``samples`` (1-D arrays
    of one length n, resampled with the same indices); ``statistic(*arrays)`` takes arrays of
    shape (k, n) and returns k values. Resamples are drawn in chunks to bound memory."""
    samples = [np.asarray(s, np.float64) for s in samples]
    n = len(samples[0])
    if any(len(s) != n for s in samples):
        raise ValueError(f"paired samples differ in length: {[len(s) for s in samples]}")
    if n == 0:
        return np.full(resamples, np.nan)
    rng = np.random.default_rng(seed)
    chunk = max(1, _CHUNK_VALUES // n)
    out = np.empty(resamples)
    for start in range(0, resamples, chunk):
        count = min(chunk, resamples - start)
        indices = rng.integers(0, n, size=(count, n))
        with np.errstate(invalid="ignore"):  # inf - inf: an undefined statistic, NaN
            out[start:start + count] = statistic(*(s[indices] for s in samples))
    return out


def percentile_interval(statistics, level: float = LEVEL) -> tuple[float, float]:
    """The ``level`` percentile interval of resampled statistics; resamples whose statistic is
    undefined (NaN) are left out, and (NaN, NaN) when none is defined."""
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must lie in (0, 1), not {level}")
    statistics = present(statistics)
    if statistics.size == 0:
        return math.nan, math.nan
    tail = (1.0 - level) / 2.0
    low, high = np.quantile(statistics, [tail, 1.0 - tail], method="inverted_cdf")
    return float(low), float(high)


def bootstrap_ci(values, statistic=np.median, *, level: float = LEVEL,
                 resamples: int = RESAMPLES, seed: int = SEED) -> tuple[float, float]:
    """Percentile bootstrap interval of ``statistic`` (``np.median``, ``np.mean``, or any
    function taking ``axis``) over the present ``values``; (NaN, NaN) when none is."""
    values = present(values)
    if values.size == 0:
        return math.nan, math.nan
    resampled = resampled_statistics(lambda x: statistic(x, axis=1), values,
                                     resamples=resamples, seed=seed)
    return percentile_interval(resampled, level)


def paired_differences(variant, seed_scores) -> np.ndarray:
    """``variant - seed_scores`` per scene, for the scenes where both are present and the
    difference is defined (two infinite scores, such as the PSNR of two exact images, have
    none)."""
    with np.errstate(invalid="ignore"):
        differences = np.asarray(variant, np.float64) - np.asarray(seed_scores, np.float64)
    return present(differences)


def paired_difference_ci(variant, seed_scores, statistic=np.median, *, level: float = LEVEL,
                         resamples: int = RESAMPLES, seed: int = SEED
                         ) -> tuple[float, float, float]:
    """(``statistic`` of the per-scene differences ``variant - seed_scores``, its bootstrap
    interval): the scenes are resampled as pairs, so the interval keeps what the two share.
    NaN throughout when no scene has both."""
    differences = paired_differences(variant, seed_scores)
    if differences.size == 0:
        return math.nan, math.nan, math.nan
    low, high = bootstrap_ci(differences, statistic, level=level, resamples=resamples,
                             seed=seed)
    with np.errstate(invalid="ignore"):
        return float(statistic(differences)), low, high


def wilcoxon_p(differences) -> float:
    """Two-sided Wilcoxon signed-rank p-value that the per-scene differences are centred on 0.

    Zero differences carry no sign and are dropped (Wilcoxon's own treatment), and NaN ones are
    missing scenes. Every difference 0 is no evidence of a difference: p = 1. No difference at
    all: NaN. A tiny n gives scipy's exact p-value, which cannot be small (with n nonzero
    differences it is at least 2 / 2^n), so tiny samples are never significant.
    """
    differences = present(differences)
    if differences.size == 0:
        return math.nan
    nonzero = differences[differences != 0.0]
    if nonzero.size == 0:
        return 1.0
    return float(scipy.stats.wilcoxon(nonzero).pvalue)


def better_worse_neither(metric: str, score, seed_score, noise_floor, seed_noise_floor=None,
                         per_seed=None, seed_per_seed=None
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Three bool arrays, one entry per scene: the variant's ``score`` is *better* than the
    seed's, *worse*, or *neither*, by the worse-than-seed rule of the results table
    (``experiments.measure.flags``); better is the same rule with the two swapped.

    With ``per_seed`` and ``seed_per_seed`` (each scene's ``seed_scores`` fields) a scene
    whose two rows hold per-seed scores of one length is judged by the paired test over the
    seeds (``flags.is_worse_by_seeds``); otherwise by error(score) - error(seed) >
    error(floor), the larger of the two floors. A missing score or floor, or a metric without
    an error scale, is neither.
    """
    worse = np.atleast_1d(is_worse(metric, score, seed_score, noise_floor, seed_noise_floor))
    floors = (seed_noise_floor, noise_floor) if seed_noise_floor is not None else (noise_floor,)
    better = np.atleast_1d(is_worse(metric, seed_score, score, *floors))
    if per_seed is not None and seed_per_seed is not None:
        for i, (mine, theirs) in enumerate(zip(per_seed, seed_per_seed)):
            mine, theirs = parse_values(mine), parse_values(theirs)
            if mine.size and mine.shape == theirs.shape:
                worse[i] = is_worse_by_seeds(metric, mine, theirs)
                better[i] = is_worse_by_seeds(metric, theirs, mine)
    return better, worse, ~(better | worse)
