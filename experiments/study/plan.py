"""Expand a study into the renders it needs and the comparisons (evaluations) it makes.

For every scene and every *point* (the baseline, then each value of each sweep, one parameter
at a time) the plan holds one real-time render per variant set (all ``seed``, plus one per
non-seed variant of an effect, which changes only that effect, plus one per preset the study
names, ``variant = "preset:<name>"`` on every effect) and one reference render per reference
seed of the study. With ``tuned`` (``experiments.study.tuning.study_tunings``), each tuned
effect's baseline also gets a ``seed_tuned`` evaluation: the all-seed render with that
effect's knobs at their tuned values. Each evaluation compares one effect of one real-time
render with every reference seed, and the seeds with each other (the noise floor). Renders
shared between evaluations (e.g. the reference when only ``realtime.*`` knobs are swept)
appear once.

A study's ``[animation]`` (``experiments.study.animation``) adds, per animated scene, frame,
effect and variant, one evaluation of that frame (``parameter = "water.time"``, ``time`` set)
against the frame's own reference seeds, and per scene, effect and variant one
``TemporalEvaluation`` over all the frames (the ``flicker`` rows); a sweep with ``animate``
adds one per point of the sweep, over that point's frames. Where ColorVideoVDP runs
(``experiments.measure.video_metric``), each image effect's frames also get a second
``TemporalEvaluation`` with the metric ``jod`` (the video rows), under a key of its own.

Example::

    >>> plan = make_plan(load_study("smoke"), {"geometry": ["seed", "normal_map"]})
    >>> len(plan.renders), len(plan.evaluations)
"""

from __future__ import annotations

import json
from dataclasses import dataclass

from experiments.measure import (
    debiased,
    flags,
    metrics,
    seed_scores,
    seed_statistics,
    temporal,
    video_metric,
)
from experiments.measure import effects as effect_definitions
from experiments.runs.cache import content_key, modules_version, render_spec
from experiments.study.animation import ANIMATION, TIME_KEY
from experiments.study.budget import budget_job
from experiments.study.knobs import overrides_of
from experiments.study.study_file import Study
from experiments.study.tuning import TUNED_VARIANT
from realtime.presets import PRESETS
from scene.loading import with_overrides

BASELINE = ""  # the ``parameter`` of rows measured at the scene's own values
PRESET_LABEL = "preset:"  # the ``variant`` of rows measured on a preset's render


@dataclass(frozen=True)
class Evaluation:
    study: str
    scene: str
    effect: str
    variant: str
    parameter: str
    value: str
    metrics: tuple[str, ...]
    realtime: str  # render keys
    references: tuple[str, ...]  # one per reference seed, in the study's order
    key: str
    time: float | None = None  # an animation frame's water.time (None: not a frame)

    @property
    def renders(self) -> tuple[str, ...]:
        return (self.realtime, *self.references)


@dataclass(frozen=True)
class TemporalEvaluation:
    """The temporal score of one scene, effect and variant over an animation's frames."""
    study: str
    scene: str
    effect: str
    variant: str
    parameter: str  # ANIMATION, or the parameter of an animated sweep
    value: str  # the animation's label, or the sweep point's value
    metrics: tuple[str, ...]  # (temporal.FLICKER,) or (video_metric.JOD,)
    frames: tuple[Evaluation, ...]  # the frames' evaluations, in time order
    key: str

    @property
    def renders(self) -> tuple[str, ...]:
        return tuple(k for frame in self.frames for k in frame.renders)


@dataclass(frozen=True)
class Plan:
    study: Study
    renders: dict[str, dict]  # key -> render spec, in a useful order
    evaluations: tuple[Evaluation, ...]
    budgets: tuple = ()  # experiments.study.budget.BudgetJob, one per scene when the study asks

    def label(self, key: str) -> str:
        spec = self.renders[key]
        return f"{spec['renderer']} {spec.get('label', key[:8])}"


def value_label(value) -> str:
    return value if isinstance(value, str) else json.dumps(value)


def points(study: Study, label: str):
    """(parameter, value label, scene, effects) for the baseline and every sweep value."""
    scene = study.scenes[label]
    yield BASELINE, "", scene, study.effects
    for sweep in study.sweeps:
        if label not in sweep.scenes:
            continue
        for value in sweep.values:
            yield (sweep.parameter, value_label(value),
                   with_overrides(scene, {sweep.parameter: value}, study.source), sweep.effects)


def make_plan(study: Study, known_variants: dict[str, list[str]],
              tuned: dict | None = None) -> Plan:
    """``known_variants`` is ``realtime.effect_variants()``: the effects that take a variant;
    ``tuned`` maps (scene label, effect) to a ``TuneResult`` (seed_tuned rows)."""
    renders: dict[str, dict] = {}
    evaluations: list[Evaluation] = []
    budgets = []
    seed_variants = {effect: "seed" for effect in sorted(known_variants)}
    metrics_code = code_version_of_metrics()

    def add(spec, label):
        renders.setdefault(spec["key"], {**spec, "label": label})
        return spec["key"]

    for label in study.scenes:
        size = study.scene_size(label)
        for parameter, value, scene, effects in points(study, label):
            where = f"{label}" + (f" {parameter}={value}" if parameter else "")
            refs = [add(render_spec("reference", scene, size,
                                    {"quality": study.quality, "seed": seed}),
                        f"{where} seed {seed}") for seed in study.seeds]
            tuned_here = {effect: tuned[label, effect].knobs_tuned for effect in study.tune
                          if parameter == BASELINE and (label, effect) in (tuned or {})}
            if study.budget and parameter == BASELINE:
                budgets.append(budget_job(study, label, scene, size, refs, add, known_variants,
                                          tuned_knobs(tuned_here)))
            for effect in effects:
                for variant in study.variants[effect] + tuple(PRESET_LABEL + name
                                                              for name in study.presets):
                    variants = configuration(variant, effect, seed_variants)
                    rt = add(render_spec("realtime", scene, size,
                                         {"variants": variants, "geometry": study.geometry}),
                             where + ("" if variant == "seed" else
                                      f" {variant}" if variant.startswith(PRESET_LABEL)
                                      else f" {effect}={variant}"))
                    metrics = study.metrics[effect]
                    key = content_key([study.name, label, effect, variant, parameter, value,
                                       rt, refs, metrics, metrics_code])
                    evaluations.append(Evaluation(study.name, label, effect, variant, parameter,
                                                  value, metrics, rt, tuple(refs), key))
                if effect in tuned_here:
                    evaluations.append(tuned_evaluation(study, label, effect, scene, size,
                                                        tuned_here[effect], seed_variants,
                                                        refs, add, metrics_code))
        if study.animation is not None and label in study.animation.scenes:
            evaluations += animation_evaluations(study, label, add, seed_variants, metrics_code)
    return Plan(study, renders, tuple(evaluations), tuple(budgets))


def animation_evaluations(study, label, add, seed_variants, metrics_code) -> list:
    """One scene's frame evaluations, then its temporal ones (effect by effect, variant by
    variant), then the temporal ones of every point of each sweep with ``animate = true``
    (their frames are rendered and scored in time, not written as frame rows);
    ``add(spec, label)`` puts a render in the plan and gives its key."""
    animation, scene = study.animation, study.scenes[label]
    frames = _frames(study, label, scene, animation.effects, add, seed_variants, metrics_code,
                     label)
    result = [frame for group in frames.values() for frame in group]
    result += _temporal(study, label, frames, ANIMATION, animation.label, metrics_code)
    for sweep in study.sweeps:
        if not sweep.animate or label not in sweep.scenes:
            continue
        effects = tuple(e for e in animation.effects if e in sweep.effects)
        for value in sweep.values:
            swept = with_overrides(scene, {sweep.parameter: value}, study.source)
            point = _frames(study, label, swept, effects, add, seed_variants, metrics_code,
                            f"{label} {sweep.parameter}={value_label(value)}")
            result += _temporal(study, label, point, sweep.parameter, value_label(value),
                                metrics_code)
    return result


def _frames(study, label, scene, effects, add, seed_variants, metrics_code,
            where: str) -> dict[tuple[str, str], list[Evaluation]]:
    """(effect, variant) -> the evaluation of each frame of ``scene``, in time order."""
    animation, size = study.animation, study.scene_size(label)
    frames: dict[tuple[str, str], list[Evaluation]] = {}
    for time, seeds in zip(animation.times(scene), animation.frame_seeds, strict=True):
        moved = with_overrides(scene, {TIME_KEY: time}, study.source)
        at, value = f"{where} t={time:g}", value_label(time)
        refs = [add(render_spec("reference", moved, size,
                                {"quality": study.quality, "seed": seed}),
                    f"{at} seed {seed}") for seed in seeds]
        for effect in effects:
            for variant in animation.variants[effect]:
                rt = add(render_spec("realtime", moved, size,
                                     {"variants": configuration(variant, effect, seed_variants),
                                      "geometry": study.geometry}),
                         at + ("" if variant == "seed" else f" {variant}"
                               if variant.startswith(PRESET_LABEL) else f" {effect}={variant}"))
                metrics = study.metrics[effect]
                key = content_key([study.name, label, effect, variant, TIME_KEY, value, rt, refs,
                                   metrics, metrics_code])
                frames.setdefault((effect, variant), []).append(Evaluation(
                    study.name, label, effect, variant, TIME_KEY, value, metrics, rt,
                    tuple(refs), key, time))
    return frames


def _temporal(study, label, frames, parameter: str, value: str,
              metrics_code) -> list[TemporalEvaluation]:
    """The temporal evaluation of each (effect, variant) over its ``frames``, in the rows'
    ``parameter`` and ``value`` (the animation's label, or a sweep point)."""
    temporal_code = modules_version(temporal)
    result = []
    for (effect, variant), group in frames.items():
        same = [study.name, label, effect, variant, parameter, value,
                [frame.renders for frame in group], metrics_code]
        result.append(TemporalEvaluation(study.name, label, effect, variant, parameter, value,
                                         (temporal.FLICKER,), tuple(group),
                                         content_key(same + [temporal_code])))
        if effect in video_metric.VIDEO_EFFECTS and video_metric.video_metric_unusable() is None:
            video_key = content_key(same + [video_metric.JOD, modules_version(video_metric),
                                            video_metric.video_metric_version()])
            result.append(TemporalEvaluation(study.name, label, effect, variant, parameter,
                                             value, (video_metric.JOD,), tuple(group),
                                             video_key))
    return result


def tuned_knobs(by_effect: dict) -> dict:
    """One knob dict from every tuned effect's knobs (each effect has knobs of its own)."""
    return {name: value for knobs in by_effect.values() for name, value in knobs.items()}


def tuned_evaluation(study, label, effect, scene, size, knobs, seed_variants, refs, add,
                     metrics_code) -> Evaluation:
    """The ``seed_tuned`` evaluation of one effect: the all-seed render with its knobs."""
    tuned_scene = with_overrides(scene, overrides_of(knobs), f"{study.source}: tuned knobs")
    rt = add(render_spec("realtime", tuned_scene, size,
                         {"variants": dict(seed_variants), "geometry": study.geometry}),
             f"{label} {effect} {TUNED_VARIANT}")
    metrics = study.metrics[effect]
    key = content_key([study.name, label, effect, TUNED_VARIANT, BASELINE, "", rt, refs,
                       metrics, metrics_code])
    return Evaluation(study.name, label, effect, TUNED_VARIANT, BASELINE, "", metrics, rt,
                      tuple(refs), key)


def configuration(variant: str, effect: str, seed_variants: dict[str, str]) -> dict[str, str]:
    """Every effect -> variant of the render measured as ``variant`` of ``effect``: the seed
    but for that one effect, or a whole preset (``preset:<name>``)."""
    if variant.startswith(PRESET_LABEL):
        preset = PRESETS[variant[len(PRESET_LABEL):]]
        return {e: preset.get(e, "seed") for e in seed_variants}
    return {**seed_variants, effect: variant} if variant != "seed" else dict(seed_variants)


def code_version_of_metrics() -> str:
    """Hash of the comparison code, so that a changed metric recomputes its rows."""
    return modules_version(metrics, effect_definitions, seed_scores, seed_statistics, debiased,
                           flags)
