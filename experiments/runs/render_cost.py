"""A reference render's time, stage by stage, as a line in the work each stage does.

Every reference render records the wall time of each stage (``meta.json``'s ``timings``, in
ms) with its quality's settings and its size. Each stage's time is modelled as a fixed part
(kernel compilation, set-up) plus a part proportional to the one count that drives it:

=================  ==============================================================
stage              work
=================  ==============================================================
scene_build        water mesh quads, ``water_resolution``^2 (the hybrid build too)
light_tracing      photon paths, ``photons``
direct_light       shadow rays per receiver texel, ``albedo_texels_per_metre``^2 x rays
view_render        camera samples, pixels x spp (both halves, as the sampler draws them)
view_refine        the second pass's samples, pixels x (``adaptive_spp`` + pilot)
decomposed_terms   pixels x (``term_spp`` + ``shadow_rays``)
write              pixels
=================  ==============================================================

``fit_stages(records)`` fits t = a + b w per stage by least squares over the cached renders
(a >= 0, b >= 0). A line needs cached renders at two or more different amounts of work; a
stage seen at one amount only predicts that amount and nothing else (unless it is a negligible
share of those renders' time, ``NEGLIGIBLE``), so a quality the cache has never seen at any
other work level cannot be extrapolated and stays unknown. The second
pass runs the view's kernels on more samples, so where no cached render refined it is priced
at the view's rate per sample (the whole frame: an upper bound, since it refines a region).

Example::

    >>> model = fit_stages(reference_records(cache_dir))
    >>> seconds = predict(model, preset("paper").as_dict(), (512, 512))   # None if unknown
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from reference.adaptive import PILOT_SPP
from reference.mitsuba_scene import half_samples


def _pixels(size) -> int:
    return int(size[0]) * int(size[1])


STAGE_WORK: dict[str, Callable[[dict, tuple], float]] = {
    "scene_build": lambda q, size: float(q["water_resolution"]) ** 2,
    "hybrid_build": lambda q, size: float(q["water_resolution"]) ** 2,
    "light_tracing": lambda q, size: float(q["photons"]),
    "direct_light": lambda q, size: float(q["albedo_texels_per_metre"]) ** 2
    * max(1, int(q["shadow_rays"]) // 2),
    "view_render": lambda q, size: float(_pixels(size) * 2 * half_samples(q["spp"])),
    "view_refine": lambda q, size: (float(_pixels(size)
                                          * (2 * half_samples(q["adaptive_spp"]) + 2 * PILOT_SPP))
                                    if int(q.get("adaptive_spp", 0)) >= 2 else 0.0),
    "decomposed_terms": lambda q, size: float(_pixels(size)
                                              * (int(q["term_spp"]) + int(q["shadow_rays"]))),
    "write": lambda q, size: float(_pixels(size)),
}
# a stage priced at another stage's rate per unit of work when the cache never ran it
BORROWS_RATE = {"view_refine": "view_render"}


@dataclass(frozen=True)
class Record:
    """One cached reference render: its settings, size, stage times (s) and the time outside
    the stages (process and Mitsuba set-up, writing the folder)."""
    settings: dict
    size: tuple[int, int]
    stages: dict[str, float]
    overhead_s: float

    @property
    def total_s(self) -> float:
        return self.overhead_s + sum(self.stages.values())


@dataclass(frozen=True)
class Line:
    fixed_s: float
    per_work_s: float
    works: tuple[float, ...]  # the amounts of work it was fitted on
    negligible: bool = False  # under NEGLIGIBLE of the renders' time where it was seen

    def at(self, work: float) -> float | None:
        if (self.per_work_s > 0.0 or len(set(self.works)) > 1 or work in self.works
                or self.negligible):
            return self.fixed_s + self.per_work_s * work
        return None  # one amount of work seen: nothing known about any other


# a stage seen at one amount of work only, taking less than this share of the renders it was
# seen in, is priced at that time whatever its work (its error cannot move the total much)
NEGLIGIBLE = 0.02


def record_from_meta(meta: dict, wall_s: float | None) -> Record | None:
    """The record of a reference ``meta.json`` (None when it lacks stage times or settings)."""
    settings, timings, size = meta.get("settings"), meta.get("timings"), meta.get("size")
    if not (isinstance(settings, dict) and isinstance(timings, dict) and size):
        return None
    try:
        stages = {name: float(ms) / 1000.0 for name, ms in timings.items() if name in STAGE_WORK}
        for name in STAGE_WORK:
            STAGE_WORK[name](settings, size)  # every count the model reads is there
        total = float(meta.get("total_ms", sum(timings.values()))) / 1000.0
        size = (int(size[0]), int(size[1]))
    except (KeyError, TypeError, ValueError):
        return None
    overhead = max(0.0, (wall_s if wall_s is not None else total) - sum(stages.values()))
    return Record(settings, size, stages, overhead)


def _fit(points: list[tuple[float, float]], share: float) -> Line:
    """The line through (work, seconds) points; ``share``: the stage's median share of its
    renders' time."""
    works = np.array([w for w, _ in points], float)
    times = np.array([t for _, t in points], float)
    if len(set(works.tolist())) < 2:
        return Line(float(np.median(times)), 0.0, tuple(works.tolist()), share < NEGLIGIBLE)
    slope, intercept = np.polyfit(works, times, 1)
    if slope <= 0.0:  # no growth seen: the time does not follow this count
        return Line(float(np.median(times)), 0.0, tuple(works.tolist()))
    if intercept < 0.0:  # through the origin
        slope, intercept = float(works @ times / (works @ works)), 0.0
    return Line(float(intercept), float(slope), tuple(works.tolist()))


def fit_stages(records: list[Record]) -> dict[str, Line]:
    """One line per stage that some record ran, plus ``overhead`` (its median, as a constant)."""
    model: dict[str, Line] = {}
    for stage, work in STAGE_WORK.items():
        seen = [r for r in records if stage in r.stages]
        if seen:
            share = float(np.median([r.stages[stage] / max(1e-9, r.total_s) for r in seen]))
            model[stage] = _fit([(work(r.settings, r.size), r.stages[stage]) for r in seen],
                                share)
    if records:
        overheads = [r.overhead_s for r in records]
        model["overhead"] = Line(float(np.median(overheads)), 0.0, ())
    return model


def predict(model: dict[str, Line], settings: dict, size) -> float | None:
    """Seconds for a render of ``settings`` (a quality's fields) at ``size``; None when a
    stage it runs cannot be priced from the model."""
    if "overhead" not in model:
        return None
    total = model["overhead"].fixed_s
    for stage, work_of in STAGE_WORK.items():
        work = work_of(settings, size)
        if work == 0.0:  # a stage this quality does not run
            continue
        line = model.get(stage)
        if line is None:
            lender = model.get(BORROWS_RATE.get(stage, ""))
            if lender is None or lender.per_work_s <= 0.0:
                return None
            total += lender.per_work_s * work
            continue
        seconds = line.at(work)
        if seconds is None:
            return None
        total += seconds
    return total
