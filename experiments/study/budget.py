"""The error budget of a scene: which effect costs the composite the most, and what fixing it buys.

Four kinds of rows, per scene of a study with ``budget = true``, at the scene's own values:

- ``upgrade``: the composite error (SSIM, FLIP, CIEDE2000 of the real-time final image, the mean
  over the reference seeds) of the configurations ``seed`` (every effect seed),
  ``<effect>=<variant>`` (that effect alone at its ``best`` variant, ``realtime.presets``;
  effects whose best is the seed are left out) and ``best`` (every effect at best), each with
  its warm frame time and the ratio to the seed's. These are ordinary cached real-time renders:
  a single-effect one has the same cache key as the study's render of that variant. A study with
  ``tune`` adds ``seed_tuned`` after ``seed``: every effect seed, with every tuned effect's
  knobs at their tuned values (``experiments.study.tuning``); its fall is what the settings
  alone buy.
- ``oracle``: the seed's composite recomputed by the composite twin (``oracle:none``, which
  equals the seed's final image where the twin is exact), and with one water-surface term
  (``oracle:fresnel``, ``oracle:reflection``, ``oracle:refraction``, ``oracle:absorption``) or
  all four (``oracle:all``) taken from the reference (``experiments.study.budget_oracle``).
- ``best_oracle``: the same on the ``best`` render, with best's composite and absorption
  variants (``best+oracle:none``, which equals ``best`` where the twin is exact,
  ``best+oracle:<term>``, ``best+oracle:all``): which term of best's composite costs it the
  most. Both oracle kinds come from renders the budget makes anyway: no render of their own.
- ``composed``: one row, ``reference:composed``, the reference's own terms, water mask and
  solids composed by best's twin (``experiments.study.budget_oracle``): what exact terms,
  composed once at each pixel's centre, leave of the composite error.

Every row has ``score`` with its 95% interval over the seeds (``ci_low``, ``ci_high``,
``seed_scores``), ``noise_floor`` over the pairs of seeds with its interval and
``noise_floor_exact`` (``experiments.measure.seed_scores``), ``resolved``
(``experiments.measure.flags``), and ``fall``: how much lower the error is than the baseline's
(SSIM: how much higher), in the metric's units; positive means better. Upgrades fall from
``seed``, oracle rows from ``oracle:none``, best's oracle rows from ``best+oracle:none``,
``reference:composed`` from ``best``.

Rows of a scene are written atomically to ``OUT/budget_rows/<key>.json`` when computed (a
re-run reuses them); ``OUT/budget.parquet`` and ``OUT/budget.csv`` hold the rows of the
current plan, rewritten atomically.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from experiments.measure import composite_twin, effects, metrics, oracle, seed_scores
from experiments.measure.effects import EFFECTS, load_buffers
from experiments.measure.flags import is_resolved
from experiments.measure.metrics import METRICS
from experiments.measure.oracle import BUFFERS, improvement
from experiments.measure.seed_scores import floors_over_seeds, scores_over_seeds
from experiments.measure.seed_statistics import format_values
from experiments.runs.cache import content_key, modules_version, render_dir, render_spec
from experiments.study import budget_oracle
from experiments.study.budget_oracle import (  # noqa: F401 (the budget's names, read by reports)
    ALL,
    BASES,
    BEST_ORACLE,
    BEST_ORACLES,
    COMPOSED,
    METRICS_SHOWN,
    NONE,
    ORACLE,
    ORACLES,
    REFERENCE_COMPOSED,
    TWINNED,
    composed_scores,
    kind_scores,
    twin_problem,
)
from experiments.study.knobs import overrides_of
from experiments.study.results import as_flags, as_text, package_versions, write_table
from experiments.study.tuning import TUNED_VARIANT
from realtime.presets import PRESETS
from scene.errors import UserError
from scene.files import read_json, write_json
from scene.loading import with_overrides

UPGRADE = "upgrade"
SEED, BEST = "seed", "best"
COLUMNS = ("study", "scene", "kind", "configuration", "variants", "metric", "score",
           "ci_low", "ci_high", "seed_scores", "noise_floor", "noise_floor_ci_low",
           "noise_floor_ci_high", "noise_floor_exact", "resolved", "higher_is_better", "fall",
           "realtime_ms",
           "ratio_to_seed", "realtime_hash", "reference_hash", "noise_hash", "versions")


class BudgetError(UserError):
    """A budget that cannot be planned (the ``best`` preset names an unknown variant, or one
    whose composite twin is missing)."""


@dataclass(frozen=True)
class BudgetJob:
    study: str
    scene: str
    configurations: tuple[tuple[str, str], ...]  # (configuration, real-time key), seed first
    references: tuple[str, ...]  # render keys of the reference seeds, in the study's order
    water_colour: tuple[float, float, float]
    ior: float  # the water's, for composite variants that scale by 1 / eta^2
    key: str

    @property
    def renders(self) -> tuple[str, ...]:
        return tuple(key for _, key in self.configurations) + self.references


def best_variants(known_variants: dict[str, list[str]]) -> dict[str, str]:
    """The ``best`` preset over the effects that take a variant, checked against them."""
    best = {effect: PRESETS[BEST].get(effect, SEED) for effect in sorted(known_variants)}
    for effect, name in best.items():
        if name not in known_variants[effect]:
            raise BudgetError(f"the best preset names {effect}={name}, which is not a variant "
                              f"(variants: {', '.join(known_variants[effect])})")
    problem = twin_problem(best)
    if problem:  # best's oracle rows recompute its composite
        raise BudgetError(f"the best preset's oracle rows need the composite twin: {problem}")
    return best


def upgrade_configurations(known_variants: dict[str, list[str]]) -> list[tuple[str, dict]]:
    """(configuration, every effect -> variant): seed, each effect alone at best, best."""
    seed = {effect: SEED for effect in sorted(known_variants)}
    best = best_variants(known_variants)
    order = [e for e in EFFECTS if e in seed] + [e for e in seed if e not in EFFECTS]
    configurations = [(SEED, seed)]
    for effect in order:
        if best[effect] != SEED:
            configurations.append((f"{effect}={best[effect]}", {**seed, effect: best[effect]}))
    configurations.append((BEST, best))
    return configurations


def budget_job(study, label: str, scene, size, refs: list[str], add,
               known_variants: dict[str, list[str]], tuned_knobs: dict | None = None
               ) -> BudgetJob:
    """The budget of one scene; ``add(spec, label)`` registers a render with the plan and
    returns its key (the plan's own, so that identical renders are shared); ``tuned_knobs``
    (``realtime`` knob -> value) adds the ``seed_tuned`` configuration."""
    keys = []
    for name, variants in upgrade_configurations(known_variants):
        spec = render_spec("realtime", scene, size,
                           {"variants": variants, "geometry": study.geometry})
        keys.append((name, add(spec, label if name == SEED else f"{label} {name}")))
        if name == SEED and tuned_knobs:
            tuned = with_overrides(scene, overrides_of(tuned_knobs), "tuned knobs")
            spec = render_spec("realtime", tuned, size,
                               {"variants": variants, "geometry": study.geometry})
            keys.append((TUNED_VARIANT, add(spec, f"{label} {TUNED_VARIANT}")))
    water_colour = tuple(float(c) for c in scene.realtime.water_colour)
    ior = float(scene.water.ior)
    key = content_key([study.name, label, "budget", keys, refs, water_colour, ior,
                       METRICS_SHOWN, code_version()])
    return BudgetJob(study.name, label, tuple(keys), tuple(refs), water_colour, ior, key)


def code_version() -> str:
    """Hash of the code that computes budget rows, so that a change recomputes them."""
    return modules_version(sys.modules[__name__], budget_oracle, oracle, composite_twin,
                           metrics, effects, seed_scores)


def warm_ms(meta: dict) -> float:
    """The median warm frame time of a real-time render (its total time before that existed)."""
    return float(meta.get("warm_ms", meta.get("total_ms", float("nan"))))


def budget_rows(job: BudgetJob, renders: dict[str, dict], cache_dir) -> list[dict]:
    """Every row of one scene's budget, from the cached render directories."""
    composite = EFFECTS["composite"]
    directory = {key: render_dir(cache_dir, renders[key]) for key in job.renders}
    references = [load_buffers(directory[key], BUFFERS) for key in job.references]
    floors = floors_over_seeds(composite, references, METRICS_SHOWN)
    seed_key = job.configurations[0][1]
    common = {"study": job.study, "scene": job.scene, "reference_hash": job.references[0],
              "noise_hash": job.references[1], "versions": package_versions()}

    def rows_of(kind, configuration, variants, scores, baseline, ms, seed_ms, key):
        return [{**common, "kind": kind, "configuration": configuration,
                 "variants": json.dumps(variants, sort_keys=True), "metric": metric,
                 "score": scores[metric].score, "ci_low": scores[metric].low,
                 "ci_high": scores[metric].high,
                 "seed_scores": format_values(scores[metric].per_seed),
                 "noise_floor": floors[metric].value,
                 "noise_floor_ci_low": floors[metric].low,
                 "noise_floor_ci_high": floors[metric].high,
                 "noise_floor_exact": floors[metric].exact,
                 "resolved": bool(is_resolved(
                     metric, scores[metric].score, scores[metric].low, scores[metric].high,
                     floors[metric].value, floors[metric].low, floors[metric].high)),
                 "higher_is_better": METRICS[metric].higher_is_better,
                 "fall": improvement(baseline[metric].score, scores[metric].score,
                                     METRICS[metric].higher_is_better),
                 "realtime_ms": ms, "ratio_to_seed": ms / seed_ms if seed_ms else float("nan"),
                 "realtime_hash": key} for metric in METRICS_SHOWN]

    rows, upgrade_scores = [], {}
    seed_ms = warm_ms(read_json(directory[seed_key] / "meta.json"))
    for name, key in job.configurations:
        meta = read_json(directory[key] / "meta.json")
        final = load_buffers(directory[key], ("final",))
        upgrade_scores[name] = scores_over_seeds(composite, final, references, METRICS_SHOWN)
        variants = {e: v for e, v in renders[key]["options"]["variants"].items() if v != SEED}
        rows += rows_of(UPGRADE, name, variants, upgrade_scores[name], upgrade_scores[SEED],
                        warm_ms(meta), seed_ms, key)
    for kind, base in BASES.items():  # the oracle rows of the seed and of best
        key = dict(job.configurations)[base]
        variants = renders[key]["options"]["variants"]
        scores = kind_scores(kind, load_buffers(directory[key], BUFFERS), references,
                             job.water_colour, ior=job.ior, variants=variants)
        shown = {e: v for e, v in variants.items() if v != SEED}
        for configuration, score in scores.items():
            rows += rows_of(kind, configuration, shown, score,
                            scores[budget_oracle.baseline(kind)], float("nan"), seed_ms, key)
    best_variants_used = renders[dict(job.configurations)[BEST]]["options"]["variants"]
    composed = composed_scores(references, job.water_colour, ior=job.ior,
                               variants=best_variants_used)
    twins = {e: v for e, v in best_variants_used.items() if e in TWINNED and v != SEED}
    rows += rows_of(COMPOSED, REFERENCE_COMPOSED, twins, composed, upgrade_scores[BEST],
                    float("nan"), seed_ms, "")
    return rows


def rows_path(out_dir, key: str) -> Path:
    return Path(out_dir) / "budget_rows" / f"{key}.json"


def has_rows(out_dir, key: str) -> bool:
    return rows_path(out_dir, key).is_file()


def save_rows(out_dir, key: str, rows: list[dict]) -> None:
    write_json(rows_path(out_dir, key), rows)


def collect(jobs, out_dir) -> pd.DataFrame | None:
    """Rewrite ``budget.parquet`` / ``budget.csv`` from the finished jobs' rows (nothing when
    the plan has no budget)."""
    if not jobs:
        return None
    rows = []
    for job in jobs:
        if has_rows(out_dir, job.key):
            rows.extend(read_json(rows_path(out_dir, job.key)))
    table = pd.DataFrame(rows, columns=list(COLUMNS))
    for column in ("score", "ci_low", "ci_high", "noise_floor", "noise_floor_ci_low",
                   "noise_floor_ci_high", "fall", "realtime_ms", "ratio_to_seed"):
        table[column] = table[column].astype("float64")
    for column in ("resolved", "higher_is_better", "noise_floor_exact"):
        table[column] = as_flags(table[column])
    table["seed_scores"] = as_text(table["seed_scores"])
    write_table(out_dir, "budget", table)
    return table


def read_budget(out_dir) -> pd.DataFrame | None:
    path = Path(out_dir) / "budget.parquet"
    return pd.read_parquet(path) if path.is_file() else None
