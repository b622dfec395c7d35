"""Knob calibration: the seed technique of one effect at its best knobs against the reference.

``tune_knobs`` minimises the error of the effect's primary metric (``experiments.measure.effects``:
SSIM for reflection and refraction, where the error is 1 - SSIM; MAE for absorption, caustics
and shadows) over the effect's knobs (``experiments.study.knobs``), re-rendering the
real-time side (every effect ``seed``, no files written) at each evaluation and comparing it
with the reference buffers it is given, on the mask the study uses.

Method: scipy's bounded Powell search, on the unit cube the knob boxes map onto (log scale
for knobs that span decades). It needs no gradient, which an image metric does not have:
the score moves in steps where a pixel crosses a texel or a clamp, and Powell's line
searches (Brent on bounded intervals) step over such kinks where a finite-difference
gradient would read them as slopes. It starts along each knob's own axis, which suits knobs
that act mostly independently (a scale and a power). The real-time render is deterministic,
so the same inputs walk the same path and give the same knobs.

Budget: ``evaluations`` renders at most, the first at the scene's own knobs; the best score
seen wins and the default is kept unless something beats it, so the tuned score is never
worse than the default's. A point asked for twice (integer knobs round) is answered from
memory; ``known`` (point -> error) replays an earlier, interrupted run without rendering.

Example::

    >>> result = tune_knobs(load_scene("flat"), "absorption", reference_buffers, size=(128, 128))
    >>> result.score_default, result.score_tuned, result.knobs_tuned
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from experiments.measure.effects import EFFECTS, buffers_needed, compare
from experiments.measure.metrics import METRICS
from experiments.study.knobs import choose_knobs, overrides_of, search_box
from realtime.render import render_buffers
from realtime.variants import resolve_variants
from scene.errors import UserError
from scene.loading import with_overrides

DEFAULT_EVALUATIONS = 150  # real-time renders per tune (``tune_evaluations``, ``--evaluations``)
METHOD = "Powell"
XTOL, FTOL = 1e-3, 1e-5  # on the unit cube; on the error


class TuneError(UserError):
    """A tune that cannot run: a real-time render that fails, a score that is NaN."""


@dataclass
class TuneResult:
    scene: str
    effect: str
    metric: str
    higher_is_better: bool
    knobs_default: dict
    knobs_tuned: dict
    score_default: float
    score_tuned: float
    evaluations: list = field(default_factory=list)  # {"knobs", "score", "error"} in order
    bounds: dict = field(default_factory=dict)
    budget: int = DEFAULT_EVALUATIONS
    method: str = METHOD
    rendered: int = 0  # evaluations rendered by this run (not replayed from ``known``)
    complete: bool = True
    wall_s: float = 0.0
    fitted_on: str = ""  # the scene the knobs were fitted on (a study's ``tune_on``)
    noise_floor: float | None = None

    def to_json(self) -> dict:
        return json.loads(json.dumps(asdict(self), default=_plain))

    @classmethod
    def from_json(cls, data: dict) -> TuneResult:
        return cls(**{k: v for k, v in data.items() if k in cls.__dataclass_fields__})


class _BudgetSpent(Exception):
    """Raised inside the objective when the evaluation budget is used up."""


def error_of(metric: str, score: float) -> float:
    """The quantity minimised: the score where lower is better, 1 - score where higher is."""
    return 1.0 - score if METRICS[metric].higher_is_better else score


def point_key(knobs: dict) -> str:
    return json.dumps(knobs, sort_keys=True, default=_plain)


def tune_knobs(scene, effect: str, reference: dict, *, size, knobs=None,
               evaluations: int = DEFAULT_EVALUATIONS, geometry: str = "auto",
               on_evaluation=None, known: dict | None = None,
               checkpoint=None) -> TuneResult:
    """Tune ``effect``'s knobs (``knobs``: names, default the effect's set) on ``scene``.

    ``reference`` maps buffer stems to the reference's arrays (``reference_buffers_needed``).
    ``on_evaluation(index, knobs, score, best_score)`` is called after each evaluation;
    ``checkpoint(known)`` every few renders with point -> error of everything seen so far.
    """
    if isinstance(evaluations, bool) or not isinstance(evaluations, int) or evaluations < 1:
        raise TuneError(f"the evaluation budget must be a positive integer, got {evaluations!r}")
    from scipy.optimize import minimize

    box = search_box(scene, effect, knobs)
    metric = EFFECTS[effect].primary_metric
    memo = dict(known or {})
    trail: list[dict] = []
    rendered = 0
    start = time.perf_counter()

    def objective(units) -> float:
        nonlocal rendered
        point = box.to_knobs(units)
        key = point_key(point)
        if key in memo:  # a point seen before (rounded integers, or a replayed run)
            if any(entry["key"] == key for entry in trail):
                return memo[key]
        if len(trail) >= evaluations:
            raise _BudgetSpent
        if key not in memo:
            memo[key] = error_of(metric, score_of(scene, effect, metric, point, reference,
                                                  size, geometry))
            rendered += 1
            if checkpoint is not None and rendered % 10 == 0:
                checkpoint(dict(memo))
        error = memo[key]
        trail.append({"key": key, "knobs": point, "score": _score(metric, error),
                      "error": error})
        best = min(entry["error"] for entry in trail)
        if on_evaluation is not None:
            on_evaluation(len(trail), point, trail[-1]["score"], _score(metric, best))
        return error

    x0 = np.clip(box.start(), 0.0, 1.0)
    try:
        objective(x0)  # the default first: the tuned result can only improve on it
        minimize(objective, x0, method=METHOD, bounds=[(0.0, 1.0)] * len(x0),
                 options={"xtol": XTOL, "ftol": FTOL, "maxfev": 10 * evaluations,
                          "direc": np.eye(len(x0))})
    except _BudgetSpent:
        pass
    finally:  # also on Ctrl-C: every render made so far is kept
        if checkpoint is not None:
            checkpoint(dict(memo))
    best = min(range(len(trail)), key=lambda i: (trail[i]["error"], i))
    return TuneResult(
        scene=scene.name, effect=effect, metric=metric,
        higher_is_better=METRICS[metric].higher_is_better,
        knobs_default=trail[0]["knobs"], knobs_tuned=trail[best]["knobs"],
        score_default=trail[0]["score"], score_tuned=trail[best]["score"],
        evaluations=[{k: v for k, v in entry.items() if k != "key"} for entry in trail],
        bounds=box.bounds(), budget=evaluations, rendered=rendered,
        wall_s=time.perf_counter() - start)


def score_of(scene, effect: str, metric: str, knobs: dict, reference: dict, size,
             geometry: str = "auto") -> float:
    """The effect's ``metric`` of the all-seed real-time render of ``scene`` with ``knobs``."""
    tuned = with_overrides(scene, overrides_of(knobs), "tune")
    seeds = {name: "seed" for name in resolve_variants(None)}
    buffers, _ = render_buffers(tuned, size=size, variants=seeds, geometry=geometry,
                                warm_frames=1)
    score = compare(EFFECTS[effect], buffers, reference, [metric])[metric]
    if not math.isfinite(score):
        raise TuneError(f"{effect} {metric} of scene {scene.name!r} is {score} at {knobs} "
                        "(no pixel under the effect's mask?)")
    return float(score)


def reference_buffers_needed(effect: str) -> set[str]:
    """The reference buffer stems a tune of ``effect`` compares against."""
    return buffers_needed(EFFECTS[effect], [EFFECTS[effect].primary_metric])


def check_knobs(effect: str, knobs=None) -> None:
    """Raise ``KnobError`` for a bad knob name, another effect's knob or a knob-less effect."""
    choose_knobs(effect, knobs)


def _score(metric: str, error: float) -> float:
    return 1.0 - error if METRICS[metric].higher_is_better else error


def _plain(value):
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON: {type(value).__name__}")
