"""The manifest of one comparison page: what ``static/page.js`` shows, as JSON.

Per image (each real-time entry, then the reference): its label, the data key of the buffer it
displays (``data_folder``), its render settings, and for an entry the error maps of the pair
it forms with the reference (keys of ``abs``, ``rel``, ``flip`` where the effect has one), the
pair's mask, the statistic of each map under the mask and the study's scores (``scores``).
An entry whose render cannot be read is left out and named in ``unreadable`` (a page
needs the reference and one entry). The reference carries its noise (``sigma``, where its
buffer has sampling noise). ``ranges`` holds the top of each colour bar, shared by every pair
of the page (``abs`` with the reference's noise, which is in the same units) so that flipping
between pairs keeps one scale.

Example::

    >>> manifest = comparison_manifest(comparison, RenderReader(cache), DataFolder(report))
    >>> [image["label"] for image in manifest["images"]]
    ['seed', 'schlick', 'preset:best', 'reference']
"""

from __future__ import annotations

import numpy as np

from experiments.measure.effects import EFFECTS, effect_mask
from experiments.report.web.catalogue import Comparison
from experiments.report.web.data_folder import DataFolder, RenderReader
from experiments.report.web.error_maps import (
    MAP_LABELS,
    SIGMA_LABEL,
    display_range,
    map_statistics,
    pair_maps,
    sigma_map,
)
from experiments.report.web.scores import score_cells
from scene.errors import UserError
from scene.images import DEFAULT_EXPOSURE

UNREADABLE = (OSError, ValueError, UserError)  # what a damaged render directory raises


class UnreadableRendersError(UserError):
    """No real-time render of a comparison could be read."""


def stems_of(effect) -> tuple[str, tuple[str, ...]]:
    """(the buffer the page displays, every buffer a pair's maps read)."""
    if effect.kind == "geometry":
        read = ("position", "normal")
        shown = "normal"
    else:
        read = (effect.buffer,)
        shown = effect.buffer
    return shown, read + ((effect.mask,) if effect.mask else ())


def comparison_manifest(comparison: Comparison, reader: RenderReader, data: DataFolder,
                        links: dict | None = None) -> dict:
    effect = EFFECTS[comparison.effect]
    shown, stems = stems_of(effect)
    images, abs_maps, rel_maps, masks, unreadable = [], [], [], [], []
    for entry in comparison.entries:
        reference = reader.buffers("reference", entry.reference_hash, stems)
        try:
            test = reader.buffers("realtime", entry.realtime_hash, stems)
        except UNREADABLE as error:  # one damaged render leaves its own image out
            unreadable.append(f"{entry.label}: {error}")
            continue
        maps = pair_maps(effect, test, reference)
        mask = effect_mask(effect, test, [reference])
        pair = f"pairs/{entry.realtime_hash}-{entry.reference_hash}-{effect.buffer}-{effect.kind}"
        image = {"label": entry.label, "variant": entry.variant, "reference": False,
                 "data": data.array(f"realtime-{entry.realtime_hash}/{shown}", test[shown]),
                 "settings": data.settings(reader.directory("realtime", entry.realtime_hash)),
                 "maps": {name: data.array(f"{pair}/{name}", values)
                          for name, values in maps.items()},
                 "mask": (data.array(f"{pair}/mask", mask.astype(np.uint8), "u8")
                          if mask is not None else None),
                 "statistics": map_statistics(effect.kind, maps, mask),
                 "scores": score_cells(entry.rows)}
        images.append(image)
        abs_maps.append(maps["abs"])
        rel_maps.append(maps["rel"])
        masks.append(mask)
    if not images:
        raise UnreadableRendersError("; ".join(unreadable))
    key = comparison.reference_hash
    reference = reader.buffers("reference", key, stems)
    sigma = sigma_map(reader.directory("reference", key), effect)
    images.append({"label": "reference", "variant": "reference", "reference": True,
                   "data": data.array(f"reference-{key}/{shown}", reference[shown]),
                   "settings": data.settings(reader.directory("reference", key)),
                   "sigma": (data.array(f"reference-{key}/{effect.buffer}_sigma", sigma)
                             if sigma is not None else None)})
    noise = [sigma] * len(masks) if sigma is not None else []
    return {
        "title": comparison.title, "scene": comparison.scene, "effect": comparison.effect,
        "parameter": comparison.parameter, "value": comparison.value,
        "kind": effect.kind, "value_range": effect.value_range, "exposure": DEFAULT_EXPOSURE,
        "width": int(reference[shown].shape[1]), "height": int(reference[shown].shape[0]),
        "images": images, "missing": list(comparison.missing), "unreadable": unreadable,
        "map_labels": {**MAP_LABELS[effect.kind], "sigma": SIGMA_LABEL},
        "ranges": {"abs": display_range(abs_maps + noise, masks + masks[:len(noise)]),
                   "rel": display_range(rel_maps, masks), "flip": 1.0},
        "quantities": {"realtime": effect.realtime_quantity,
                       "reference": effect.reference_quantity},
        "links": links or {},
    }
