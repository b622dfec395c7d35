"""A numpy twin of the real-time composite: the final pass's water shading, term by term.

The final pass (``realtime/shaders/final_water.frag.glsl``) shades a water pixel with

    colour = compose_water(reflection, apply_murk(refraction, T), R)

where ``compose_water`` comes from ``variants/composite/<name>.glsl`` and ``apply_murk`` from
``variants/absorption/<name>.glsl``; a pixel without water keeps the solid seen straight
through it. Each shader function has its numpy twin below, in a table keyed by variant name;
``tests/experiments/test_composite_twin.py`` holds every table entry to its shader and fails
for a variant file that has no twin here.

All functions take plain arrays: reflection, refraction (H, W, 3) radiance; reflectance R
(H, W) or (H, W, 1); transmittance T (H, W), (H, W, 1) or (H, W, 3); water mask (H, W).

Example::

    >>> image = composite(reflection, refraction, fresnel, absorption, water_mask,
    ...                   background=final, water_colour_rgb=(0.02, 0.08, 0.1), ior=1.333)
"""

from __future__ import annotations

import numpy as np


class NoTwinError(KeyError):
    """A composite or absorption variant whose shader function has no numpy twin."""


def _mix(x, y, a):
    """GLSL ``mix(x, y, a)`` = x (1 - a) + y a."""
    return x * (1.0 - a) + y * a


def _murk_to_colour(refraction, transmittance, water_colour):
    # variants/absorption/seed.glsl: refraction * T + water_colour * (1 - T)
    return refraction * transmittance + water_colour * (1.0 - transmittance)


def _murk_multiply(refraction, transmittance, water_colour):
    # variants/absorption/beer_lambert.glsl: refraction * T (no in-scattered colour)
    return refraction * transmittance


def _compose_mix(reflection, murky_refraction, reflectance, ior):
    # variants/composite/seed.glsl: mix(murky_refraction, reflection, R)
    return _mix(murky_refraction, reflection, reflectance)


def _compose_physical(reflection, murky_refraction, reflectance, ior):
    # variants/composite/physical.glsl: R reflection + (1 - R) murky / eta^2
    return reflectance * reflection + (1.0 - reflectance) * murky_refraction / (ior * ior)


APPLY_MURK = {
    "seed": _murk_to_colour,
    "linear_depth": _murk_to_colour,
    "beer_lambert": _murk_multiply,
    "beer_lambert_refracted": _murk_multiply,
}
COMPOSE_WATER = {
    "seed": _compose_mix,
    "physical": _compose_physical,
}


def _channel(array) -> np.ndarray:
    """(H, W) or (H, W, 1|3) -> (H, W, 1|3), float64."""
    array = np.asarray(array, np.float64)
    return array[..., None] if array.ndim == 2 else array


def _lookup(table: dict, kind: str, name: str):
    if name not in table:
        raise NoTwinError(f"the {kind} variant {name!r} has no numpy twin in "
                          f"experiments/measure/composite_twin.py "
                          f"(twins: {', '.join(sorted(table))})")
    return table[name]


def apply_murk(refraction, transmittance, water_colour, variant: str = "seed") -> np.ndarray:
    """The murky refraction of ``variants/absorption/<variant>.glsl``."""
    function = _lookup(APPLY_MURK, "absorption", variant)
    return function(_channel(refraction), _channel(transmittance),
                    np.asarray(water_colour, np.float64).reshape(1, 1, 3))


def compose_water(reflection, murky_refraction, reflectance, variant: str = "seed", *,
                  ior: float) -> np.ndarray:
    """The water colour of ``variants/composite/<variant>.glsl``; ``ior`` is the water's."""
    function = _lookup(COMPOSE_WATER, "composite", variant)
    return function(_channel(reflection), _channel(murky_refraction), _channel(reflectance),
                    float(ior))


def water_shading(reflection, refraction, reflectance, transmittance, water_colour_rgb,
                  composite_variant: str = "seed", absorption_variant: str = "seed", *,
                  ior: float):
    """The shaded colour of every pixel as if it were water, (H, W, 3)."""
    murky = apply_murk(refraction, transmittance, water_colour_rgb, absorption_variant)
    colour = compose_water(reflection, murky, reflectance, composite_variant, ior=ior)
    return np.broadcast_to(colour, np.shape(reflection)[:2] + (3,))


def composite(reflection, refraction, reflectance, transmittance, water_mask, background,
              water_colour_rgb, composite_variant: str = "seed",
              absorption_variant: str = "seed", *, ior: float) -> np.ndarray:
    """The final image: the water shading where ``water_mask`` > 0.5, ``background`` (the
    solids' radiance, e.g. the real-time final's non-water pixels) elsewhere; ``ior`` is the
    water's index of refraction."""
    colour = water_shading(reflection, refraction, reflectance, transmittance, water_colour_rgb,
                           composite_variant, absorption_variant, ior=ior)
    mask = np.asarray(water_mask) > 0.5
    if mask.ndim == 3:
        mask = mask[..., 0]
    return np.where(mask[..., None], colour, np.asarray(background, np.float64))
