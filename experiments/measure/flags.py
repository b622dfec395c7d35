"""Worse-than-seed flags: an improved variant that scores worse than the report's technique.

A variant row is *worse than seed* when, against the seed row of the same scene, effect,
metric, parameter and value (the same reference renders, hence the same noise floor),

    error(score) - error(seed score) > error(noise floor)

on the metric's error scale, where 0 is a perfect match and larger is worse:

- metrics where lower is better (MAE, RMSE, FLIP, CIEDE2000, relMSE, position and normal
  error, false shadow and false light): the score itself; the noise floor is the same metric
  between two reference seeds, the error that noise alone makes;
- SSIM: 1 - SSIM (the floor 1 - SSIM between the seeds);
- PSNR: the mean-square error it stands for, 10^(-PSNR/10) (peak 1; an infinite PSNR is 0).

Where the two rows carry different floors, the larger counts. A NaN score or floor, a seed row
that is missing, and every ``seed`` row give ``False``. Other metrics where higher is better
have no error scale here and are never flagged.

``WORSE_MARK`` is the mark every table puts after a flagged score.

Example::

    >>> table["worse_than_seed"] = worse_than_seed(table)
    >>> print("\\n".join(flag_lines(table)))
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from experiments.measure.metrics import METRICS

WORSE_MARK = "\u2020"  # dagger
NOTE = (f"{WORSE_MARK} marks a variant whose error exceeds the seed's by more than the "
        "noise floor (same scene, effect, metric and sweep point).")
KEYS = ["scene", "effect", "metric", "parameter", "value"]


def error_scale(metric: str, values) -> np.ndarray:
    """``values`` of ``metric`` on a scale where 0 is perfect and larger is worse (NaN where
    the metric has no such scale)."""
    values = np.asarray(values, np.float64)
    if metric == "ssim":
        return 1.0 - values
    if metric == "psnr":
        with np.errstate(over="ignore"):
            return np.power(10.0, -values / 10.0)
    info = METRICS.get(metric)
    if info is None or info.higher_is_better:
        return np.full(values.shape, np.nan)
    return values


def is_worse(metric: str, score, seed_score, noise_floor, seed_noise_floor=None) -> np.ndarray:
    """The flag's rule on arrays (or scalars): error(score) - error(seed) > error(floor)."""
    floor = error_scale(metric, noise_floor)
    if seed_noise_floor is not None:
        floor = np.fmax(floor, error_scale(metric, seed_noise_floor))
    with np.errstate(invalid="ignore"):
        excess = error_scale(metric, score) - error_scale(metric, seed_score)
        return np.asarray(excess > floor, bool) & np.isfinite(floor)


def with_seed_scores(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` with ``seed_score`` and ``seed_noise_floor``: the seed row's at the same scene,
    effect, metric, parameter and value (NaN where there is none). Keeps the row order."""
    seeds = (table[table.variant == "seed"][KEYS + ["score", "noise_floor"]]
             .drop_duplicates(KEYS)
             .rename(columns={"score": "seed_score", "noise_floor": "seed_noise_floor"}))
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
