"""The video's closing segment: real-time | reference | error map, with the running scores.

A few water times (``reference_times``: the scene's own time and every ``SPACING_S`` after it) are
rendered by the physically based reference at ``preview`` quality, seed 0, from the scene's own
camera, at the panel's size (a third of the video's width, half its height). Each goes through the
study's render cache (``experiments.runs.cache``: the same content-hashed key, so a second run, or
a study that made the same render, renders nothing). The real-time side is the ``LiveView``'s
buffers at the same time and camera (the report's ``seed`` techniques). Every effect is scored as
the study scores it (``experiments.measure.effects.compare``, each effect's primary metric), and
the frame lists each score with its running mean over the times shown so far.

The error map is the per-pixel mean over channels of |tone-mapped real-time - tone-mapped
reference| (the values the LDR metrics see), coloured with magma from 0 to ``ERROR_SCALE``.

Example::

    refs = prepare_references(scene, reference_times(scene, 3), (212, 180), "results/cache")
    scores = RunningScores()
    scores.add(score_effects(rt_buffers, load_reference(refs[0].path)))
    frame = comparison_frame(rt_buffers, load_reference(refs[0].path), scores, (640, 360))
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from experiments.measure.effects import EFFECTS, buffers_needed, compare, load_buffers
from experiments.runs.cache import execute_render, is_cached, render_dir, render_spec
from scene.images import tonemap
from scene.loading import with_overrides
from viewer.text import draw_lines, font_size_for

QUALITY = "preview"
SEED = 0
SPACING_S = 0.5  # water time between two reference frames (s)
ERROR_SCALE = 0.5  # |tone-mapped difference| shown as the brightest colour
SHOWN_EFFECTS = ("composite", "reflection", "refraction", "fresnel", "absorption", "caustics",
                 "shadows")
PANEL_LABELS = ("real-time (seed)", "reference (preview)",
                f"error |difference|, 0-{ERROR_SCALE:g}")


@dataclass(frozen=True)
class ReferenceFrame:
    time: float  # water time t (s)
    path: Path  # the cached render directory
    rendered: bool  # made by this run (False: found in the cache)


def panel_size(video_size) -> tuple[int, int]:
    """Each of the three panels: a third of the width, half the height (at least 1 x 1)."""
    width, height = video_size
    return max(1, width // 3), max(1, height // 2)


def reference_times(scene, count: int) -> list[float]:
    return [scene.water.time + SPACING_S * k for k in range(count)]


def reference_spec(scene, time: float, size):
    at_time = with_overrides(scene, {"water.time": time}, source="video")
    return render_spec("reference", at_time, tuple(size), {"quality": QUALITY, "seed": SEED})


def prepare_references(scene, times, size, cache_dir, on_start=None,
                       on_finish=None) -> list[ReferenceFrame]:
    """The reference render of each time, from the cache or rendered into it;
    ``on_start(label)`` / ``on_finish(label)`` report each one (a progress bar)."""
    frames = []
    for time in times:
        spec = reference_spec(scene, time, size)
        cached = is_cached(cache_dir, spec)
        label = f"reference t={time:g} s" + (" (cached)" if cached else "")
        if on_start:
            on_start(label)
        execute_render(spec, str(cache_dir))
        if on_finish:
            on_finish(label)
        frames.append(ReferenceFrame(time, render_dir(cache_dir, spec), not cached))
    return frames


def load_reference(path) -> dict[str, np.ndarray]:
    """Every buffer the shown effects compare, from a reference render directory."""
    stems = set().union(*(buffers_needed(EFFECTS[name]) for name in SHOWN_EFFECTS))
    return load_buffers(path, stems)


def score_effects(test: dict, reference: dict) -> dict[str, tuple[str, float]]:
    """Effect -> (primary metric, score) for every shown effect both sides hold."""
    scores = {}
    for name in SHOWN_EFFECTS:
        effect = EFFECTS[name]
        metric = effect.primary_metric
        if not buffers_needed(effect, [metric]) <= set(test) & set(reference):
            continue
        scores[name] = (metric, compare(effect, test, reference, [metric])[metric])
    return scores


@dataclass
class RunningScores:
    """Each effect's scores over the reference times shown so far."""

    history: dict[str, list[float]] = field(default_factory=dict)
    metrics: dict[str, str] = field(default_factory=dict)

    def add(self, scores: dict[str, tuple[str, float]]) -> None:
        for name, (metric, value) in scores.items():
            self.metrics[name] = metric
            self.history.setdefault(name, []).append(float(value))

    def lines(self) -> list[str]:
        result = []
        for name, values in self.history.items():
            finite = [v for v in values if np.isfinite(v)]
            mean = f"{np.mean(finite):.3f}" if finite else "-"
            result.append(f"{name} {self.metrics[name]} {values[-1]:.3f} "
                          f"(mean of {len(values)}: {mean})")
        return result


def error_map(test_final, reference_final) -> np.ndarray:
    """Display RGB of |tone-mapped difference|, magma-coloured."""
    from matplotlib import colormaps

    error = np.abs(tonemap(test_final) - tonemap(reference_final)).mean(-1)
    return colormaps["magma"](np.clip(error / ERROR_SCALE, 0.0, 1.0))[..., :3]


def comparison_frame(test: dict, reference: dict, scores: RunningScores,
                     video_size) -> np.ndarray:
    """The three panels side by side, centred, on black, the scores below (display RGB)."""
    width, height = video_size
    pw, ph = panel_size(video_size)
    if test["final"].shape[:2] != (ph, pw) or reference["final"].shape[:2] != (ph, pw):
        raise ValueError(f"panels must be {pw}x{ph} pixels")
    panels = (tonemap(test["final"]), tonemap(reference["final"]),
              error_map(test["final"], reference["final"]))
    frame = np.zeros((height, width, 3), np.float32)
    top, left = (height - ph) // 2, (width - 3 * pw) // 2
    small = max(8, font_size_for(height) - 2)
    for k, (panel, label) in enumerate(zip(panels, PANEL_LABELS)):
        shown = draw_lines(np.asarray(panel, np.float32), [label], corner="top-left",
                           size=small)
        frame[top:top + ph, left + k * pw:left + (k + 1) * pw] = shown
    lines = scores.lines()
    half = (len(lines) + 1) // 2
    frame = draw_lines(frame, lines[:half], corner="bottom-left")
    return draw_lines(frame, lines[half:], corner="bottom-right")
