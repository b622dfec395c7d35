"""The error maps of one pair (a real-time image against the reference), per pixel.

Per effect kind (``experiments.measure.effects``), each map is (h, w) float, unmasked (the page
greys out the pixels outside both renderers' masks):

- ``image``: ``abs`` = |a - b| of linear radiance, mean over RGB; ``rel`` = |a - b| /
  sqrt(b^2 + eps), the root mean square over RGB, whose mean square under the mask is the
  study's relMSE (eps = ``RELMSE_EPSILON``); ``flip`` = FLIP's own LDR error map of the
  tone-mapped images (``flip_evaluator``, as the study's FLIP score: its mean under the mask).
- ``scalar``: ``abs`` = |a - b| (its mean under the mask is the MAE), ``rel`` as above, ``flip``
  = the LDR FLIP map of the displayed maps (each divided by the effect's value range), which is
  not a study metric.
- ``geometry``: ``abs`` = the distance between the surface points (m, mean: position error),
  ``rel`` = the angle between the normals (degrees, mean: normal error); no FLIP map.

``sigma_map`` is the reference's per-pixel standard error (``<buffer>_sigma.exr``, mean over
RGB), ``None`` for a buffer without sampling noise.

Example::

    >>> maps = pair_maps(EFFECTS["composite"], test_buffers, reference_buffers)
    >>> sorted(maps)
    ['abs', 'flip', 'rel']
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from experiments.measure.effects import Effect
from experiments.measure.metrics import RELMSE_EPSILON, normal_angles, relative_squared_errors
from experiments.measure.render_dirs import read_buffer
from scene.images import tonemap

MAP_LABELS = {  # kind -> map -> what the page's colour bar names
    "image": {"abs": "|a \u2212 b| (linear radiance)", "rel": "|a \u2212 b| / \u221a(b\u00b2 + "
              f"{RELMSE_EPSILON:g}) (mean square: relMSE)", "flip": "FLIP (LDR, tone-mapped)"},
    "scalar": {"abs": "|a \u2212 b| (mean: MAE)", "rel": "|a \u2212 b| / \u221a(b\u00b2 + "
               f"{RELMSE_EPSILON:g})", "flip": "FLIP of the displayed maps (not a study metric)"},
    "geometry": {"abs": "position error (m)", "rel": "normal error (degrees)"},
}
SIGMA_LABEL = "reference noise: per-pixel standard error"


def channels(array) -> np.ndarray:
    """(h, w, c) float64 of an (h, w) or (h, w, c) buffer."""
    array = np.asarray(array, np.float64)
    return array[..., None] if array.ndim == 2 else array


def relative_difference(a, b) -> np.ndarray:
    return np.sqrt(relative_squared_errors(channels(a), channels(b)))


def flip_map(test_display, reference_display) -> np.ndarray:
    """FLIP's LDR error map of two display images in [0, 1] ((h, w) or (h, w, 3))."""
    import flip_evaluator  # heavy: FLIP's native module, only when a report is built

    def rgb(image):
        image = channels(image)
        image = np.repeat(image, 3, axis=-1) if image.shape[-1] == 1 else image
        return np.ascontiguousarray(image, np.float32)

    error, _, _ = flip_evaluator.evaluate(rgb(reference_display), rgb(test_display), "LDR",
                                          applyMagma=False)
    return np.asarray(error, np.float64).reshape(np.shape(test_display)[:2])


def pair_maps(effect: Effect, test: dict, reference: dict) -> dict[str, np.ndarray]:
    """The error maps of ``test`` against ``reference`` (buffers by stem) for ``effect``."""
    if effect.kind == "geometry":
        position = np.linalg.norm(channels(test["position"]) - channels(reference["position"]),
                                  axis=-1)
        return {"abs": position, "rel": normal_angles(test["normal"], reference["normal"])}
    a, b = channels(test[effect.buffer]), channels(reference[effect.buffer])
    if effect.kind == "image":
        shown = tonemap(a), tonemap(b)
    else:
        shown = np.clip(a / effect.value_range, 0, 1), np.clip(b / effect.value_range, 0, 1)
    return {"abs": np.abs(a - b).mean(-1), "rel": relative_difference(a, b),
            "flip": flip_map(*shown)}


def sigma_map(reference_dir: Path, effect: Effect) -> np.ndarray | None:
    """The reference's standard error of the effect's buffer, or None where it has none."""
    path = Path(reference_dir) / f"{effect.buffer}_sigma.exr"
    if effect.kind == "geometry" or not path.is_file():
        return None
    return channels(read_buffer(path)).mean(-1)


def display_range(maps: list[np.ndarray], masks: list[np.ndarray | None]) -> float:
    """The top of a colour bar shared by ``maps``: the largest 99th percentile under each
    map's mask (1 where every map is 0 there)."""
    tops = []
    for values, mask in zip(maps, masks):
        chosen = values[mask] if mask is not None else values.ravel()
        chosen = chosen[np.isfinite(chosen)]
        if chosen.size:
            tops.append(float(np.percentile(chosen, 99.0)))
    top = max(tops, default=0.0)
    return top if top > 0.0 else 1.0


# kind -> map -> (statistic, how it reduces the map under the mask): what the page prints
# beside each map, the statistic the study's score of that metric takes over one seed
MAP_STATISTICS = {
    "image": {"abs": ("mean", "mean"), "rel": ("mean square (relMSE)", "mean_square"),
              "flip": ("mean (FLIP)", "mean")},
    "scalar": {"abs": ("mean (MAE)", "mean"), "rel": ("mean square", "mean_square"),
               "flip": ("mean", "mean")},
    "geometry": {"abs": ("mean (position error)", "mean"),
                 "rel": ("mean (normal error)", "mean")},
}


def map_statistics(kind: str, maps: dict[str, np.ndarray], mask) -> dict[str, dict]:
    """Per map: ``{"name": statistic, "value": number or None}`` under ``mask`` (None: all)."""
    result = {}
    for name, values in maps.items():
        statistic, reduce = MAP_STATISTICS[kind][name]
        chosen = values[mask] if mask is not None else values.ravel()
        chosen = chosen ** 2 if reduce == "mean_square" else chosen
        value = float(chosen.mean()) if chosen.size else None
        result[name] = {"name": statistic, "value": value}
    return result
