"""A study's ``[animation]``: frames of the moving water, scored one by one and in time.

Keys (checked like the rest of a study file; a bad one is a one-line ``StudyError`` naming
``animation.<key>``)::

    [animation]
    start = 0.0          # s, the first frame's water.time; default "scene": each scene's own
    seconds = 2.0        # s, the length (> 0)
    fps = 12.0           # frames per second (> 0)
    scenes = ["pool"]    # optional: default every scene of the study
    effects = ["caustics", "composite"]   # optional: default every effect of the study
    variants = ["seed", "preset:best"]    # optional: for every animated effect; or a table
                                          # effect -> list; default every variant and preset
                                          # the study measures on that effect

**Frames.** t_i = start + i / fps for i = 0 .. N - 1 with N = round(seconds x fps) (start
``"scene"``, the default, is each scene's own ``water.time``, so frame 0 is the still): the end
is excluded, as a video of N frames lasts N / fps = ``seconds``; N >= 2 (a temporal difference
needs two frames). Times are rounded to 1e-9 s, so that they name their frames exactly. Each
frame is the scene with ``water.time`` = t_i and nothing else changed (camera, sun, the
study's overrides), rendered by both renderers at the study's size and quality: one real-time
render per variant and K reference renders, each an ordinary cached render job, so that an
interrupted run resumes frame by frame.

**Seeds.** Frame 0 takes the study's ``seeds``; frame i >= 1 takes, for each study seed s,
the first 31 bits of SHA-256 of ``"s:i"`` (``"s:i:1"``, ``"s:i:2"``, ... when that value is
taken already by an earlier frame or seed), so every reference render of the animation has a
seed of its own: the reference's noise is independent from frame to frame, which the temporal
noise floor assumes (``experiments.measure.temporal``). The seeds of frame i depend only on the
study's seeds and on i, so a longer animation keeps the seeds of the frames it shares with a
shorter one. Frame 0 at the scene's own time is the still render, shared with the baseline
(renders and seeds alike).

**Rows.** Each frame's scores are ordinary rows with ``parameter = "water.time"``, ``value``
the frame's time and ``time`` = t_i; each effect x variant x scene also gets one ``flicker``
row (``parameter = "animation"``, ``value`` the animation's label, ``time`` NaN). A study
with an animation may not sweep ``water.time`` itself.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

from experiments.study.study_checks import string_list
from scene.errors import SceneError
from scene.loading import with_overrides

ANIMATION_KEYS = {"start", "seconds", "fps", "scenes", "effects", "variants"}
TIME_KEY = "water.time"  # the parameter of the per-frame rows
ANIMATION = "animation"  # the parameter of the temporal rows
MAX_FRAMES = 10_000
SEED_LIMIT = 2**31
TIME_DIGITS = 9
PRESET_LABEL = "preset:"  # experiments.study.plan.PRESET_LABEL (the plan imports this module)


SCENE_TIME = "scene"  # ``start = "scene"``: each scene's own water.time


@dataclass(frozen=True)
class Animation:
    start: float | None  # None: each scene's own water.time
    seconds: float
    fps: float
    scenes: tuple[str, ...]
    effects: tuple[str, ...]
    variants: dict[str, tuple[str, ...]]  # effect -> variant labels ("seed", "preset:best")
    frame_seeds: tuple[tuple[int, ...], ...]  # per frame, one seed per study seed

    @property
    def frames(self) -> int:
        return frame_count(self.seconds, self.fps)

    def times(self, scene) -> tuple[float, ...]:
        """The frames' water.time in ``scene`` (a ``scene.model.Scene``)."""
        return frame_times(self.start_in(scene), self.fps, self.frames)

    def start_in(self, scene) -> float:
        return scene.water.time if self.start is None else self.start

    @property
    def label(self) -> str:
        """The ``value`` of the temporal rows: start, length and rate."""
        start = SCENE_TIME if self.start is None else f"{self.start:g}"
        return f"{start}+{self.seconds:g}s@{self.fps:g}fps"


def frame_count(seconds: float, fps: float) -> int:
    return int(round(seconds * fps))


def frame_times(start: float, fps: float, count: int) -> tuple[float, ...]:
    return tuple(round(start + i / fps, TIME_DIGITS) for i in range(count))


def derive_frame_seeds(seeds, count: int) -> tuple[tuple[int, ...], ...]:
    """Every frame's reference seeds (see the module's docstring)."""
    taken = set(seeds)
    frames = [tuple(seeds)]
    for i in range(1, count):
        chosen = []
        for seed in seeds:
            text, attempt = f"{seed}:{i}", 0
            while True:
                value = int.from_bytes(hashlib.sha256(text.encode()).digest()[:4], "big")
                value %= SEED_LIMIT
                if value not in taken:
                    break
                attempt += 1
                text = f"{seed}:{i}:{attempt}"
            taken.add(value)
            chosen.append(value)
        frames.append(tuple(chosen))
    return tuple(frames)


def _number(table, key, fail, default=None, positive=False) -> float:
    value = table.get(key, default)
    if value is None:
        fail(f"animation.{key}", "missing")
    if not isinstance(value, (int, float)) or isinstance(value, bool) or value != value:
        fail(f"animation.{key}", "expected a number")
    if positive and not value > 0:
        fail(f"animation.{key}", "expected a number above 0")
    if abs(value) > 1e6:
        fail(f"animation.{key}", "expected a number of at most 1e6")
    return float(value)


def parse_animation(table, scenes: dict, effects, variants: dict, presets, sweeps, seeds,
                    source: str, fail) -> Animation:
    """Check ``[animation]`` against the study's scenes, effects, variants (effect -> names),
    presets, sweeps and seeds; ``fail(key, message)`` raises the study's error."""
    if not isinstance(table, dict):
        fail(ANIMATION, "expected a table")
    for key in table:
        if key not in ANIMATION_KEYS:
            fail(f"animation.{key}", f"unknown key (allowed: {', '.join(sorted(ANIMATION_KEYS))})")
    start = None if table.get("start", SCENE_TIME) == SCENE_TIME else _number(
        table, "start", fail)
    seconds = _number(table, "seconds", fail, positive=True)
    fps = _number(table, "fps", fail, positive=True)
    count = frame_count(seconds, fps)
    if not 2 <= count <= MAX_FRAMES:
        fail("animation", f"seconds x fps gives {count} frames; expected 2 to {MAX_FRAMES}")
    labels = string_list(table.get("scenes", list(scenes)), "animation.scenes", fail, False)
    for i, label in enumerate(labels):
        if label not in scenes:
            fail(f"animation.scenes[{i}]", f"{label!r} is not among the study's scenes")
        first = scenes[label].water.time if start is None else start
        for t in (first, frame_times(first, fps, count)[-1]):
            try:
                with_overrides(scenes[label], {TIME_KEY: t}, source)
            except SceneError as error:
                fail("animation", f"{TIME_KEY} = {t:g} in scene {label}: {error.message}")
    chosen = string_list(table.get("effects", list(effects)), "animation.effects", fail, False)
    for i, effect in enumerate(chosen):
        if effect not in effects:
            fail(f"animation.effects[{i}]", f"{effect!r} is not among the study's effects")
    for i, sweep in enumerate(sweeps):
        if sweep.parameter == TIME_KEY:
            fail(f"sweeps[{i}].parameter", f"{TIME_KEY} is what [animation] varies; a study "
                                           "with an animation cannot sweep it")
    measured = {effect: tuple(variants[effect]) + tuple(PRESET_LABEL + p for p in presets)
                for effect in chosen}
    return Animation(start, seconds, fps, tuple(labels), tuple(chosen),
                     _variants(table.get("variants"), measured, fail),
                     derive_frame_seeds(tuple(seeds), count))


def _variants(given, measured: dict[str, tuple[str, ...]], fail) -> dict[str, tuple[str, ...]]:
    """Effect -> the variants animated: ``given`` (a list for every effect, or a table),
    each among those the study measures on the effect (``measured``)."""
    if given is None:
        return dict(measured)
    if isinstance(given, list):
        names = string_list(given, "animation.variants", fail, False)
        given = {effect: names for effect in measured}
        where = {effect: "animation.variants" for effect in measured}
    elif isinstance(given, dict):
        for effect in given:
            if effect not in measured:
                fail(f"animation.variants.{effect}", "effect is not among the animated effects")
        where = {effect: f"animation.variants.{effect}" for effect in given}
        given = {effect: string_list(names, where[effect], fail, False)
                 for effect, names in given.items()}
    else:
        fail("animation.variants", "expected a list of variant names or a table of them "
                                   "per effect")
    chosen = dict(measured)
    for effect, names in given.items():
        for name in names:
            if name not in measured[effect]:
                fail(where[effect], f"{name!r} is not measured on {effect} by the study "
                                    f"(it measures {', '.join(measured[effect])})")
        chosen[effect] = tuple(dict.fromkeys(names))
    return chosen


def animation_line(animation: Animation, scenes: dict, quality: str, seeds: int) -> str:
    """What the animation renders, in one line (``study run`` prints it before rendering);
    ``scenes`` maps the study's labels to scenes."""
    spans = ", ".join(f"{label} t = {times[0]:g} .. {times[-1]:g} s" for label, times in (
        (label, animation.times(scenes[label])) for label in animation.scenes))
    shared = sum(animation.start in (None, scenes[label].water.time)
                 for label in animation.scenes)
    references = animation.frames * len(animation.scenes) * seeds
    return (f"animation {animation.label}: {animation.frames} frames of {spans}; each frame "
            f"{seeds} {quality} references and one real-time render per variant "
            f"({references} references, {shared * seeds} of them the still ones)")
