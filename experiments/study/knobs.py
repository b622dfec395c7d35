"""Which ``[realtime]`` knobs each effect's seed technique has, and the box a tune searches.

The table ``KNOBS`` is the one place that says which knob belongs to which effect. Each knob
tunes one sentence of the report (the 2014 "Real Time Rendering Optical Effects of Water"):

- absorption (seed murk, "a simple subtraction is not possible"):
  ``murk_z_scale`` and ``murk_z_power`` shape d = scale (z_behind^power - z_water^power);
  ``water_colour`` is the colour the murk blends towards. The absorption buffer holds the
  transmittance 1 - d, which the colour does not change, so the colour is tuned only when
  named (``--knobs water_colour``) and then leaves the absorption score where it was.
- refraction ("the refractive perturbation was scaled by a factor of the depth ... raising
  the depths to some power"): ``refraction_strength`` and ``refraction_z_power``.
- reflection (the du/dv-perturbed planar reflection): ``reflection_strength``.
- caustics (the caustic map's Gaussian-weighted direction match over a neighbourhood):
  ``caustic_sigma`` (Gaussian width), ``caustic_neighbourhood`` (sample radius, texels) and
  ``caustic_gain``.
- shadows (one depth comparison less a bias): ``shadow_bias``.

Fresnel, geometry and the composite have no free knob in their seed (the Fresnel factor is
1 - dot(view, normal); the geometry is the wave model; the composite is the report's blend).

Bounds. Each knob's box starts from ``scene.model.Realtime``'s declared range and is narrowed
where that range is open-ended (the reason is beside each knob), then widened to hold the
scene's own value, so that the default is always a point of the search. Knobs whose useful
values span decades (a power of a depth-buffer value within a thousandth of 1, a scale of
their difference, a Gaussian width) are searched on a log scale. Integer knobs are rounded.

Example::

    >>> [k.name for k in knobs_of("caustics")]
    ['caustic_sigma', 'caustic_neighbourhood', 'caustic_gain']
    >>> box = search_box(load_scene("pool"), "absorption")
    >>> box.to_knobs(box.start())["murk_z_scale"]
    0.4
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from scene.errors import UserError
from scene.model import Realtime


class KnobError(UserError):
    """A knob name that is unknown, belongs to another effect, or an effect with no knobs."""


@dataclass(frozen=True)
class Knob:
    name: str  # field of scene.model.Realtime (``water_colour`` stands for its three channels)
    effect: str
    low: float  # the search box, before widening to hold the scene's value
    high: float
    log: bool = False  # search log10(value)
    integer: bool = False
    tuned_by_default: bool = True
    why: str = ""  # why the box is narrower than the declared range


KNOBS = (
    Knob("murk_z_scale", "absorption", 1e-3, 1e4, log=True,
         why="declared > 0 with no upper end: 1e-3 leaves a clear view (d below 1e-3 on any "
             "depth-buffer difference), 1e4 turns a 1e-4 difference (30 m away) opaque"),
    Knob("murk_z_power", "absorption", 1.0, 1e5, log=True,
         why="declared > 0 with no upper end: z^power ~ exp(-power n / e) with n = 1 cm, so a "
             "power below 1 flattens every difference and above 1e5 zeroes z^power nearer "
             "than 1 km"),
    Knob("water_colour", "absorption", 0.0, 1.0, tuned_by_default=False,
         why="declared >= 0: a murk radiance above 1 is brighter than the sky of every "
             "shipped scene"),
    Knob("refraction_strength", "refraction", 0.0, 1.0,
         why="declared >= 0: an offset of 1 x grad W moves the lookup by the whole screen "
             "for a slope of 1"),
    Knob("refraction_z_power", "refraction", 1.0, 1e5, log=True,
         why="declared > 0: as murk_z_power, the factor 1 - z^power is 0 for a power below "
             "1 and 1 everywhere above 1e5"),
    Knob("reflection_strength", "reflection", 0.0, 0.5,
         why="declared >= 0: an offset of 0.5 x grad W leaves the reflection texture for "
             "slopes above 1"),
    Knob("caustic_sigma", "caustics", 1e-3, 1.0, log=True,
         why="declared > 0: directions are unit vectors, so a width above 1 matches every "
             "direction, and below 1e-3 none"),
    Knob("caustic_neighbourhood", "caustics", 0, 16, integer=True),
    Knob("caustic_gain", "caustics", 0.0, 4.0,
         why="declared >= 0: the caustics compare as E / E_sun within [0, 4] (their SSIM "
             "range)"),
    Knob("shadow_bias", "shadows", 0.0, 0.05,
         why="declared >= 0: above 5 % of the depth range every shipped scene shows only "
             "peter-panning (the default study's bias sweep)"),
)
KNOB_BY_NAME = {knob.name: knob for knob in KNOBS}
TUNABLE_EFFECTS = tuple(dict.fromkeys(knob.effect for knob in KNOBS))
_FIELDS = {f.name for f in dataclasses.fields(Realtime)}
assert all(knob.name in _FIELDS for knob in KNOBS), "a knob that scene.model does not declare"


def knobs_of(effect: str) -> tuple[Knob, ...]:
    return tuple(knob for knob in KNOBS if knob.effect == effect)


def choose_knobs(effect: str, names=None) -> tuple[Knob, ...]:
    """The knobs to tune: ``names`` (checked) or the effect's default set."""
    own = knobs_of(effect)
    if not own:
        raise KnobError(f"effect {effect!r} has no knobs to tune (effects with knobs: "
                        f"{', '.join(TUNABLE_EFFECTS)})")
    if not names:
        return tuple(knob for knob in own if knob.tuned_by_default)
    chosen = []
    for name in names:
        knob = KNOB_BY_NAME.get(name)
        if knob is None:
            raise KnobError(f"unknown knob {name!r}; the knobs of {effect} are "
                            f"{', '.join(k.name for k in own)}")
        if knob.effect != effect:
            raise KnobError(f"knob {name!r} belongs to {knob.effect}, not {effect}; the knobs "
                            f"of {effect} are {', '.join(k.name for k in own)}")
        if knob not in chosen:
            chosen.append(knob)
    return tuple(chosen)


@dataclass(frozen=True)
class Coordinate:
    """One search coordinate: a knob, or one channel of a colour knob."""
    knob: Knob
    channel: int | None
    low: float  # in the searched scale (log10 for log knobs)
    high: float

    @property
    def key(self) -> str:
        return self.knob.name + ("" if self.channel is None else f".{self.channel}")

    def value(self, unit: float) -> float | int:
        """The knob's value at ``unit`` in [0, 1] along this coordinate."""
        searched = self.low + float(np.clip(unit, 0.0, 1.0)) * (self.high - self.low)
        value = 10.0 ** searched if self.knob.log else searched
        # 12 significant digits: the default survives the log round trip as written.
        return int(round(value)) if self.knob.integer else float(f"{value:.12g}")

    def unit(self, value: float) -> float:
        searched = math.log10(value) if self.knob.log else float(value)
        span = self.high - self.low
        return 0.0 if span == 0 else (searched - self.low) / span


@dataclass(frozen=True)
class SearchBox:
    """The unit cube the optimiser walks, mapped onto the knobs' boxes."""
    effect: str
    coordinates: tuple[Coordinate, ...]
    defaults: dict  # knob name -> the scene's value (a list for the colour)

    def start(self) -> np.ndarray:
        return np.array([c.unit(_channel(self.defaults[c.knob.name], c.channel))
                         for c in self.coordinates])

    def to_knobs(self, units) -> dict:
        """Knob name -> value (the colour as a list of three channels) at a unit point."""
        knobs = {name: list(v) if isinstance(v, (list, tuple)) else v
                 for name, v in self.defaults.items()}
        for coordinate, unit in zip(self.coordinates, units):
            if coordinate.channel is None:
                knobs[coordinate.knob.name] = coordinate.value(unit)
            else:
                knobs[coordinate.knob.name][coordinate.channel] = coordinate.value(unit)
        return knobs

    def bounds(self) -> dict:
        """Knob key -> [low, high] in the knob's own units (after widening)."""
        return {c.key: [c.value(0.0), c.value(1.0)] for c in self.coordinates}


def search_box(scene, effect: str, names=None) -> SearchBox:
    """The search box of ``effect``'s knobs (``names`` or its defaults) around ``scene``'s
    values."""
    knobs = choose_knobs(effect, names)
    defaults = {knob.name: _plain(getattr(scene.realtime, knob.name)) for knob in knobs}
    coordinates = []
    for knob in knobs:
        channels = range(3) if isinstance(defaults[knob.name], list) else [None]
        for channel in channels:
            value = _channel(defaults[knob.name], channel)
            low, high = min(knob.low, value), max(knob.high, value)
            if knob.log:
                low, high = math.log10(max(low, 1e-12)), math.log10(high)
            coordinates.append(Coordinate(knob, channel, float(low), float(high)))
    return SearchBox(effect, tuple(coordinates), defaults)


def overrides_of(knobs: dict) -> dict:
    """Dotted scene overrides (``realtime.<knob>``) for a knob dict."""
    return {f"realtime.{name}": value for name, value in knobs.items()}


def _plain(value):
    return [float(v) for v in value] if isinstance(value, tuple) else value


def _channel(value, channel):
    return value if channel is None else value[channel]
