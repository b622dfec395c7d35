"""A study's population: ``count`` scenes drawn at random around a base scene.

Keys of the ``[population]`` table (every one checked; a wrong one is a one-line
``StudyError`` naming it, e.g. ``population.ranges."sun.elevation_deg"``)::

    [population]
    count = 64             # scenes, labelled p000, p001, ... (at least 3 digits); required
    seed = 0               # the same scenes every time (default 0)
    base = "pool"          # a shipped scene or a TOML file (relative to the study file);
                           # required: every key not drawn keeps its value
    design = "sobol"       # "sobol" (default) or "lhs"
    [population.ranges]    # dotted scene keys, derived ones included (scene.derived_keys)
    "sun.elevation_deg" = [15.0, 85.0]          # [low, high], low < high: uniform on it
    "realtime.shadow_pcf" = [0, 4]              # both integers: an integer, ends included
    "pool.floor_material" = ["tiles", "deck"]   # any other list: one of its items

A list of two numbers is always a range; a list of choices holds numbers or strings and is
not two numbers. Each drawn scene is the base scene with the study's ``overrides`` and then its
drawn values applied (``scene.loading.with_overrides``, in the order of the ranges), checked
like a scene file; it is named by its label (``p`` and its index, zero-padded to 3 digits, or
to those of ``count - 1`` beyond 1000 scenes, which renames them all). A key may not be both
drawn and in ``overrides``.
Before drawing, every key is tried on the base scene: a number range must take its low end,
its high end or its middle there, and every choice must be taken, else the key is refused.

Designs (``scipy.stats.qmc``), unit points mapped to the ranges:

- ``sobol``: scrambled Sobol' points seeded by ``seed``. They are prefix-stable: the first
  ``n`` scenes of a larger ``count`` are the ``n`` scenes of ``count = n``, so raising
  ``count`` keeps every scene drawn before (and its cached renders) and only adds scenes.
  The engine draws the next power of two, where its balance properties hold, and keeps the
  first ``count``.
- ``lhs``: a Latin hypercube. It is not prefix-stable: another ``count`` draws other scenes
  from the first one on, so none of the cache is reused.

A point whose scene is refused (troughs through the floor, an eye under water, ...) is
redrawn from ``np.random.default_rng([seed, index, attempt])``, attempt 1, 2, ..., which
depends on neither ``count`` nor the other points, up to ``REDRAW_ATTEMPTS`` times; the number
of redraws is kept per scene. A point that stays invalid fails the study with one line.

Example::

    population, scenes = parse_population(table, set(), load_base, {}, "s.toml", fail)
    population.draws["p003"].values["sun.elevation_deg"]      # a float from 15 to 85
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from experiments.study.study_checks import typed
from scene.errors import SceneError
from scene.loading import with_overrides
from scene.model import Scene

POPULATION_KEYS = {"count", "seed", "base", "design", "ranges"}
DESIGNS = ("sobol", "lhs")
MAX_COUNT = 100_000
REDRAW_ATTEMPTS = 100  # redraws of one point before the study is refused
LABEL_PREFIX = "p"


@dataclass(frozen=True)
class ParameterRange:
    """One drawn key: numbers from ``low`` to ``high`` (integers when both are), or one of
    ``choices``."""

    key: str
    low: float | int | None = None
    high: float | int | None = None
    choices: tuple = ()

    def at(self, unit: float):
        """The value at ``unit`` in [0, 1)."""
        if self.choices:
            return self.choices[min(int(unit * len(self.choices)), len(self.choices) - 1)]
        if isinstance(self.low, int) and isinstance(self.high, int):
            span = self.high - self.low
            return self.low + min(int(unit * (span + 1)), span)
        return float(self.low + unit * (self.high - self.low))

    def trial_values(self) -> tuple:
        if self.choices:
            return self.choices
        return self.low, self.high, self.at(0.5)


@dataclass(frozen=True)
class Draw:
    index: int  # the point's index in the design
    values: dict[str, object]  # dotted key -> drawn value, in the order of the ranges
    redraws: int  # how many times the point was drawn again before its scene was valid


@dataclass(frozen=True)
class Population:
    count: int
    seed: int
    base: str  # as the study names it
    design: str
    ranges: tuple[ParameterRange, ...]
    draws: dict[str, Draw]  # label -> draw, in index order

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(r.key for r in self.ranges)

    @property
    def redraws(self) -> int:
        return sum(draw.redraws for draw in self.draws.values())


def label_of(index: int, count: int) -> str:
    return f"{LABEL_PREFIX}{index:0{max(3, len(str(count - 1)))}d}"


def population_line(population: Population) -> str:
    """One line for the command line: the population's size and redraws."""
    redraws = population.redraws
    return (f"population: {population.count} scenes drawn around {population.base} "
            f"({population.design}, seed {population.seed}, {len(population.ranges)} "
            f"parameters); {redraws} redraw{'s' if redraws != 1 else ''} of invalid points")


def parse_population(table, scene_labels, load_base, overrides: dict, source: str,
                     fail) -> tuple[Population, dict[str, Scene]]:
    """The population of a ``[population]`` table and its scenes (label -> scene).

    ``load_base(name, key)`` loads the base scene with the study's overrides (failing on
    ``key``); ``scene_labels`` are the study's other scenes, which no label may repeat;
    ``fail(key, message)`` raises the study's error."""
    typed(table, dict, "population", fail)
    for key in table:
        if key not in POPULATION_KEYS:
            fail(f"population.{key}",
                 f"unknown key (allowed: {', '.join(sorted(POPULATION_KEYS))})")
    count = typed(_required(table, "count", fail), int, "population.count", fail)
    if not 1 <= count <= MAX_COUNT:
        fail("population.count", f"expected an integer from 1 to {MAX_COUNT}")
    seed = typed(table.get("seed", 0), int, "population.seed", fail)
    if seed < 0:
        fail("population.seed", "expected a non-negative integer")
    base_name = typed(_required(table, "base", fail), str, "population.base", fail)
    design = typed(table.get("design", DESIGNS[0]), str, "population.design", fail)
    if design not in DESIGNS:
        fail("population.design", f"must be one of {', '.join(DESIGNS)}")
    ranges = _ranges(_required(table, "ranges", fail), overrides, fail)
    base = load_base(base_name, "population.base")
    for parameter in ranges:
        _check_on_base(parameter, base, source, fail)
    draws, scenes = {}, {}
    for index, point in enumerate(unit_points(design, len(ranges), count, seed)):
        label = label_of(index, count)
        if label in scene_labels:
            fail("population", f"the label {label} is also a scene of `scenes`; rename "
                               "that scene's file")
        draws[label], scenes[label] = _valid_draw(base, ranges, point, index, seed, label,
                                                  source, fail)
    return Population(count, seed, base_name, design, ranges, draws), scenes


def unit_points(design: str, dimensions: int, count: int, seed: int) -> np.ndarray:
    """``count`` points of the design in the unit cube, shape (count, dimensions)."""
    from scipy.stats import qmc  # heavy (all of scipy.stats): only when a population is drawn

    if design == "sobol":
        engine = qmc.Sobol(dimensions, scramble=True, rng=seed)
        return engine.random_base2(max(0, math.ceil(math.log2(count))))[:count]
    return qmc.LatinHypercube(dimensions, rng=seed).random(count)


def redraw_point(seed: int, index: int, attempt: int, dimensions: int) -> np.ndarray:
    """The ``attempt``-th replacement of point ``index``: uniform, and the same whatever the
    population's size."""
    return np.random.default_rng([seed, index, attempt]).random(dimensions)


def _required(table: dict, key: str, fail):
    if key not in table:
        fail(f"population.{key}", "missing")
    return table[key]


def _ranges(table, overrides: dict, fail) -> tuple[ParameterRange, ...]:
    typed(table, dict, "population.ranges", fail)
    if not table:
        fail("population.ranges", "must name at least one scene key")
    ranges = []
    for key, value in table.items():
        where = f'population.ranges."{key}"'
        if key in overrides:
            fail(where, "is also set by the study's overrides; drop one of the two")
        ranges.append(_range(key, value, where, fail))
    return tuple(ranges)


def _finite(value) -> bool:
    try:
        return math.isfinite(value)
    except OverflowError:  # an integer beyond any float
        return False


def _range(key: str, value, where: str, fail) -> ParameterRange:
    def number(v):
        return isinstance(v, int | float) and not isinstance(v, bool)

    if not isinstance(value, list) or not value:
        fail(where, "expected [low, high] or a non-empty list of choices")
    if len(value) == 2 and all(number(v) for v in value):
        low, high = value
        if not all(_finite(v) for v in value) or not _finite(float(high) - float(low)):
            fail(where, "low, high and their difference must be finite numbers")
        if not low < high:
            fail(where, f"low ({low!r}) must be below high ({high!r})")
        return ParameterRange(key, low, high)
    for i, choice in enumerate(value):
        if not (isinstance(choice, str) or number(choice) and _finite(choice)):
            fail(f"{where}[{i}]", "a choice must be a finite number or a string")
    return ParameterRange(key, choices=tuple(value))


def _check_on_base(parameter: ParameterRange, base: Scene, source: str, fail) -> None:
    """Refuse a key the base scene has not, or values it cannot take (see the module)."""
    errors = []
    for value in parameter.trial_values():
        try:
            with_overrides(base, {parameter.key: value}, source)
        except SceneError as error:
            errors.append((value, error))
            continue
        if not parameter.choices:
            return
    if errors:  # a choice refused, or every trial value of a number range
        value, error = errors[0]
        fail(f'population.ranges."{parameter.key}"',
             f"{value!r} on the base scene {base.name}: {error.key}: {error.message}")


def _valid_draw(base, ranges, point, index, seed, label, source, fail):
    """(draw, scene) of point ``index``, redrawn while its scene is refused."""
    for attempt in range(REDRAW_ATTEMPTS + 1):
        unit = point if attempt == 0 else redraw_point(seed, index, attempt, len(ranges))
        values = {r.key: r.at(float(u)) for r, u in zip(ranges, unit)}
        try:
            scene = with_overrides(base, values, f"{source}: population {label}")
        except SceneError as error:
            last = error
            continue
        shown = ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v!r}"
                          for k, v in values.items())
        scene = dataclasses.replace(scene, name=label,
                                    description=f"{label}, drawn around {base.name}: {shown}")
        return Draw(index, values, attempt), scene
    fail("population.ranges", f"scene {label} (point {index}) is invalid after "
                              f"{REDRAW_ATTEMPTS} redraws; the last: {last.key}: "
                              f"{last.message}")
