"""How long the renders a study still needs will take, from the renders already in its cache.

Each cached render knows its wall time: ``spec.json``'s ``wall_s`` (the whole render as the
cache made it: context or Mitsuba set-up, every frame or sample, writing the buffers), or, in
folders written before that was recorded, its ``meta.json``: the reference's ``total_ms``, the
real-time ``cold_ms`` plus its ``warm_frames_ms``. A missing render is estimated by the median
wall time of the cached renders most like it: same renderer, scene, quality and size, else same
renderer, quality and size, else same renderer and quality (the reference's quality sets its
cost far more than its size); with none such cached, it is counted as unknown. Times are
seconds on one worker (each render uses every core); the estimate is as good as the cached
renders are like the missing ones.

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

from experiments.cache import PARTIAL


@dataclass
class Estimate:
    missing: int = 0
    by_renderer: dict[str, int] = field(default_factory=dict)
    seconds: float = 0.0  # of the missing renders whose time could be estimated
    unknown: int = 0  # missing renders with no cached render of their renderer
    timings_used: int = 0  # cached renders the estimate is made from


def _group_keys(spec: dict) -> list[tuple]:
    """From the most to the least specific: what a cached render must share to stand in."""
    renderer = spec["renderer"]
    quality = spec.get("options", {}).get("quality")
    size = tuple(spec.get("size", ()))
    scene = spec.get("scene", {}).get("name")
    return [(renderer, scene, quality, size), (renderer, quality, size), (renderer, quality)]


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


def cached_timings(cache_dir) -> dict[tuple, list[float]]:
    """Group key -> wall times (s) of every cached render that records its kind and time;
    key ``()`` holds them all."""
    groups: dict[tuple, list[float]] = {(): []}
    root = Path(cache_dir)
    for folder in sorted(root.glob("*-*")) if root.is_dir() else ():
        if folder.name == PARTIAL:
            continue
        spec = _json(folder / "spec.json")
        if not isinstance(spec, dict):  # written before spec.json: what meta.json says
            meta = _json(folder / "meta.json")
            meta = meta if isinstance(meta, dict) else {}
            spec = {"renderer": meta.get("renderer"), "size": meta.get("size") or (),
                    "options": {"quality": meta.get("quality")},
                    "scene": {"name": meta.get("scene")}}
        seconds = render_seconds(folder)
        if spec.get("renderer") is None or seconds is None:
            continue
        for key in [()] + _group_keys(spec):
            groups.setdefault(key, []).append(seconds)
    return groups


def estimate_renders(specs: list[dict], cache_dir) -> Estimate:
    """The estimate for the render specs ``specs`` (the missing ones) from ``cache_dir``."""
    guess = Estimate(missing=len(specs))
    if not specs:
        return guess
    groups = cached_timings(cache_dir)
    guess.timings_used = len(groups[()])
    for spec in specs:
        guess.by_renderer[spec["renderer"]] = guess.by_renderer.get(spec["renderer"], 0) + 1
        times = next((groups[k] for k in _group_keys(spec) if k in groups), None)
        if times is None:
            guess.unknown += 1
        else:
            guess.seconds += statistics.median(times)
    return guess


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


def describe(guess: Estimate, total: int) -> str:
    """One line: how many renders are missing and about how long they take."""
    if not guess.missing:
        return f"0 of {total} renders missing: everything is cached"
    names = {"realtime": "real-time", "reference": "reference"}
    kinds = ", ".join(f"{n} {names.get(r, r)}" for r, n in sorted(guess.by_renderer.items()))
    line = f"{guess.missing} of {total} renders missing ({kinds})"
    if guess.unknown == guess.missing:
        return line + ": no timing in the cache to estimate their time from"
    line += (f": about {_duration(guess.seconds)} on one worker, from the wall times of "
             f"{guess.timings_used} cached renders")
    if guess.unknown:
        line += (f" ({guess.unknown} with no cached render of their renderer and quality not "
                 "counted)")
    return line
