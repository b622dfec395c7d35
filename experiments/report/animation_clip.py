"""The cached frames of one animated scene, effect and variant of a study's output, in time
order, with their scores: what ``waterbench video --compare`` shows.

From ``OUT/results.parquet``: the frame rows (``parameter = "water.time"``,
``experiments.study.animation``) of the scene, effect and variant in the effect's primary
metric give each frame's time, score and noise floor and its render directories (the
real-time render, ``realtime_hash``, and the frame's first reference seed,
``reference_hash``) in the study's render cache (``study.json``'s ``cache_dir``); the
animation's temporal rows (``parameter = "animation"``: ``flicker``, and ``jod`` where
ColorVideoVDP ran) give the scores of the whole sequence. A frame whose render failed has no
row and is left out. The frame rate is the animation's, from the frames' times.

Defaults: the first animated scene of the results, ``composite`` where it is animated (else
the first animated effect), ``seed`` where it is animated (else the first variant). Every
mistake (no results, no animation, a scene, effect or variant that is not animated, a frame
missing from the cache) is a one-line ``UserError`` naming what there is.

Example::

    >>> clip = animation_clip(Path("results/animation"), scene="pond", effect="caustics")
    >>> clip.fps, len(clip.frames), clip.temporal["flicker"]
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from experiments.measure.effects import EFFECTS
from experiments.report.figures import study_cache_dir
from experiments.study.animation import ANIMATION, TIME_KEY
from experiments.study.results import read_results
from scene.errors import UserError

PREFERRED_EFFECT = "composite"  # what reaches the eye
PREFERRED_VARIANT = "seed"  # the report's techniques


class ClipError(UserError):
    """A study output that holds no such animation."""


@dataclass(frozen=True)
class ClipFrame:
    time: float  # water time t (s)
    realtime_dir: Path
    reference_dir: Path  # the frame's first reference seed
    score: float  # the effect's primary metric against the frame's seeds (their mean)
    floor: float  # its noise floor


@dataclass(frozen=True)
class Clip:
    scene: str
    effect: str
    variant: str
    metric: str  # the effect's primary metric, the frames' scores
    fps: float
    frames: tuple[ClipFrame, ...]
    temporal: dict[str, tuple[float, float]]  # metric (flicker, jod) -> (score, noise floor)


def _choose(what: str, given: str | None, present: list[str], preferred: str | None,
            where: str) -> str:
    if given is None:
        return preferred if preferred in present else present[0]
    if given not in present:
        raise ClipError(f"--{what} {given}: not animated in {where} (animated: "
                        f"{', '.join(present)})")
    return given


def animation_clip(out_dir, scene: str | None = None, effect: str | None = None,
                   variant: str | None = None) -> Clip:
    """The frames and scores of one scene, effect and variant of ``out_dir``'s animation."""
    out_dir = Path(out_dir)
    table = read_results(out_dir)
    frames = table[(table.parameter == TIME_KEY) & table["time"].notna()]
    if frames.empty:
        raise ClipError(f"{out_dir}: the study has no animation (no frame rows); add an "
                        "[animation] table to the study and run `waterbench study run`")
    scene = _choose("scene", scene, list(dict.fromkeys(frames.scene)), None, str(out_dir))
    frames = frames[frames.scene == scene]
    animated = [e for e in EFFECTS if e in set(frames.effect)]
    effect = _choose("effect", effect, animated, PREFERRED_EFFECT, f"{out_dir} scene {scene}")
    frames = frames[frames.effect == effect]
    variant = _choose("variant", variant, list(dict.fromkeys(frames.variant)),
                      PREFERRED_VARIANT, f"{out_dir} scene {scene} effect {effect}")
    metric = EFFECTS[effect].primary_metric
    rows = frames[(frames.variant == variant) & (frames.metric == metric)].sort_values("time")
    cache_dir = study_cache_dir(out_dir)
    chosen = []
    for row in rows.itertuples():
        realtime_dir = cache_dir / f"realtime-{row.realtime_hash}"
        reference_dir = cache_dir / f"reference-{row.reference_hash}"
        for folder in (realtime_dir, reference_dir):
            if not folder.is_dir():
                raise ClipError(f"{folder}: the render of frame t = {row.time:g} s is not in "
                                "the cache; run `waterbench study run` again")
        chosen.append(ClipFrame(float(row.time), realtime_dir, reference_dir,
                                float(row.score), float(row.noise_floor)))
    if len(chosen) < 2:
        raise ClipError(f"{out_dir}: {scene} {effect} {variant} has {len(chosen)} frame(s) "
                        "with scores; a video needs two")
    temporal = table[(table.parameter == ANIMATION) & (table.scene == scene)
                     & (table.effect == effect) & (table.variant == variant)]
    return Clip(scene, effect, variant, metric, frame_rate([f.time for f in chosen]),
                tuple(chosen), {row.metric: (float(row.score), float(row.noise_floor))
                                for row in temporal.itertuples()})


def frame_rate(times) -> float:
    """The animation's frames per second from its frames' times (the smallest step, so that
    a frame a failure left out does not halve the rate)."""
    steps = np.diff(np.sort(np.asarray(times, np.float64)))
    steps = steps[steps > 0]
    if steps.size == 0:
        raise ClipError("the animation's frames all have the same time")
    return float(round(1.0 / steps.min(), 6))
