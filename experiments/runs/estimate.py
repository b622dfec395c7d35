"""How long the renders a study still needs will take, from the renders already in its cache.

Each cached render knows its wall time: ``spec.json``'s ``wall_s`` (the whole render as the
cache made it: context or Mitsuba set-up, every frame or sample, writing the buffers), or, in
folders written before that was recorded, its ``meta.json``: the reference's ``total_ms``, the
real-time ``cold_ms`` plus its ``warm_frames_ms``. A missing render is estimated by the median
wall time of the cached renders most like it: same renderer, scene, quality and size, else same
renderer, quality and size. A reference render of a quality or size the cache does not hold is
then extrapolated stage by stage from the cached references' stage times, by samples, photons
and pixels (``experiments.runs.render_cost``); where the cache holds too little to extrapolate (one
amount of work per stage), the median of the same renderer and quality stands in, and with none
of that quality cached the render is unknown. Unknown renders are never folded into a total:
``describe`` says the estimated part and the unknown part separately. Times are seconds on one
worker (each render uses every core); the estimate is as good as the cached renders are like
the missing ones.

Example::

    >>> guess = estimate_renders(missing_specs, "results/default/renders")
    >>> print(describe(guess, total=185))
    24 of 185 renders missing (8 real-time, 16 reference): about 6.2 min on one worker ...
"""

from __future__ import annotations

import json
import statistics
from dataclasses import dataclass, field
from pathlib import Path

from experiments.runs import render_cost
from experiments.runs.cache import PARTIAL
from reference.errors import ReferenceUserError
from reference.quality import preset


@dataclass
class Estimate:
    missing: int = 0
    by_renderer: dict[str, int] = field(default_factory=dict)
    seconds: float = 0.0  # of the missing renders whose time could be estimated
    unknown: int = 0  # missing renders with nothing cached to estimate them from
    unknown_kinds: dict[str, int] = field(default_factory=dict)  # "reference paper": count
    extrapolated: int = 0  # missing renders priced by the stage model (another quality/size)
    timings_used: int = 0  # cached renders the estimate is made from


@dataclass
class CachedTimings:
    groups: dict[tuple, list[float]]  # group key -> wall times (s); () holds them all
    records: list[render_cost.Record]  # the references with stage times, for the model


def _quality(spec: dict):
    return spec.get("options", {}).get("quality")


def _group_keys(spec: dict) -> list[tuple]:
    """From the most to the least specific: what a cached render must share to stand in."""
    renderer = spec["renderer"]
    size = tuple(spec.get("size", ()))
    scene = spec.get("scene", {}).get("name")
    return [(renderer, scene, _quality(spec), size), (renderer, _quality(spec), size)]


def _json(path: Path):
    try:
        return json.loads(path.read_bytes())
    except (OSError, ValueError):
        return None


def render_seconds(folder) -> float | None:
    """The wall time of one cached render folder, or None when it records none."""
    folder = Path(folder)
    spec = _json(folder / "spec.json")
    if isinstance(spec, dict) and isinstance(spec.get("wall_s"), int | float):
        return float(spec["wall_s"])
    meta = _json(folder / "meta.json")
    if not isinstance(meta, dict):
        return None
    try:
        if meta.get("renderer") == "realtime" and "cold_ms" in meta:
            return (float(meta["cold_ms"]) + sum(map(float, meta.get("warm_frames_ms", [])))) \
                / 1000.0
        return float(meta["total_ms"]) / 1000.0
    except (KeyError, TypeError, ValueError):
        return None


def cached_timings(cache_dir) -> CachedTimings:
    """The wall times of every cached render that records its kind and time, grouped as
    ``_group_keys`` and by (renderer, quality), and the references' stage records."""
    found = CachedTimings({(): []}, [])
    root = Path(cache_dir)
    for folder in sorted(root.glob("*-*")) if root.is_dir() else ():
        if folder.name == PARTIAL:
            continue
        meta = _json(folder / "meta.json")
        meta = meta if isinstance(meta, dict) else {}
        spec = _json(folder / "spec.json")
        if not isinstance(spec, dict):  # written before spec.json: what meta.json says
            spec = {"renderer": meta.get("renderer"), "size": meta.get("size") or (),
                    "options": {"quality": meta.get("quality")},
                    "scene": {"name": meta.get("scene")}}
        seconds = render_seconds(folder)
        if spec.get("renderer") is None or seconds is None:
            continue
        for key in [(), (spec["renderer"], _quality(spec))] + _group_keys(spec):
            found.groups.setdefault(key, []).append(seconds)
        if spec["renderer"] == "reference":
            record = render_cost.record_from_meta(meta, spec.get("wall_s"))
            if record is not None:
                found.records.append(record)
    return found


def _settings(spec: dict) -> dict | None:
    """The quality fields of a reference spec (None for an unknown quality name)."""
    try:
        return preset(_quality(spec)).as_dict()
    except ReferenceUserError:
        return None


def estimate_renders(specs: list[dict], cache_dir) -> Estimate:
    """The estimate for the render specs ``specs`` (the missing ones) from ``cache_dir``."""
    guess = Estimate(missing=len(specs))
    if not specs:
        return guess
    cached = cached_timings(cache_dir)
    model = render_cost.fit_stages(cached.records)
    guess.timings_used = len(cached.groups[()])
    for spec in specs:
        renderer = spec["renderer"]
        guess.by_renderer[renderer] = guess.by_renderer.get(renderer, 0) + 1
        times = next((cached.groups[k] for k in _group_keys(spec) if k in cached.groups), None)
        if times is not None:
            guess.seconds += statistics.median(times)
            continue
        settings = _settings(spec) if renderer == "reference" else None
        seconds = render_cost.predict(model, settings, spec["size"]) if settings else None
        if seconds is not None:
            guess.seconds += seconds
            guess.extrapolated += 1
        elif (renderer, _quality(spec)) in cached.groups:
            guess.seconds += statistics.median(cached.groups[(renderer, _quality(spec))])
        else:
            guess.unknown += 1
            kind = " ".join(str(p) for p in (NAMES.get(renderer, renderer), _quality(spec))
                            if p is not None)
            guess.unknown_kinds[kind] = guess.unknown_kinds.get(kind, 0) + 1
    return guess


NAMES = {"realtime": "real-time", "reference": "reference"}


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


def describe(guess: Estimate, total: int) -> str:
    """One line: how many renders are missing and about how long they take; renders that
    cannot be estimated are named apart, never counted as taking no time."""
    if not guess.missing:
        return f"0 of {total} renders missing: everything is cached"
    kinds = ", ".join(f"{n} {NAMES.get(r, r)}" for r, n in sorted(guess.by_renderer.items()))
    line = f"{guess.missing} of {total} renders missing ({kinds})"
    if guess.unknown == guess.missing:
        return line + ": no timing in the cache to estimate their time from"
    known = guess.missing - guess.unknown
    subject = "" if not guess.unknown else f"the {known} that can be estimated take "
    line += (f": {subject}about {_duration(guess.seconds)} on one worker, from the wall times "
             f"of {guess.timings_used} cached renders")
    if guess.extrapolated:
        line += (f" ({guess.extrapolated} extrapolated stage by stage from other reference "
                 "qualities or sizes by samples, photons and pixels)")
    if guess.unknown:
        unknown = ", ".join(f"{n} {kind}" for kind, n in sorted(guess.unknown_kinds.items()))
        line += (f"; not in that time: {unknown} with nothing cached to estimate from (cache "
                 "one render of that quality at two sizes, or two qualities, first)")
    return line
