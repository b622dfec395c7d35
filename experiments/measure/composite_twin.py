"""A numpy twin of the real-time composite: the final pass's water shading, term by term.

The final pass (``realtime/shaders/final_water.frag.glsl``) shades a water pixel with

    colour = compose_water(reflection, apply_murk(refraction, T), R)

where ``compose_water`` comes from ``variants/composite/<name>.glsl`` and ``apply_murk`` from
``variants/absorption/<name>.glsl``; a pixel without water keeps the solid seen straight
through it. The shader functions' numpy twins are below, in one table per effect keyed by twin
name; which twin a variant uses is the ``//! twin:`` line of its GLSL file
(``realtime.variants``), so variants that share a formula share a twin. A variant that declares
no twin, or one not in the table, raises ``NoTwinError``;
``tests/experiments/test_composite_twin.py`` holds every shipped variant's twin to its shader.

All functions take plain arrays: reflection, refraction (H, W, 3) radiance; reflectance R
(H, W) or (H, W, 1); transmittance T (H, W), (H, W, 1) or (H, W, 3); water mask (H, W).

Example::

    >>> image = composite(reflection, refraction, fresnel, absorption, water_mask,
    ...                   background=final, water_colour_rgb=(0.02, 0.08, 0.1), ior=1.333)
"""

from __future__ import annotations

import numpy as np

from realtime.errors import VariantError
from realtime.variants import variant as variant_declaration


class NoTwinError(KeyError):
    """A composite or absorption variant whose shader function has no numpy twin (or no such
    variant)."""


def _mix(x, y, a):
    """GLSL ``mix(x, y, a)`` = x (1 - a) + y a."""
    return x * (1.0 - a) + y * a


def _murk_to_colour(refraction, transmittance, water_colour):
    # apply_murk of twin murk_to_colour: refraction * T + water_colour * (1 - T)
    return refraction * transmittance + water_colour * (1.0 - transmittance)


def _murk_multiply(refraction, transmittance, water_colour):
    # apply_murk of twin murk_multiply: refraction * T (no in-scattered colour)
    return refraction * transmittance


def _compose_mix(reflection, murky_refraction, reflectance, ior):
    # compose_water of twin mix: mix(murky_refraction, reflection, R)
    return _mix(murky_refraction, reflection, reflectance)


def _compose_physical(reflection, murky_refraction, reflectance, ior):
    # compose_water of twin physical: R reflection + (1 - R) murky / eta^2
    return reflectance * reflection + (1.0 - reflectance) * murky_refraction / (ior * ior)


TWINS = {  # effect -> twin name -> the numpy function of the shader's
    "absorption": {"murk_to_colour": _murk_to_colour, "murk_multiply": _murk_multiply},
    "composite": {"mix": _compose_mix, "physical": _compose_physical},
}


def _channel(array) -> np.ndarray:
    """(H, W) or (H, W, 1|3) -> (H, W, 1|3), float64."""
    array = np.asarray(array, np.float64)
    return array[..., None] if array.ndim == 2 else array


def twin_of(effect: str, name: str):
    """The numpy function of one absorption or composite variant, as its GLSL file names it."""
    try:
        declared = variant_declaration(effect, name)
    except VariantError as error:
        raise NoTwinError(f"the {effect} variant {name!r} has no numpy twin: {error}") from None
    table = TWINS[effect]
    if declared.twin is None:
        raise NoTwinError(f"the {effect} variant {name!r} declares no numpy twin: add "
                          f"'//! twin: <name>' to {declared.path} "
                          f"(twins: {', '.join(table)})")
    if declared.twin not in table:
        raise NoTwinError(f"the {effect} variant {name!r} declares the twin "
                          f"{declared.twin!r}, which experiments/measure/composite_twin.py "
                          f"does not have (twins: {', '.join(table)})")
    return table[declared.twin]


def apply_murk(refraction, transmittance, water_colour, variant: str = "seed") -> np.ndarray:
    """The murky refraction of ``variants/absorption/<variant>.glsl``."""
    function = twin_of("absorption", variant)
    return function(_channel(refraction), _channel(transmittance),
                    np.asarray(water_colour, np.float64).reshape(1, 1, 3))


def compose_water(reflection, murky_refraction, reflectance, variant: str = "seed", *,
                  ior: float) -> np.ndarray:
    """The water colour of ``variants/composite/<variant>.glsl``; ``ior`` is the water's."""
    function = twin_of("composite", variant)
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
