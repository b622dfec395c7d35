"""The two verdicts on a score, stated once: *resolved* and *worse than seed*.

Both are read on the metric's error scale (below), where 0 is a perfect match and larger is
worse, and both are tests over the K reference seeds (``experiments.measure.seed_statistics``
gives the intervals):

- a score is **resolved** when its interval lies wholly above the noise floor's: the lower end
  of error(score)'s interval exceeds the upper end of error(floor)'s. An interval that is not
  defined (one value, or a floor from a single pair of seeds) counts as its point; a floor
  that is exactly 0 because the reference term is analytic (``noise_floor_exact``) is the
  point 0, so any error beyond it resolves.
- a variant row is **worse than seed** when the interval of the per-seed paired difference
  error(variant, R_k) - error(seed, R_k), against the seed row of the same scene, effect,
  metric, parameter and value (the same reference seeds), lies wholly above 0. Where the rows
  carry no per-seed scores (a table written by a single comparison), the paired difference is
  one number and the rule falls back on ``error(score) - error(seed) > error(floor)``, the
  larger of the two floors.

The error scale:

- metrics where lower is better (MAE, RMSE, FLIP, CIEDE2000, relMSE, position and normal
  error, false shadow and false light): the score itself; the noise floor is the same metric
  between two reference seeds, the error that noise alone makes;
- similarities with a best value (the top of ``MetricInfo.valid``): how far below it, so
  SSIM's 1 - SSIM (the floor 1 - SSIM between the seeds) and ColorVideoVDP's 10 - JOD
  (``experiments.measure.video_metric``), the JODs below identical videos;
- PSNR: the mean-square error it stands for, 10^(-PSNR/10) (peak 1; an infinite PSNR is 0).

A NaN score or floor, a seed row that is missing, and every ``seed`` row give ``False``. A
metric where higher is better and no best value exists has no error scale here and is never
flagged.

``WORSE_MARK`` is the mark every table puts after a flagged score.

Example::

    >>> table["worse_than_seed"] = worse_than_seed(table)
    >>> print("\\n".join(flag_lines(table)))
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from experiments.measure.metrics import METRICS
from experiments.measure.seed_statistics import mean_interval, parse_values

WORSE_MARK = "\u2020"  # dagger
NOTE = (f"{WORSE_MARK} marks a variant whose error exceeds the seed's: the 95% interval of "
        "the per-seed paired difference lies above 0 (same scene, effect, metric and sweep "
        "point).")
KEYS = ["scene", "effect", "metric", "parameter", "value"]


def error_scale(metric: str, values) -> np.ndarray:
    """``values`` of ``metric`` on a scale where 0 is perfect and larger is worse (NaN where
    the metric has no such scale)."""
    values = np.asarray(values, np.float64)
    if metric == "psnr":
        with np.errstate(over="ignore"):
            return np.power(10.0, -values / 10.0)
    info = METRICS.get(metric)
    if info is None:
        return np.full(values.shape, np.nan)
    if info.higher_is_better:  # a similarity with a best value: how far below it
        best = info.valid[1]
        return best - values if np.isfinite(best) else np.full(values.shape, np.nan)
    return values


def error_bounds(metric: str, estimate, low, high) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) end of an interval on the error scale; where the interval is not
    defined (NaN ends), both are the error of the point ``estimate``."""
    point = error_scale(metric, estimate)
    a, b = error_scale(metric, low), error_scale(metric, high)
    defined = ~(np.isnan(a) | np.isnan(b))
    return np.where(defined, np.fmin(a, b), point), np.where(defined, np.fmax(a, b), point)


def is_resolved(metric: str, score, score_low, score_high, floor, floor_low, floor_high
                ) -> np.ndarray:
    """The resolved rule on arrays (or scalars): error(score)'s interval above error(floor)'s."""
    score_error_low, _ = error_bounds(metric, score, score_low, score_high)
    _, floor_error_high = error_bounds(metric, floor, floor_low, floor_high)
    with np.errstate(invalid="ignore"):
        return np.asarray(score_error_low > floor_error_high, bool)


def resolved(metric: str, score: float, noise_floor: float) -> bool:
    """The resolved rule for a score and a floor without intervals (one comparison)."""
    nan = float("nan")
    return bool(is_resolved(metric, score, nan, nan, noise_floor, nan, nan))


def is_worse_by_seeds(metric: str, variant_per_seed, seed_per_seed) -> bool:
    """The worse rule on per-seed scores: the paired difference's interval lies above 0."""
    variant_per_seed = np.asarray(variant_per_seed, np.float64)
    seed_per_seed = np.asarray(seed_per_seed, np.float64)
    if variant_per_seed.size == 0 or variant_per_seed.shape != seed_per_seed.shape:
        return False
    with np.errstate(invalid="ignore"):
        differences = error_scale(metric, variant_per_seed) - error_scale(metric, seed_per_seed)
    estimate, low, _ = mean_interval(differences)
    low = estimate if np.isnan(low) and differences.size == 1 else low
    return bool(low > 0.0)


def is_worse(metric: str, score, seed_score, noise_floor, seed_noise_floor=None) -> np.ndarray:
    """The rule without per-seed scores, on arrays (or scalars): error(score) - error(seed) >
    error(floor), the larger floor of the two."""
    floor = error_scale(metric, noise_floor)
    if seed_noise_floor is not None:
        floor = np.fmax(floor, error_scale(metric, seed_noise_floor))
    with np.errstate(invalid="ignore"):
        excess = error_scale(metric, score) - error_scale(metric, seed_score)
        return np.asarray(excess > floor, bool) & np.isfinite(floor)


def with_seed_scores(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` with ``seed_score`` and ``seed_noise_floor``: the seed row's at the same scene,
    effect, metric, parameter and value (NaN where there is none). Keeps the row order."""
    columns = ["score", "noise_floor"] + (["seed_scores"] if "seed_scores" in table else [])
    seeds = (table[table.variant == "seed"][KEYS + columns]
             .drop_duplicates(KEYS)
             .rename(columns={"score": "seed_score", "noise_floor": "seed_noise_floor",
                              "seed_scores": "seed_row_seed_scores"}))
    merged = table.reset_index(drop=True).merge(seeds, on=KEYS, how="left")
    merged.index = table.index
    return merged


def worse_than_seed(table: pd.DataFrame) -> pd.Series:
    """One bool per row of a results table (``False`` on seed rows)."""
    if table.empty:
        return pd.Series([], index=table.index, dtype=bool)
    merged = with_seed_scores(table)
    flags = np.zeros(len(merged), bool)
    for metric, rows in merged.groupby("metric", sort=False):
        positions = merged.index.get_indexer(rows.index)
        flags[positions] = is_worse(metric, rows.score, rows.seed_score, rows.noise_floor,
                                    rows.seed_noise_floor)
        if "seed_scores" not in merged:
            continue
        for position, variant, seed in zip(positions, rows.seed_scores,
                                           rows.seed_row_seed_scores):
            variant, seed = parse_values(variant), parse_values(seed)
            if variant.size and variant.shape == seed.shape:  # per-seed scores: the test
                flags[position] = is_worse_by_seeds(metric, variant, seed)
    flags &= (merged.variant != "seed").to_numpy()
    return pd.Series(flags, index=table.index, dtype=bool)


def flag_lines(table: pd.DataFrame) -> list[str]:
    """One line per flagged (scene, effect, variant, metric): the baseline scores if the
    baseline is flagged, and the sweep points that are."""
    if table.empty:
        return []
    flags = table["worse_than_seed"] if "worse_than_seed" in table else worse_than_seed(table)
    flagged = with_seed_scores(table)[flags.astype(bool).to_numpy()]
    lines = []
    for (scene, effect, variant, metric), rows in flagged.groupby(
            ["scene", "effect", "variant", "metric"], sort=True):
        parts = []
        for row in rows.itertuples():
            where = "baseline" if row.parameter == "" else f"{row.parameter}={row.value}"
            parts.append(f"{where}: {row.score:.4g} vs seed {row.seed_score:.4g} "
                         f"(noise floor {row.noise_floor:.3g})")
        lines.append(f"worse than seed: {scene} {effect} {variant} {metric}: "
                     + "; ".join(parts))
    return lines
