"""A study's parameter sweeps: one scene key at a time, every other at the scene's own value.

A sweep table names a dotted scene key (``water.waves.0.amplitude``, ``camera.distance``,
``realtime.shadow_bias``), its values, and optionally the effects and scenes it applies to
(default: every one of the study). Each value is applied to each scene and checked as a scene
file would be, so a value the scene cannot take fails when the study is read. ``animate =
true`` (with the study's ``[animation]``) also gives every point of the sweep, for each of its
effects the animation scores, the temporal (flicker) score over the animation's frames
(``experiments.study.animation``): a temporal column beside the still scores of the sweep.

Example::

    [[sweeps]]
    parameter = "camera.position.1"
    values = [1.0, 3.0, 6.0]
    effects = ["fresnel"]
    scenes = ["flat"]
    animate = false           # true: also the flicker score of each point (needs [animation])
"""

from __future__ import annotations

from dataclasses import dataclass

from experiments.study.study_checks import string_list, typed
from scene.errors import SceneError
from scene.loading import with_overrides

SWEEP_KEYS = {"parameter", "values", "effects", "scenes", "animate"}


@dataclass(frozen=True)
class Sweep:
    parameter: str
    values: tuple
    effects: tuple[str, ...]
    scenes: tuple[str, ...]
    animate: bool = False  # each point also scored in time over the study's animation


def parse_sweep(table, i, scenes, effects, overrides, source, fail) -> Sweep:
    key = f"sweeps[{i}]"
    typed(table, dict, key, fail)
    for k in table:
        if k not in SWEEP_KEYS:
            fail(f"{key}.{k}", f"unknown key (allowed: {', '.join(sorted(SWEEP_KEYS))})")
    if "parameter" not in table:
        fail(f"{key}.parameter", "missing")
    parameter = typed(table["parameter"], str, f"{key}.parameter", fail)
    values = table.get("values")
    if not isinstance(values, list) or not values:
        fail(f"{key}.values", "expected a non-empty list")
    sweep_effects = string_list(table.get("effects", list(effects)), f"{key}.effects", fail,
                                 False)
    for effect in sweep_effects:
        if effect not in effects:
            fail(f"{key}.effects", f"{effect!r} is not among the study's effects")
    sweep_scenes = string_list(table.get("scenes", list(scenes)), f"{key}.scenes", fail, False)
    for label in sweep_scenes:
        if label not in scenes:
            fail(f"{key}.scenes", f"{label!r} is not among the study's scenes")
        for j, value in enumerate(values):
            try:
                with_overrides(scenes[label], {parameter: value}, source)
            except SceneError as error:
                fail(f"{key}.values[{j}]", f"{parameter} = {value!r} in scene {label}: "
                                           f"{error.message}")
    animate = typed(table.get("animate", False), bool, f"{key}.animate", fail)
    return Sweep(parameter, tuple(values), tuple(sweep_effects), tuple(sweep_scenes), animate)
