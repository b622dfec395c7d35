"""What a scene dict of ``tests.scene_strategies`` holds and how it ended: the tally of a run.

``scene_features(data)`` reads the dict itself (not the loaded scene), so that it also names
what a refused scene held. The labels: objects per kind, crossing the still surface or not,
on the floor, touching or cutting a wall, overlapping another; no waves, one or several, per
kind, calm, gentle or steep (by the bound sum A k kappa of the surface's slope); the sun at the
zenith, high, low or near the horizon; the camera over the pool or outside it, high, low over
the crests or close to a wall; deep or shallow, clear or murky water; non-square and tiny
images; patterned materials.

``refusal_outcome(error)`` checks a refusal and names it; ``per_profile`` gives a number of
examples per hypothesis profile; ``tally(renderer, data, outcome)`` adds one scene to
``tests.fuzz.tally.SCENE_TALLY``, which the terminal summary prints. Example::

    tally("realtime", data, "rendered")
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from hypothesis import settings

from scene.errors import SceneError
from scene.images import read_exr
from tests.fuzz.tally import SCENE_TALLY

# the keys of the loader's rules between fields (scene.loading, scene.renderable) that a drawn
# scene can break; every value is drawn within its own range
REFUSAL_KEYS = ("water.waves", "camera.position", "camera.up")
STEEP_SLOPE = 1.0  # the bound of |grad W| above which waves count as steep
CALM_SLOPE = 0.05


def object_box(obj: dict) -> list[tuple[float, float]]:
    """(low, high) along x, y and z of a drawn object."""
    c = obj["center"]
    if obj["kind"] == "box":
        return [(v - s / 2.0, v + s / 2.0) for v, s in zip(c, obj["size"])]
    r = obj["radius"]
    y = (c[1] - r, c[1] + r) if obj["kind"] == "sphere" else (c[1], c[1] + obj["height"])
    return [(c[0] - r, c[0] + r), y, (c[2] - r, c[2] + r)]


def _overlap(a, b) -> bool:
    return all(lo_a < hi_b and lo_b < hi_a for (lo_a, hi_a), (lo_b, hi_b) in zip(a, b))


def _object_features(data: dict) -> list[str]:
    pool, level = data["pool"], data["water"]["level"]
    hx, hz = pool["size"][0] / 2.0, pool["size"][1] / 2.0
    labels, boxes = [], []
    for obj in data["objects"]:
        kind = obj["kind"]
        (x0, x1), (y0, y1), (z0, z1) = box = object_box(obj)
        crossing = y0 < level < y1
        labels += [kind, f"{kind} {'crossing' if crossing else 'not crossing'} the surface"]
        if math.isclose(y0, pool["floor"], abs_tol=1e-9):
            labels.append("object on the floor")
        if x1 >= hx or x0 <= -hx or z1 >= hz or z0 <= -hz:
            labels.append("object touching or cutting a wall")
        if any(_overlap(box, other) for other in boxes):
            labels.append("objects overlapping")
        boxes.append(box)
    return labels


def _wave_features(waves: list[dict]) -> list[str]:
    if not waves:
        return ["no waves", "calm water"]
    labels = ["one wave" if len(waves) == 1 else "several waves"]
    labels += [f"{w['kind']} wave" for w in waves]
    slope = sum(w["amplitude"] * w["peak_power"] * 2.0 * math.pi / w["wavelength"]
                for w in waves)
    labels.append("steep waves" if slope >= STEEP_SLOPE else
                  "calm water" if slope < CALM_SLOPE else "gentle waves")
    return labels


def _view_features(data: dict) -> list[str]:
    pool, water, camera = data["pool"], data["water"], data["camera"]
    hx, hz = pool["size"][0] / 2.0, pool["size"][1] / 2.0
    crest = water["level"] + sum(w["amplitude"] for w in water["waves"])
    x, y, z = camera["position"]
    over = abs(x) < hx and abs(z) < hz
    labels = ["camera over the pool" if over else "camera outside the pool"]
    if y - crest >= 2.0:
        labels.append("camera high")
    if over and y - crest < 0.3:
        labels.append("camera low over the water")
    if over and min(hx - abs(x), hz - abs(z)) < 0.1:
        labels.append("camera close to a wall")
    d = data["sun"]["direction"]
    elevation = math.degrees(math.asin(d[1] / math.sqrt(sum(v * v for v in d))))
    labels.append("sun at the zenith" if elevation > 89.99 else "sun high" if elevation >= 45
                  else "sun low" if elevation >= 1.0 else "sun near the horizon")
    w, h = camera["resolution"]
    if w != h:
        labels.append("non-square image")
    if min(w, h) < 8:
        labels.append("image under 8 px")
    return labels


def scene_features(data: dict) -> list[str]:
    """The labels of one drawn scene (see the module's docstring)."""
    water = data["water"]
    depth = water["level"] - data["pool"]["floor"]
    labels = _object_features(data) + _wave_features(water["waves"]) + _view_features(data)
    labels.append("deep water" if depth >= 3.0 else "shallow water" if depth < 0.3
                  else "medium depth")
    murk = max(water["absorption"])
    labels.append("clear water" if murk == 0.0 else "murky water" if murk >= 1.0
                  else "slightly absorbing water")
    if any("pattern" in m for m in data["materials"].values()):
        labels.append("patterned material")
    return labels


def tally(renderer: str, data: dict, outcome: str) -> None:
    """Count one scene tried by ``renderer``: its labels and its outcome."""
    counts = SCENE_TALLY[renderer]
    counts["scenes"] += 1
    counts[outcome] += 1
    counts.update(scene_features(data))


def refusal_outcome(error: SceneError) -> str:
    """``refused KEY`` for the tally, after checking that the refusal is one line naming the
    key of one of the loader's rules between fields."""
    assert "\n" not in str(error) and error.key in REFUSAL_KEYS, str(error)
    return f"refused {error.key}"


def per_profile(default: int, thorough: int) -> int:
    """A number of examples for the hypothesis profile that tests/conftest.py loaded."""
    return thorough if settings.get_current_profile_name() == "thorough" else default


def assert_finite_render(out, size) -> None:
    """Every EXR a render wrote into ``out`` is finite, and its final image ``size`` big."""
    outputs = {path.stem: read_exr(path) for path in Path(out).glob("*.exr")}
    assert outputs["final"].shape == (size[1], size[0], 3)
    for name, image in outputs.items():
        bad = int((~np.isfinite(image)).sum())
        assert bad == 0, f"{name}.exr has {bad} NaN or infinite values"
