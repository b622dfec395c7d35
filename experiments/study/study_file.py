"""Study files (TOML): which scenes, effects, variants and parameter sweeps to measure.

Keys (all checked; an unknown key, a wrong type or value raises ``StudyError`` naming the
file and the dotted key, which the command line prints as one line with exit status 2)::

    name = "smoke"                    # default: the file's stem
    description = "..."
    scenes = ["pool"]                 # shipped scene names or TOML paths (relative to this file)
    effects = ["caustics", "shadows"] # default: every effect
    size = [96, 96]                   # image width, height (pixels); default: each scene's own
    quality = "preview"               # reference quality: preview | standard | paper
    seeds = [0, 1, 2, 3]              # K >= 2 reference seeds (default [0, 1]): scores, floors
                                      # and their intervals over all K
    geometry = "auto"                 # real-time water geometry: auto | tessellation | grid
    metrics = ["ssim", "mae"]         # optional filter on each effect's metrics
    overrides = { "realtime.shadow_map_size" = 1024 }   # dotted scene keys, every scene
    presets = ["best"]                # every effect also at each preset's variants
                                      # (realtime.presets), rows with variant "preset:best"
    budget = true                     # the error budget per scene (experiments.study.budget);
                                      # default false
    tune = ["absorption", "shadows"]  # seed_tuned rows: knobs tuned per scene and effect
                                      # (experiments.study.tuning); effects with knobs only
    tune_on = "pool"                  # optional: fit on this scene, evaluate on every one
    tune_evaluations = 150            # real-time renders per tune (default 150)

    [population]                      # scenes p000, p001, ... drawn around a base scene,
    count = 64                        # every key: experiments.study.population; with a
    base = "pool"                     # population, `scenes` is optional
    [population.ranges]
    "sun.elevation_deg" = [15.0, 85.0]

    [variants]                        # real-time variants per effect; default ["seed"]
    fresnel = ["seed", "schlick"]
    caustics = "all"                  # every shipped variant of the effect: seed, then by name
                                      # (realtime.effect_variants()); or, instead of the table,
                                      # variants = "all" at the top: every effect's, likewise

    [[sweeps]]                        # one parameter at a time, every other at the scene's value
    parameter = "water.waves.0.amplitude"
    values = [0.0, 0.02, 0.05]
    effects = ["geometry"]            # optional: default every effect of the study
    scenes = ["pool"]                 # optional: default every scene of the study

    [animation]                       # frames t = start + i / fps, each scored, and the
    seconds = 2.0                     # flicker score: experiments.study.animation
    fps = 12.0

Example::

    >>> study = load_study("smoke")
    >>> study.effects[0]
    'geometry'
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from experiments.measure.effects import EFFECTS
from experiments.measure.metrics import METRICS
from experiments.study.animation import Animation, parse_animation
from experiments.study.knobs import TUNABLE_EFFECTS
from experiments.study.population import Population, parse_population
from experiments.study.study_checks import string_list, typed
from experiments.study.sweeps import Sweep, parse_sweep
from experiments.study.tuner import DEFAULT_EVALUATIONS
from realtime.presets import PRESETS
from realtime.variants import effect_variants
from scene.errors import SceneError, UserError
from scene.loading import load_scene, shipped_scenes, with_overrides
from scene.model import Scene
from scene.tomlfile import read_toml

STUDIES_DIR = Path(__file__).resolve().parent / "studies"
QUALITIES = ("preview", "standard", "paper")
GEOMETRIES = ("auto", "tessellation", "grid")
_KEYS = {"name", "description", "scenes", "effects", "size", "quality", "seeds", "geometry",
         "metrics", "overrides", "variants", "sweeps", "budget", "presets", "tune",
         "tune_on", "tune_evaluations", "population", "animation"}
ALL = "all"  # ``variants = "all"``: every shipped variant


class StudyError(UserError):
    """A study file that cannot be used: names the file and the offending key."""

    def __init__(self, source: str, key: str, message: str):
        self.source, self.key, self.message = source, key, message
        super().__init__(f"{source}: {key}: {message}")


@dataclass(frozen=True)
class Study:
    name: str
    description: str
    source: str
    scenes: dict[str, Scene]  # label -> scene with the study's overrides applied, the
    # scenes of `scenes` first, then the population's
    effects: tuple[str, ...]
    variants: dict[str, tuple[str, ...]]
    sweeps: tuple[Sweep, ...]
    size: tuple[int, int] | None
    quality: str
    seeds: tuple[int, ...]  # K >= 2 reference seeds: every score and floor over all of them
    geometry: str
    metrics: dict[str, tuple[str, ...]]  # effect -> metrics computed
    budget: bool = False  # compute the error budget (experiments.study.budget)
    presets: tuple[str, ...] = ()  # realtime.presets measured on every effect, besides seed
    tune: tuple[str, ...] = ()  # effects whose seed knobs are tuned (seed_tuned rows)
    tune_on: str = ""  # the scene the knobs are fitted on ("": each scene on itself)
    tune_evaluations: int = 150
    population: Population | None = None  # the drawn scenes' settings and values
    animation: Animation | None = None  # frames scored one by one and in time

    def scene_size(self, label: str) -> tuple[int, int]:
        return self.size or tuple(self.scenes[label].camera.resolution)


def shipped_studies() -> dict[str, Path]:
    return {p.stem: p for p in sorted(STUDIES_DIR.glob("*.toml"))}


def resolve_study_path(name_or_file: str) -> Path:
    shipped = shipped_studies()
    if str(name_or_file) in shipped:
        return shipped[str(name_or_file)]
    path = Path(name_or_file)
    if path.suffix == ".toml" or path.exists():
        return path
    raise StudyError(str(name_or_file), "study",
                     f"no such study; shipped studies are {', '.join(shipped)}")


def load_study(name_or_file, known_variants: dict[str, list[str]] | None = None) -> Study:
    """Load and fully check a study; ``known_variants`` (``realtime.effect_variants()``)
    also checks the variant names."""
    path = resolve_study_path(str(name_or_file))
    source = str(path)
    def fail(key, message):
        raise StudyError(source, key, message) from None

    data = read_toml(path, fail)  # not UTF-8, bad TOML, runaway nesting: one StudyError
    return study_from_dict(data, source, path.parent, path.stem, known_variants)


def study_from_dict(data: dict, source: str = "<study>", base_dir: Path | None = None,
                    default_name: str = "study", known_variants=None) -> Study:
    def fail(key, message):
        raise StudyError(source, key, message)

    for key in data:
        if key not in _KEYS:
            fail(key, f"unknown key (allowed: {', '.join(sorted(_KEYS))})")
    name = typed(data.get("name", default_name), str, "name", fail)
    description = typed(data.get("description", ""), str, "description", fail)
    overrides = typed(data.get("overrides", {}), dict, "overrides", fail)
    drawn = "population" in data  # then `scenes` is optional
    scene_names = string_list(data.get("scenes", [] if drawn else None), "scenes", fail,
                              allow_empty=drawn)
    scenes = {}
    for i, scene_name in enumerate(scene_names):
        scenes[Path(scene_name).stem] = _scene(scene_name, base_dir, overrides, source,
                                               f"scenes[{i}]", fail)
    population = None
    if drawn:
        population, drawn_scenes = parse_population(
            data["population"], set(scenes), lambda name, key: _scene(
                name, base_dir, overrides, source, key, fail), overrides, source, fail)
        scenes.update(drawn_scenes)
    effects = string_list(data.get("effects", list(EFFECTS)), "effects", fail, False)
    for i, effect in enumerate(effects):
        if effect not in EFFECTS:
            fail(f"effects[{i}]", f"unknown effect {effect!r} (known: {', '.join(EFFECTS)})")
    size = data.get("size")
    if size is not None:
        if (not isinstance(size, list) or len(size) != 2
                or not all(isinstance(v, int) and not isinstance(v, bool) and 16 <= v <= 16384
                           for v in size)):
            fail("size", "expected [width, height], integers from 16 to 16384")
        size = (size[0], size[1])
    quality = typed(data.get("quality", "standard"), str, "quality", fail)
    if quality not in QUALITIES:
        fail("quality", f"must be one of {', '.join(QUALITIES)}")
    geometry = typed(data.get("geometry", "auto"), str, "geometry", fail)
    if geometry not in GEOMETRIES:
        fail("geometry", f"must be one of {', '.join(GEOMETRIES)}")
    seeds = data.get("seeds", [0, 1])
    if (not isinstance(seeds, list) or len(seeds) < 2 or len(set(seeds)) != len(seeds)
            or not all(isinstance(s, int) and not isinstance(s, bool) and 0 <= s < 2**31
                       for s in seeds)):
        fail("seeds", "expected a list of two or more different non-negative integers")
    variants = _variants(data.get("variants", {}), effects, known_variants, fail)
    metrics = _metrics(data.get("metrics"), effects, fail)
    budget = typed(data.get("budget", False), bool, "budget", fail)
    presets = _presets(data.get("presets", []), fail)
    tune, tune_on, tune_evaluations = _tune_keys(data, effects, scenes, fail)
    sweeps = tuple(parse_sweep(s, i, scenes, effects, overrides, source, fail)
                   for i, s in enumerate(typed(data.get("sweeps", []), list, "sweeps", fail)))
    animation = None
    if "animation" in data:
        animation = parse_animation(data["animation"], scenes, effects, variants, presets,
                                    sweeps, seeds, source, fail)
    for i, sweep in enumerate(sweeps):
        if sweep.animate and animation is None:
            fail(f"sweeps[{i}].animate", "needs the study's [animation] (its frames)")
        if sweep.animate and not set(sweep.effects) & set(animation.effects):
            fail(f"sweeps[{i}].animate", "none of the sweep's effects is animated "
                                         f"(the animation scores {', '.join(animation.effects)})")
    return Study(name, description, source, scenes, tuple(effects), variants, sweeps, size,
                 quality, tuple(seeds), geometry, metrics, budget, presets, tune,
                 tune_on, tune_evaluations, population, animation)


def _presets(names, fail) -> tuple[str, ...]:
    names = string_list(names, "presets", fail)
    for i, name in enumerate(names):
        if name not in PRESETS or name == "seed":
            fail(f"presets[{i}]", f"unknown preset {name!r} (known: "
                                  f"{', '.join(p for p in PRESETS if p != 'seed')}; seed is "
                                  "always measured)")
    return tuple(names)


def _tune_keys(data: dict, effects, scenes, fail) -> tuple[tuple[str, ...], str, int]:
    """A study's ``tune``, ``tune_on`` and ``tune_evaluations``, checked (``fail(key,
    message)`` raises the study's error)."""
    names = string_list(data.get("tune", []), "tune", fail)
    for i, effect in enumerate(names):
        if effect not in effects:
            fail(f"tune[{i}]", f"{effect!r} is not among the study's effects")
        if effect not in TUNABLE_EFFECTS:
            fail(f"tune[{i}]", f"effect {effect!r} has no knobs to tune (effects with knobs: "
                               f"{', '.join(TUNABLE_EFFECTS)})")
    tune_on = typed(data.get("tune_on", ""), str, "tune_on", fail)
    if tune_on and tune_on not in scenes:
        fail("tune_on", f"{tune_on!r} is not among the study's scenes ({', '.join(scenes)})")
    if tune_on and not names:
        fail("tune_on", "needs `tune`, the effects to tune")
    evaluations = typed(data.get("tune_evaluations", DEFAULT_EVALUATIONS), int,
                         "tune_evaluations", fail)
    if not 1 <= evaluations <= 100_000:
        fail("tune_evaluations", "expected an integer from 1 to 100000")
    return tuple(names), tune_on, evaluations


def _scene(name, base_dir, overrides, source, key, fail) -> Scene:
    if name not in shipped_scenes() and base_dir is not None and not Path(name).is_absolute():
        name = str(base_dir / name)
    try:
        scene = load_scene(name)
        return with_overrides(scene, overrides, f"{source}: overrides") if overrides else scene
    except SceneError as error:
        fail(key, f"{name}: {error.key}: {error.message}")


def _variants(table, effects, known, fail) -> dict[str, tuple[str, ...]]:
    """Effect -> variant names; ``"all"`` (for the table or one effect) is every variant of
    ``known`` (default: the shipped ones, ``realtime.effect_variants()``)."""
    if known is None and (table == ALL or isinstance(table, dict) and ALL in table.values()):
        known = effect_variants()
    if table == ALL:
        table = {effect: ALL for effect in effects}
    if not isinstance(table, dict):
        fail("variants", f'expected a table, or "{ALL}"')
    result = {effect: ("seed",) for effect in effects}
    for effect, names in table.items():
        key = f"variants.{effect}"
        if effect not in effects:
            fail(key, "effect is not among the study's effects")
        if names == ALL:
            names = list(known.get(effect, ["seed"]))
        elif isinstance(names, str):
            fail(key, f'expected a list of variant names, or "{ALL}"')
        names = string_list(names, key, fail, allow_empty=False)
        if known is not None:
            for name in names:
                if name not in known.get(effect, ["seed"]):
                    fail(key, f"unknown variant {name!r} (known: "
                              f"{', '.join(known.get(effect, ['seed']))})")
        result[effect] = tuple(names)
    return result


def _metrics(names, effects, fail) -> dict[str, tuple[str, ...]]:
    if names is None:
        return {effect: EFFECTS[effect].metrics for effect in effects}
    names = string_list(names, "metrics", fail, allow_empty=False)
    for i, name in enumerate(names):
        if name not in METRICS:
            fail(f"metrics[{i}]", f"unknown metric {name!r} (known: {', '.join(METRICS)})")
    chosen = {}
    for effect in effects:
        chosen[effect] = tuple(n for n in EFFECTS[effect].metrics if n in names)
        if not chosen[effect]:
            fail("metrics", f"none applies to effect {effect} "
                            f"(it has {', '.join(EFFECTS[effect].metrics)})")
    return chosen
