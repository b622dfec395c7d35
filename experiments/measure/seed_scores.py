"""One effect's scores and noise floors over K reference seeds, with their intervals.

``scores_over_seeds`` scores one real-time render's buffers against every seed's; the score is
the mean over seeds, its interval Student's t over them, and the squared-error metrics also get
their debiased score (``experiments.measure.debiased``). ``floors_over_seeds`` scores every pair
of seeds i < j (seed j against seed i as the reference); the floor is the mean over pairs with
the jackknife interval of ``experiments.measure.seed_statistics``. Every interval is clipped to
the values the metric can take (``MetricInfo.valid``: an error is never below 0, an SSIM never
above 1), which keeps the true value inside it. A floor is *exact* when
every pair matches perfectly (error 0 on the metric's error scale): the reference term is
analytic, and the floor is not noise.

Both take plain dicts of arrays (buffer stem -> array), as ``effects.compare`` does.

Example::

    >>> floors = floors_over_seeds(EFFECTS["fresnel"], [ref0, ref1, ref2])
    >>> floors["mae"].exact
    True
    >>> scores_over_seeds(EFFECTS["fresnel"], test, [ref0, ref1, ref2])["mae"].score
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from experiments.measure.debiased import DEBIASED_METRICS, debiased_score
from experiments.measure.effects import Effect, compare
from experiments.measure.flags import error_scale
from experiments.measure.metrics import METRICS
from experiments.measure.seed_statistics import mean_interval, pair_mean_interval, seed_pairs

NAN = math.nan


def clipped(metric: str, low: float, high: float) -> tuple[float, float]:
    """An interval's ends within the metric's valid values (NaN ends stay NaN)."""
    lowest, highest = METRICS[metric].valid if metric in METRICS else (-math.inf, math.inf)
    return (low if math.isnan(low) else min(max(low, lowest), highest),
            high if math.isnan(high) else min(max(high, lowest), highest))


@dataclass(frozen=True)
class SeedScore:
    per_seed: tuple[float, ...]  # against each reference seed, in order
    score: float  # their mean
    low: float  # 95% interval (NaN where undefined)
    high: float
    debiased: float = NAN  # squared-error metrics only (DEBIASED_METRICS)
    debiased_low: float = NAN
    debiased_high: float = NAN


@dataclass(frozen=True)
class NoiseFloor:
    value: float  # mean over the pairs of seeds
    low: float  # 95% interval (NaN with two seeds: one pair)
    high: float
    exact: bool  # every pair agrees perfectly: an analytic reference term
    pairs: int


def scores_over_seeds(effect: Effect, test: dict, references: list[dict], metric_names=None
                      ) -> dict[str, SeedScore]:
    """Per metric: the scores of ``test`` against each of the ``references`` (K >= 1)."""
    names = tuple(metric_names) if metric_names is not None else effect.metrics
    per_seed = [compare(effect, test, reference, names) for reference in references]
    out = {}
    for name in names:
        values = tuple(float(s[name]) for s in per_seed)
        score, low, high = mean_interval(values)
        debiased = (NAN, NAN, NAN)
        if name in DEBIASED_METRICS and len(references) >= 2:
            estimate, debiased_low, debiased_high = debiased_score(effect, name, test,
                                                                   references)
            debiased = (estimate, *clipped(name, debiased_low, debiased_high))
        out[name] = SeedScore(values, score, *clipped(name, low, high), *debiased)
    return out


def floors_over_seeds(effect: Effect, references: list[dict], metric_names=None
                      ) -> dict[str, NoiseFloor]:
    """Per metric: the noise floor over every pair of the K >= 2 ``references``."""
    names = tuple(metric_names) if metric_names is not None else effect.metrics
    count = len(references)
    pairs = seed_pairs(count)
    by_pair = {(i, j): compare(effect, references[j], references[i], names) for i, j in pairs}
    out = {}
    for name in names:
        values = {pair: float(scores[name]) for pair, scores in by_pair.items()}
        value, low, high = pair_mean_interval(values, count) if pairs else (NAN, NAN, NAN)
        low, high = clipped(name, low, high)
        errors = error_scale(name, np.array(list(values.values()), np.float64))
        exact = bool(errors.size) and bool(np.all(errors == 0.0))
        out[name] = NoiseFloor(value, low, high, exact, len(pairs))
    return out
