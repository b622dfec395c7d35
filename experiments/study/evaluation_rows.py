"""The result rows of one evaluation: every metric over the K reference seeds.

For each metric of the evaluation's effect (``experiments.measure.seed_scores``):

- ``score`` is the mean over the seeds of the real-time render scored against each seed,
  ``ci_low`` / ``ci_high`` its 95% interval, ``seed_scores`` the per-seed scores (as text,
  ``seed_statistics.format_values``);
- ``noise_floor`` is the mean over the pairs of seeds, ``noise_floor_ci_low`` /
  ``noise_floor_ci_high`` its interval (NaN with two seeds), ``noise_floor_exact`` whether
  every pair agrees perfectly (an analytic reference term);
- ``debiased_score`` with ``debiased_ci_low`` / ``debiased_ci_high``: RMSE, PSNR and relMSE
  with the reference's variance removed (NaN for the other metrics);
- ``resolved`` by the rule of ``experiments.measure.flags``;
- ``time``: an animation frame's water.time (NaN for a still evaluation).

The floors depend only on the reference renders, the effect and its metrics, so one process
computes each once and reuses it for every variant measured against the same seeds.
"""

from __future__ import annotations

import functools

from experiments.measure.effects import EFFECTS, buffers_needed, load_buffers
from experiments.measure.seed_scores import floors_over_seeds, scores_over_seeds
from experiments.runs.cache import read_meta, render_dir
from experiments.study import results
from experiments.study.plan import Evaluation, Plan


def realtime_ms(meta: dict, key: str) -> float:
    """``warm_ms`` or ``cold_ms`` of a real-time render's meta (NaN when it has neither; a
    render directory without ``warm_ms`` falls back on its ``total_ms``)."""
    value = meta.get(key, meta.get("total_ms") if key == "warm_ms" else None)
    return float("nan") if value is None else float(value)


@functools.lru_cache(maxsize=64)
def _floors(effect_name: str, metrics: tuple[str, ...], directories: tuple[str, ...]):
    effect = EFFECTS[effect_name]
    stems = buffers_needed(effect, metrics)
    return floors_over_seeds(effect, [load_buffers(d, stems) for d in directories], metrics)


def evaluate(plan: Plan, evaluation: Evaluation, cache_dir) -> list[dict]:
    """The rows of one evaluation; ``realtime_ms`` is the real-time render's median warm
    frame, ``realtime_cold_ms`` its cold first frame, ``reference_s`` the first seed's time."""
    effect = EFFECTS[evaluation.effect]
    stems = buffers_needed(effect, evaluation.metrics)
    rt_spec = plan.renders[evaluation.realtime]
    reference_dirs = tuple(str(render_dir(cache_dir, plan.renders[key]))
                           for key in evaluation.references)
    references = [load_buffers(d, stems) for d in reference_dirs]
    scores = scores_over_seeds(effect, load_buffers(render_dir(cache_dir, rt_spec), stems),
                               references, evaluation.metrics)
    floors = _floors(evaluation.effect, tuple(evaluation.metrics), reference_dirs)
    rt_meta = read_meta(cache_dir, rt_spec)
    ref_meta = read_meta(cache_dir, plan.renders[evaluation.references[0]])
    rows = []
    for metric in evaluation.metrics:
        score, floor = scores[metric], floors[metric]
        rows.append({
            "study": evaluation.study, "scene": evaluation.scene, "effect": evaluation.effect,
            "variant": evaluation.variant, "parameter": evaluation.parameter,
            "value": evaluation.value,
            "time": float("nan") if evaluation.time is None else evaluation.time,
            **results.score_columns(metric, score, floor),
            "realtime_ms": realtime_ms(rt_meta, "warm_ms"),
            "realtime_cold_ms": realtime_ms(rt_meta, "cold_ms"),
            "reference_s": float(ref_meta.get("total_ms", float("nan"))) / 1000.0,
            "realtime_hash": evaluation.realtime,
            "reference_hash": evaluation.references[0],
            "noise_hash": evaluation.references[1],
            "reference_hashes": " ".join(evaluation.references),
            "versions": results.package_versions(),
        })
    return rows
