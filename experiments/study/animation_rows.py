"""The temporal rows of an animation: one ``flicker`` row per scene, effect and variant.

The score, its interval, the noise floor with its interval and exactness, and the debiased
score are those of ``experiments.measure.temporal`` over the frames of the
``TemporalEvaluation``, each frame read once and dropped after its pair; ``seed_scores`` holds
the per-seed scores F_k (against the k-th seed of every frame), so that ``worse_than_seed``
pairs a variant with the seed by seeds as for every other row; ``resolved`` is the one rule
of ``experiments.measure.flags``. ``time`` is NaN; ``realtime_ms`` is the mean warm frame time
over the frames, ``realtime_cold_ms`` the first frame's cold time and ``reference_s`` the mean
over frames of the first seed's time. The rows name no single render: the hash columns are "".
"""

from __future__ import annotations

import math

import numpy as np

from experiments.measure.effects import EFFECTS, load_buffers
from experiments.measure.temporal import FLICKER, EffectFlicker, SequenceScore
from experiments.runs.cache import read_meta, render_dir
from experiments.study import results
from experiments.study.evaluation_rows import realtime_ms
from experiments.study.plan import Plan, TemporalEvaluation


def temporal_stems(effect_name: str) -> set[str]:
    """The buffers the temporal score of an effect reads: its buffer and its mask."""
    effect = EFFECTS[effect_name]
    return {effect.buffer} | ({effect.mask} if effect.mask else set())


def evaluate_temporal(plan: Plan, evaluation: TemporalEvaluation, cache_dir) -> list[dict]:
    """The ``flicker`` row of one scene, effect and variant."""
    effect = EFFECTS[evaluation.effect]
    stems = temporal_stems(evaluation.effect)
    seeds = len(evaluation.frames[0].references)
    flicker = EffectFlicker(effect, seeds)
    for frame in evaluation.frames:
        flicker.add_frame(load_buffers(render_dir(cache_dir, plan.renders[frame.realtime]),
                                       stems),
                          [load_buffers(render_dir(cache_dir, plan.renders[key]), stems)
                           for key in frame.references])
    return [sequence_row(plan, evaluation, cache_dir, FLICKER, flicker.result())]


def sequence_row(plan: Plan, evaluation: TemporalEvaluation, cache_dir, metric: str,
                 score: SequenceScore) -> dict:
    """The result row of a score over a whole frame sequence (``flicker``, ``jod``): the
    score's columns (``results.score_columns``; debiased NaN where the metric has none) and
    the frames' timings."""
    return {
        "study": evaluation.study, "scene": evaluation.scene, "effect": evaluation.effect,
        "variant": evaluation.variant, "parameter": evaluation.parameter,
        "value": evaluation.value, "time": math.nan,
        **results.score_columns(metric, score.seeds, score.floor),
        **frame_timings(plan, evaluation, cache_dir),
        "realtime_hash": "", "reference_hash": "", "noise_hash": "", "reference_hashes": "",
        "versions": results.package_versions(),
    }


def frame_timings(plan: Plan, evaluation: TemporalEvaluation, cache_dir) -> dict:
    """The timing columns of a temporal row (see the module's docstring)."""
    warm, reference_s = [], []
    for frame in evaluation.frames:
        warm.append(realtime_ms(read_meta(cache_dir, plan.renders[frame.realtime]), "warm_ms"))
        meta = read_meta(cache_dir, plan.renders[frame.references[0]])
        reference_s.append(float(meta.get("total_ms", math.nan)) / 1000.0)
    cold = realtime_ms(read_meta(cache_dir, plan.renders[evaluation.frames[0].realtime]),
                       "cold_ms")
    return {"realtime_ms": _mean(warm), "realtime_cold_ms": cold,
            "reference_s": _mean(reference_s)}


def _mean(values) -> float:
    values = np.asarray(values, np.float64)
    return float(values.mean()) if values.size and np.isfinite(values).all() else math.nan
