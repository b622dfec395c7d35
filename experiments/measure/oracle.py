"""Oracle attribution: the real-time composite with water-surface terms taken from the reference.

The real-time composite is recomputed by its numpy twin (``experiments.measure.composite_twin``)
from the real-time term buffers, with some of the four terms

    fresnel     reflectance R
    reflection  radiance along the reflected ray
    refraction  radiance along the refracted ray, before absorption
    absorption  transmittance T

replaced by the reference's buffer of the same name on the pixels where both renderers see
water; every other pixel and term stays the real-time one. With nothing replaced the result is
the real-time final image (the twin is exact); with all four replaced, what error remains is
the composite formula's own (one bounce; the seed's has no 1/eta^2), the real-time solids'
and where the two water masks differ. ``oracle_composite(reference, reference, TERMS, ...)``
composes the reference's own terms, mask and solids: what the composition (its formula, and
its terms taken at each pixel's centre) leaves.

Example::

    >>> image = oracle_composite(realtime, reference, ["fresnel"], (0.02, 0.08, 0.1), ior=1.333)
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from experiments.measure.composite_twin import composite

TERMS = ("fresnel", "reflection", "refraction", "absorption")
BUFFERS = TERMS + ("water_mask", "final")  # what the oracle reads from a render directory


def both_water(realtime_mask, reference_mask) -> np.ndarray:
    """(H, W) bool: the pixels where both renderers see water."""
    def flat(mask):
        mask = np.asarray(mask) > 0.5
        return mask[..., 0] if mask.ndim == 3 else mask

    return flat(realtime_mask) & flat(reference_mask)


def _channels(array) -> np.ndarray:
    array = np.asarray(array, np.float64)
    return array[..., None] if array.ndim == 2 else array


def replace_terms(realtime: dict, reference: dict, names: Iterable[str], mask) -> dict:
    """The four terms: the reference's where ``mask`` for each of ``names``, else the
    real-time one. Arrays come back (H, W, C), C the wider of the two sides' channels."""
    names = tuple(names)
    unknown = [n for n in names if n not in TERMS]
    if unknown:
        raise ValueError(f"no oracle term {', '.join(unknown)}; terms are {', '.join(TERMS)}")
    keep = np.asarray(mask, bool)[..., None]
    terms = {}
    for term in TERMS:
        own = _channels(realtime[term])
        terms[term] = np.where(keep, _channels(reference[term]), own) if term in names else own
    return terms


def oracle_composite(realtime: dict, reference: dict, names: Iterable[str], water_colour,
                     composite_variant: str = "seed", absorption_variant: str = "seed", *,
                     ior: float) -> np.ndarray:
    """The real-time final image recomputed with the ``names`` terms from ``reference``.

    ``realtime`` and ``reference`` map buffer stems to arrays: the four ``TERMS`` and
    ``water_mask``; ``realtime`` also ``final`` (kept where the real-time side sees no water).
    """
    mask = both_water(realtime["water_mask"], reference["water_mask"])
    terms = replace_terms(realtime, reference, names, mask)
    return composite(terms["reflection"], terms["refraction"], terms["fresnel"],
                     terms["absorption"], realtime["water_mask"], realtime["final"],
                     water_colour, composite_variant, absorption_variant, ior=ior)


def improvement(seed_score: float, score: float, higher_is_better: bool) -> float:
    """How much better ``score`` is than ``seed_score`` (positive: the error fell)."""
    return score - seed_score if higher_is_better else seed_score - score
