"""What drives each error over a population: sensitivity of a score to each drawn parameter.

Per effect x variant x the effect's primary metric (``Effect.primary_metric``, the first of its
metrics) x drawn parameter, three estimates with intervals, on the scenes that have a score:

- ``spearman``: Spearman's rank correlation between the parameter and the score, with the
  percentile bootstrap interval of ``experiments.measure.intervals`` (scenes resampled as
  pairs). Signed: it says in which direction the score moves.
- ``delta``: Borgonovo's moment-independent delta, and ``S1``: the first-order (Sobol')
  variance share, both from SALib's given-data estimator ``SALib.analyze.delta.analyze``
  (Plischke, Borgonovo and Smith 2013), each with SALib's interval, estimate -/+ its ``_conf``
  half-width. ``delta`` is SALib's ``delta_raw``: the bias-reduced estimate bootstrapped on the
  data as they are, which for a space-filling design is already balanced.

Why these estimators: a population is a scrambled Sobol' (or Latin hypercube) design, one score
per point, not Saltelli's cross-sampled matrices that ``SALib.analyze.sobol`` needs; the
given-data estimators partition the sample by each parameter's ranks and so work on any sample,
including this one, at no extra renders.

SALib computes its bin-balanced delta too (not reported), whose bootstrap draws evenly from
bins of the parameter's range holding at least ``_SALIB_MIN_CLASS`` scenes each: the bins are
one per ``DELTA_MIN_SCENES`` scenes, from 2 to 10, and below ``DELTA_MIN_SCENES`` scenes there
is no estimate. SALib's notices about its bins go no further than the call.

A choice parameter (values that are not numbers) is encoded as the index of its value among the
values drawn, sorted. Where an estimate is undefined it is NaN: a constant parameter or score,
too few scenes, or a sample SALib cannot partition. The score is the variant's own score in the
metric's units (not its difference to seed), on the ``n`` scenes where it is finite.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import SALib
import scipy.stats
from SALib.analyze import delta as salib_delta

from experiments.measure.effects import EFFECTS
from experiments.measure.intervals import (
    LEVEL,
    RESAMPLES,
    SEED,
    percentile_interval,
    resampled_statistics,
)

METHODS = ("spearman", "delta", "S1")
COLUMNS = ("effect", "variant", "metric", "parameter", "method", "estimate", "ci_low",
           "ci_high", "n")
_SALIB_MIN_CLASS = 10  # SALib's smallest class of the balanced bootstrap below 2,000 scenes
DELTA_MIN_SCENES = 2 * _SALIB_MIN_CLASS
DELTA_SEED = 1  # SALib seeds numpy's global generator only with a seed that is not 0
DELTA_RESAMPLES = 100  # SALib's default bootstrap count for its intervals
_SALIB_DIR = str(Path(SALib.__file__).resolve().parent)


def encoded_design(design: pd.DataFrame, keys) -> pd.DataFrame:
    """The drawn values of ``keys`` as floats, one row per label (the index); a column of
    choices that are not numbers becomes the index of each value in the sorted drawn values."""
    encoded = {}
    for key in keys:
        column = design[key]
        if pd.api.types.is_numeric_dtype(column) and not pd.api.types.is_bool_dtype(column):
            encoded[key] = column.astype("float64").to_numpy()
        else:
            values = column.astype(str)
            order = {value: index for index, value in enumerate(sorted(set(values)))}
            encoded[key] = values.map(order).astype("float64").to_numpy()
    return pd.DataFrame(encoded, index=design["label"].astype(str).to_numpy())


def _rowwise_spearman(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Spearman's rho of each row pair (NaN where a row is constant)."""
    rx = scipy.stats.rankdata(x, axis=1)
    ry = scipy.stats.rankdata(y, axis=1)
    rx -= rx.mean(axis=1, keepdims=True)
    ry -= ry.mean(axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (rx * ry).sum(axis=1) / np.sqrt((rx * rx).sum(axis=1) * (ry * ry).sum(axis=1))


def spearman_ci(x, y, *, level: float = LEVEL, resamples: int = RESAMPLES,
                seed: int = SEED) -> tuple[float, float, float]:
    """(Spearman's rho of ``x`` and ``y``, its percentile bootstrap interval over the scenes
    resampled as pairs, resamples where either is constant left out); NaN when either is
    constant."""
    x, y = np.asarray(x, np.float64), np.asarray(y, np.float64)
    if x.size < 2 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return math.nan, math.nan, math.nan
    estimate = float(_rowwise_spearman(x[None], y[None])[0])
    resampled = resampled_statistics(_rowwise_spearman, x, y, resamples=resamples, seed=seed)
    low, high = percentile_interval(resampled, level)
    return estimate, low, high


def delta_indices(x: np.ndarray, y: np.ndarray) -> dict[str, np.ndarray]:
    """SALib's ``delta`` and ``S1`` of the columns of ``x`` (scenes x parameters) for the
    scores ``y``: per name an array of (estimate, ci_low, ci_high) rows, NaN where undefined.
    Numpy's global random state and the warnings settings are as before the call."""
    x, y = np.asarray(x, np.float64), np.asarray(y, np.float64)
    out = {name: np.full((x.shape[1], 3), np.nan) for name in ("delta", "S1")}
    if len(y) < DELTA_MIN_SCENES or np.ptp(y) == 0:
        return out
    varying = [i for i in range(x.shape[1]) if np.ptp(x[:, i]) > 0]
    if not varying:
        return out
    names = [f"x{i}" for i in varying]  # SALib forbids some suffixes in names
    problem = {"num_vars": len(varying), "names": names,
               "bounds": [[x[:, i].min(), x[:, i].max()] for i in varying]}
    bins = min(10, max(2, len(y) // DELTA_MIN_SCENES))  # twice SALib's least class, on average
    result = _quiet_salib(lambda: salib_delta.analyze(
        problem, x[:, varying], y, num_resamples=DELTA_RESAMPLES, seed=DELTA_SEED,
        bins_specs={name: bins for name in names}))
    if result is None:
        return out
    for name, key in (("delta", "delta_raw"), ("S1", "S1")):
        estimate = np.asarray(result[key], np.float64)
        half = np.asarray(result[f"{key}_conf"], np.float64)
        out[name][varying] = np.column_stack([estimate, estimate - half, estimate + half])
    return out


def _quiet_salib(analyze):
    """Run ``analyze()``, keeping SALib's own notices (a bin merged, raw and balanced deltas
    apart, a parameter it cannot partition: it sets its own warnings filter and format, and
    seeds numpy's global generator) out of the caller's state; any other warning is re-raised
    as usual. None when SALib cannot estimate the sample at all."""
    # SALib draws from numpy's legacy global generator: its state is saved and put back
    state, formatwarning = np.random.get_state(), warnings.formatwarning  # noqa: NPY002
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")  # every warning recorded, then sorted below
            try:
                result = analyze()
            except (ValueError, np.linalg.LinAlgError):  # a degenerate sample
                result = None
    finally:
        np.random.set_state(state)  # noqa: NPY002
        warnings.formatwarning = formatwarning
    for warning in caught:
        if not (issubclass(warning.category, UserWarning)
                and str(Path(warning.filename).resolve()).startswith(_SALIB_DIR)):
            warnings.warn_explicit(warning.message, warning.category, warning.filename,
                                   warning.lineno, source=warning.source)
    return result


def sensitivity_table(population: pd.DataFrame, design: pd.DataFrame, keys) -> pd.DataFrame:
    """The sensitivity rows (``COLUMNS``) of a population table (results rows at the scenes'
    own values) and its design (``label`` and one column per drawn key)."""
    keys = list(keys)
    x_all = encoded_design(design, keys)
    rows = []
    for (effect, variant), group in population.groupby(["effect", "variant"], sort=False):
        if effect not in EFFECTS:
            continue
        metric = EFFECTS[effect].primary_metric
        scored = group[(group.metric == metric) & np.isfinite(group.score)]
        scored = scored[scored.scene.astype(str).isin(x_all.index)]
        scored = scored.drop_duplicates("scene")
        if scored.empty:
            continue
        x = x_all.loc[scored.scene.astype(str)].to_numpy()
        y = scored.score.to_numpy(np.float64)
        deltas = delta_indices(x, y)
        for i, key in enumerate(keys):
            estimates = {"spearman": spearman_ci(x[:, i], y),
                         "delta": deltas["delta"][i], "S1": deltas["S1"][i]}
            for method in METHODS:
                estimate, low, high = (float(v) for v in estimates[method])
                rows.append({"effect": effect, "variant": variant, "metric": metric,
                             "parameter": key, "method": method, "estimate": estimate,
                             "ci_low": low, "ci_high": high, "n": len(y)})
    return pd.DataFrame(rows, columns=list(COLUMNS))
