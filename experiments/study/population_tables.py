"""The tables of a population study: its scenes' scores, their statistics, the largest error
source, and what drives each error.

When ``OUT/population/design.csv`` exists (``label, index, redraws``, then one column per drawn
dotted key), ``write_population_tables(OUT)`` reads ``OUT/results.parquet``,
``OUT/budget.parquet`` (when there is one) and the design, and writes four tables, each as
``.parquet`` and ``.csv``, atomically:

- ``population``: the results rows of the design's scenes at their own values (``parameter``
  empty), every results column, then one column per drawn key with that scene's value.
- ``population_summary``: per effect x variant x metric (``SUMMARY_COLUMNS``), over the scenes
  with a score: ``n``, the mean and the median, each with its bootstrap 95% interval; then,
  against ``seed`` on the same scene (``n_paired`` scenes have both scores): the median of the
  differences variant - seed in the metric's units with its interval, the fractions of those
  scenes where the variant is better, worse or neither beyond the scene's noise floor, and the
  Wilcoxon signed-rank p-value (``experiments.measure.intervals``). Seed rows have NaN there
  (and ``n_paired`` 0).
- ``largest_source``: per budget kind (``upgrade``, ``oracle``) and metric, per single-effect
  configuration (an upgrade ``<effect>=<variant>``, an oracle ``oracle:<term>``), the number
  (``count``) and ``fraction`` of the ``n`` scenes in which it has the largest ``fall`` of its
  kind; a tie credits every configuration tied, and a scene where no configuration has a
  positive fall counts under ``effect`` ``NO_SOURCE``. Empty when there is no budget.
- ``sensitivity``: ``experiments.study.sensitivity``.

A scene whose render failed has no row and is simply not counted: every ``n`` is what is there.

Example::

    >>> paths = write_population_tables("results/population")
    >>> pd.read_parquet("results/population/population_summary.parquet")
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from experiments.measure.intervals import (
    better_worse_neither,
    bootstrap_ci,
    paired_difference_ci,
    paired_differences,
    wilcoxon_p,
)
from experiments.measure.metrics import METRICS
from experiments.study.budget import ALL, BEST, NONE, ORACLE, SEED, UPGRADE, read_budget
from experiments.study.population_files import DESIGN_COLUMNS, DESIGN_FILE, TABLES, population_dir
from experiments.study.results import read_results, write_table
from experiments.study.sensitivity import sensitivity_table
from experiments.study.tuning import TUNED_VARIANT
from scene.errors import UserError

SUMMARY_COLUMNS = ("effect", "variant", "metric", "higher_is_better", "n", "mean",
                   "mean_ci_low", "mean_ci_high", "median", "ci_low", "ci_high",
                   "diff_median", "diff_ci_low", "diff_ci_high", "better", "worse", "neither",
                   "p_value", "n_paired")
LARGEST_SOURCE_COLUMNS = ("kind", "metric", "effect", "configuration", "count", "fraction",
                          "n")
NOT_SINGLE_EFFECTS = (SEED, BEST, TUNED_VARIANT, f"oracle:{NONE}", f"oracle:{ALL}")
NO_SOURCE = "none"  # the effect column of scenes where no configuration lowers the error


class PopulationDesignError(UserError):
    """A ``population/design.csv`` that cannot be read as a design."""


def design_path(out_dir) -> Path:
    return population_dir(out_dir) / DESIGN_FILE


def read_design(out_dir) -> tuple[pd.DataFrame, list[str]] | None:
    """(the design, its drawn keys in order), or None when the study has no population."""
    path = design_path(out_dir)
    if not path.is_file():
        return None
    try:
        design = pd.read_csv(path, dtype={"label": str})
    except (OSError, ValueError) as error:  # unreadable, empty or not CSV
        raise PopulationDesignError(f"{path}: not a readable design ({str(error)[:120]})") \
            from None
    missing = [column for column in DESIGN_COLUMNS if column not in design]
    if missing:
        raise PopulationDesignError(f"{path}: column {missing[0]}: missing (not a population "
                                    "design)")
    keys = [column for column in design.columns if column not in DESIGN_COLUMNS]
    return design, keys


def population_table(results: pd.DataFrame, design: pd.DataFrame, keys) -> pd.DataFrame:
    """The results rows of the design's scenes at their own values, with the drawn values."""
    clash = [key for key in keys if key in results.columns]
    if clash:
        raise PopulationDesignError(f"{clash[0]}: a drawn key that is also a results column")
    own = results[(results.parameter == "") & results.scene.isin(design.label)]
    drawn = design[["label", *keys]].rename(columns={"label": "scene"})
    return own.merge(drawn, on="scene", how="left").reset_index(drop=True)


def summary_row(rows: pd.DataFrame, seed_rows: pd.DataFrame | None) -> dict:
    """The statistics of one effect x variant x metric (``seed_rows``: the seed's, or None for
    the seed itself)."""
    first = rows.iloc[0]
    info = METRICS.get(first.metric)
    higher = info.higher_is_better if info else bool(first.higher_is_better)
    rows = rows.drop_duplicates("scene")
    scores = rows.score.to_numpy(np.float64)
    scored = scores[~np.isnan(scores)]
    row = {"effect": first.effect, "variant": first.variant, "metric": first.metric,
           "higher_is_better": higher, "n": int(scored.size),
           "mean": float(np.mean(scored)) if scored.size else np.nan,
           "median": float(np.median(scored)) if scored.size else np.nan}
    row["mean_ci_low"], row["mean_ci_high"] = bootstrap_ci(scored, np.mean)
    row["ci_low"], row["ci_high"] = bootstrap_ci(scored, np.median)
    paired = {name: np.nan for name in ("diff_median", "diff_ci_low", "diff_ci_high",
                                        "better", "worse", "neither", "p_value")}
    paired["n_paired"] = 0
    if seed_rows is not None:
        both = rows.merge(seed_rows.drop_duplicates("scene"), on="scene",
                          suffixes=("", "_seed"))
        both = both[~(np.isnan(both.score) | np.isnan(both.score_seed))]
        paired["n_paired"] = len(both)
        if len(both):
            differences = paired_differences(both.score, both.score_seed)
            (paired["diff_median"], paired["diff_ci_low"],
             paired["diff_ci_high"]) = paired_difference_ci(both.score, both.score_seed)
            per_seed = ((both.seed_scores, both.seed_scores_seed) if "seed_scores" in both
                        else (None, None))
            outcome = better_worse_neither(first.metric, both.score, both.score_seed,
                                           both.noise_floor, both.noise_floor_seed, *per_seed)
            for name, flags in zip(("better", "worse", "neither"), outcome):
                paired[name] = float(np.mean(flags))
            paired["p_value"] = wilcoxon_p(differences)
    return {column: {**row, **paired}[column] for column in SUMMARY_COLUMNS}


def summary_table(population: pd.DataFrame) -> pd.DataFrame:
    """One ``SUMMARY_COLUMNS`` row per effect x variant x metric, in the table's order."""
    rows = []
    columns = ["scene", "score", "noise_floor"] + (["seed_scores"] if "seed_scores" in population
                                                    else [])
    seeds = {key: group[columns] for key, group in population[population.variant == SEED]
             .groupby(["effect", "metric"], sort=False)}
    no_seed = population.iloc[0:0][columns]
    for (effect, variant, metric), group in population.groupby(
            ["effect", "variant", "metric"], sort=False):
        seed_rows = None if variant == SEED else seeds.get((effect, metric), no_seed)
        rows.append(summary_row(group, seed_rows))
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))


def effect_of(configuration: str) -> str:
    """The effect an upgrade (``effect=variant``) or oracle (``oracle:term``) configuration
    changes."""
    if configuration.startswith("oracle:"):
        return configuration.split(":", 1)[1]
    return configuration.split("=", 1)[0]


def largest_source_table(budget: pd.DataFrame | None, labels) -> pd.DataFrame:
    """``LARGEST_SOURCE_COLUMNS`` rows from the budget rows of the scenes ``labels``."""
    if budget is None or budget.empty:
        return pd.DataFrame(columns=list(LARGEST_SOURCE_COLUMNS))
    singles = budget[budget.scene.isin(set(labels)) & budget.kind.isin([UPGRADE, ORACLE])
                     & ~budget.configuration.isin(NOT_SINGLE_EFFECTS)]
    singles = singles[np.isfinite(singles.fall.astype("float64"))]
    rows = []
    for (kind, metric), group in singles.groupby(["kind", "metric"], sort=False):
        configurations = list(dict.fromkeys(group.configuration))
        counts = dict.fromkeys(configurations + [NO_SOURCE], 0)
        for _scene, scene_rows in group.groupby("scene", sort=False):
            top = scene_rows.fall.max()
            winners = scene_rows[scene_rows.fall == top].configuration if top > 0 else ()
            for configuration in set(winners) or {NO_SOURCE}:
                counts[configuration] += 1
        n = group.scene.nunique()
        for configuration, count in counts.items():
            source = configuration != NO_SOURCE
            rows.append({"kind": kind, "metric": metric,
                         "effect": effect_of(configuration) if source else NO_SOURCE,
                         "configuration": configuration if source else "", "count": count,
                         "fraction": count / n, "n": n})
    return pd.DataFrame(rows, columns=list(LARGEST_SOURCE_COLUMNS))


def write_population_tables(out_dir) -> list[Path]:
    """Write the four tables when ``out_dir`` holds a population design; the paths written
    (none without a design)."""
    out_dir = Path(out_dir)
    found = read_design(out_dir)
    if found is None:
        return []
    design, keys = found
    population = population_table(read_results(out_dir), design, keys)
    tables = {"population": population,
              "population_summary": summary_table(population),
              "largest_source": largest_source_table(read_budget(out_dir), design.label),
              "sensitivity": sensitivity_table(population, design, keys)}
    return [path for name in TABLES for path in write_table(out_dir, name, tables[name])]
