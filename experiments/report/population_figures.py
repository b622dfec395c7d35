"""Figures of a population of random scenes, beside its tables (``population_table``).

Drawn from the population tables only (``experiments.study.population_tables``), each effect on
its primary metric (``population_table.primary_metrics``), into ``OUT/figures/`` as PDF and PNG:

- ``population_ecdf_<effect>``: the distribution over the scenes of the score of the seed and of
  each variant (empirical CDFs), and dashed, that of the noise floors (the same metric between
  two reference seeds: the score that noise alone gives);
- ``population_diff_<effect>``: per variant, the paired differences variant - seed on each scene
  (points), the zero line, and the median difference with its 95% CI from the summary;
- ``population_params_<effect>``: the score against each drawn parameter, for the seed and the
  variant of best median, each with its binned median (``binned_median``: equal-width bins,
  which a space-filling design fills about evenly; one per category for a choice) and the
  median noise floor dashed;
- ``population_sensitivity``: heatmaps of |Spearman| and Borgonovo's delta per effect (rows,
  the seed's) and drawn parameter (columns).

A figure that has nothing to show (fewer than ``MIN_SCENES`` scenes, no variant, no seed to
pair with) is not drawn; one line under ``population.md`` says which and why.

Example::

    >>> paths = population_figures("results/population", "results/population/figures")
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from experiments.measure.metrics import METRICS
from experiments.report.figure_files import print_style, save_figure
from experiments.report.population_table import (
    PopulationTables,
    population_table_files,
    primary_metrics,
    read_population_tables,
    variant_label,
    variant_order,
)
from experiments.report.tables import metric_label
from experiments.study.results import COLUMNS

MIN_SCENES = 2  # a distribution, a difference or a trend needs at least two scenes
MAX_BINS = 10
NOISE_STYLE = {"color": "black", "linestyle": "--", "linewidth": 0.9}


def population_figures(out_dir, figures_dir) -> list[Path]:
    """Every population figure and table of ``out_dir``; [] when it has no population."""
    tables = read_population_tables(out_dir)
    if tables is None:
        return []
    print_style()
    import matplotlib.pyplot as plt  # heavy: only when figures are drawn

    figures_dir = Path(figures_dir)
    figures_dir.mkdir(parents=True, exist_ok=True)
    written, notes = [], []
    try:
        for stem, drawn in _figures(tables):
            if isinstance(drawn, str):
                notes.append(f"{stem}: not drawn, {drawn}.")
            else:
                written += save_figure(drawn, figures_dir / stem)
    finally:  # a figure that a failure left open would stay in memory
        plt.close("all")
    return population_table_files(tables, figures_dir, notes) + written


def _figures(tables: PopulationTables):
    """(file stem, figure or the reason there is none), one at a time so that each figure is
    saved and closed before the next is drawn."""
    population, summary = tables.population, tables.summary
    for effect, metric in primary_metrics(summary).items():
        for kind, draw in (("ecdf", ecdf_figure), ("diff", difference_figure),
                           ("params", parameter_figure)):
            stem = f"population_{kind}_{effect}"
            if population is None:
                yield stem, "no population table"
            else:
                yield stem, draw(population, summary, effect, metric)
    yield "population_sensitivity", sensitivity_figure(tables.sensitivity, population)


def drawn_keys(population: pd.DataFrame) -> list[str]:
    """The drawn parameters: the population's columns beyond the results', in their order."""
    return [c for c in population.columns if c not in COLUMNS]


def score_grid(population: pd.DataFrame, effect: str, metric: str,
               column: str = "score") -> pd.DataFrame:
    """Scenes (rows) x variants (columns) of ``column`` at the scenes' own values."""
    rows = population[(population.effect == effect) & (population.metric == metric)]
    if "parameter" in rows:
        rows = rows[rows.parameter.fillna("") == ""]
    if rows.empty:
        return pd.DataFrame()
    grid = rows.pivot_table(index="scene", columns="variant", values=column, aggfunc="first")
    grid.columns.name = None
    return grid


def noise_floors(population: pd.DataFrame, effect: str, metric: str) -> pd.Series:
    """Per scene, the noise floor of ``metric`` (every variant shares the scene's reference
    renders, hence its floor; the first found is taken)."""
    grid = score_grid(population, effect, metric, "noise_floor")
    return grid.bfill(axis=1).iloc[:, 0].dropna() if not grid.empty else pd.Series(dtype=float)


def _ordered(grid: pd.DataFrame, summary: pd.DataFrame, effect: str) -> list[str]:
    order = variant_order(summary[summary.effect == effect])
    return [v for v in order if v in grid] + [v for v in grid if v not in order]


def _too_few(grid: pd.DataFrame) -> str:
    count = len(grid.dropna(how="all"))
    if count < MIN_SCENES:
        return f"{count} scene{'s' if count != 1 else ''} measured (at least {MIN_SCENES} needed)"
    return ""


def ecdf_figure(population, summary, effect: str, metric: str):
    """Empirical CDFs of the scores of each variant, and of the noise floors, dashed."""
    import matplotlib.pyplot as plt

    grid = score_grid(population, effect, metric)
    if reason := _too_few(grid):
        return reason
    figure, ax = plt.subplots(figsize=(3.4, 2.6))
    for variant in _ordered(grid, summary, effect):
        _ecdf(ax, grid[variant].dropna(), label=variant_label(variant))
    floors = noise_floors(population, effect, metric)
    if not floors.empty:
        _ecdf(ax, floors, label="noise floor", **NOISE_STYLE)
    ax.set_xlabel(metric_label(metric))
    ax.set_ylabel("fraction of scenes")
    ax.set_title(f"{effect}: {metric_label(metric)} over {len(grid)} scenes")
    ax.legend(fontsize=6, loc="best")
    figure.tight_layout()
    return figure


def _ecdf(ax, values: pd.Series, **style) -> None:
    x = np.sort(values.to_numpy(float))
    ax.step(np.r_[x[0], x], np.r_[0.0, np.arange(1, len(x) + 1) / len(x)], where="post",
            **style)


def difference_figure(population, summary, effect: str, metric: str):
    """Per variant, the paired differences variant - seed (one point per scene, jittered
    up and down), the zero line and the summary's median difference with its 95% CI."""
    import matplotlib.pyplot as plt

    grid = score_grid(population, effect, metric)
    if reason := _too_few(grid):
        return reason
    if "seed" not in grid:
        return "no seed scores to pair the variants with"
    variants = [v for v in _ordered(grid, summary, effect) if v != "seed"]
    differences = {v: (grid[v] - grid.seed).dropna() for v in variants}
    differences = {v: d for v, d in differences.items() if not d.empty}
    if not differences:
        return "no variant measured on the same scenes as the seed"
    rows = summary[(summary.effect == effect) & (summary.metric == metric)].set_index("variant")
    figure, ax = plt.subplots(figsize=(3.6, 0.9 + 0.45 * len(differences)))
    jitter = np.random.default_rng(0)  # the same figure every time
    for y, (variant, values) in enumerate(differences.items()):
        ax.scatter(values, y + jitter.uniform(-0.15, 0.15, len(values)), s=8, alpha=0.6,
                   color="tab:blue", linewidths=0)
        if variant in rows.index and pd.notna(rows.diff_median[variant]):
            row = rows.loc[variant]
            ax.errorbar(row.diff_median, y, xerr=[[row.diff_median - row.diff_ci_low],
                                                  [row.diff_ci_high - row.diff_median]],
                        fmt="D", color="black", markersize=4, capsize=3,
                        label="median, 95% CI" if y == 0 else None)
    ax.axvline(0.0, color="gray", linewidth=0.8)
    ax.set_yticks(range(len(differences)), [variant_label(v) for v in differences])
    ax.set_ylim(-0.6, len(differences) - 0.4)
    ax.invert_yaxis()
    better = "higher" if METRICS[metric].higher_is_better else "lower"
    ax.set_xlabel(f"variant - seed, {metric_label(metric)} ({better} is better)")
    ax.set_title(f"{effect}: paired differences over the scenes")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=6, loc="best")
    figure.tight_layout()
    return figure


def best_variant(summary: pd.DataFrame, effect: str, metric: str) -> str | None:
    """The non-seed variant of the best median score, None where the effect has none."""
    rows = summary[(summary.effect == effect) & (summary.metric == metric)
                   & (summary.variant != "seed")].dropna(subset=["median"])
    if rows.empty:
        return None
    up = METRICS[metric].higher_is_better
    return rows.loc[rows["median"].idxmax() if up else rows["median"].idxmin()].variant


def binned_median(x: np.ndarray, y: np.ndarray, bins: int) -> tuple[np.ndarray, np.ndarray]:
    """(bin centres, median of ``y`` in each bin) over ``bins`` equal-width bins of ``x``;
    empty bins are left out."""
    edges = np.linspace(x.min(), x.max(), bins + 1)
    index = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, bins - 1)
    centres = 0.5 * (edges[:-1] + edges[1:])
    kept = [i for i in range(bins) if (index == i).any()]
    return centres[kept], np.array([np.median(y[index == i]) for i in kept])


def _positions(values: pd.Series) -> tuple[np.ndarray, list[str] | None]:
    """x positions of drawn values: the numbers, or category indices and their labels."""
    numbers = pd.to_numeric(values, errors="coerce")
    if numbers.notna().all():
        return numbers.to_numpy(float), None
    labels = sorted(dict.fromkeys(values.astype(str)))
    return np.array([labels.index(v) for v in values.astype(str)], float), labels


def parameter_figure(population, summary, effect: str, metric: str, link=None):
    """The score against each drawn parameter: seed and best variant, with binned medians;
    ``link(scene, variant)``, where given, is the URL of each point (kept by the SVG backend)."""
    import matplotlib.pyplot as plt

    grid = score_grid(population, effect, metric)
    keys = drawn_keys(population)
    if reason := _too_few(grid):
        return reason
    if not keys:
        return "the population table has no drawn parameters"
    drawn = population.drop_duplicates("scene").set_index("scene")[keys]
    shown = [v for v in ("seed", best_variant(summary, effect, metric)) if v in grid]
    floor = noise_floors(population, effect, metric).median()
    figure, axes = plt.subplots(1, len(keys), figsize=(2.3 * len(keys), 2.4), squeeze=False,
                                sharey=True)
    for ax, key in zip(axes[0], keys):
        for variant, colour in zip(shown, ("tab:blue", "tab:orange")):
            scores = grid[variant].dropna()
            x, labels = _positions(drawn.loc[scores.index, key])
            y = scores.to_numpy(float)
            points = ax.scatter(x, y, s=7, alpha=0.5, color=colour, linewidths=0,
                                label=variant_label(variant))
            if link is not None:
                points.set_urls([link(scene, variant) for scene in scores.index])
            bins = len(labels) if labels else max(2, min(MAX_BINS, round(np.sqrt(len(x)))))
            if len(np.unique(x)) > 1:
                centres, medians = (_category_medians(x, y, len(labels)) if labels
                                    else binned_median(x, y, bins))
                ax.plot(centres, medians, color=colour, linewidth=1.2,
                        label=f"{variant_label(variant)}, binned median")
            if labels:
                ax.set_xticks(range(len(labels)), labels, rotation=30)
                ax.set_xlim(-0.5, len(labels) - 0.5)
        if np.isfinite(floor):
            ax.axhline(floor, label="median noise floor", **NOISE_STYLE)
        ax.set_xlabel(key)
    axes[0, 0].set_ylabel(metric_label(metric))
    handles, labels = axes[0, 0].get_legend_handles_labels()  # beside the panels, off the data
    axes[0, -1].legend(handles, labels, fontsize=6, loc="upper left", bbox_to_anchor=(1.02, 1))
    figure.suptitle(f"{effect}: {metric_label(metric)} against the drawn parameters")
    figure.tight_layout()
    return figure


def _category_medians(x: np.ndarray, y: np.ndarray, count: int):
    kept = [i for i in range(count) if (x == i).any()]
    return np.array(kept, float), np.array([np.median(y[x == i]) for i in kept])


HEATMAPS = (("spearman", "|Spearman|"), ("delta", "delta"))


def sensitivity_figure(sensitivity: pd.DataFrame | None, population: pd.DataFrame | None):
    """|Spearman| and delta of the seed's primary metric, effect (rows) x parameter."""
    import matplotlib.pyplot as plt

    if sensitivity is None or sensitivity.empty:
        return "no sensitivity table"
    rows = sensitivity[sensitivity.variant == "seed"]
    metrics = primary_metrics(rows) if not rows.empty else {}
    effects = list(metrics)
    rows = rows[rows.metric == rows.effect.map(metrics)]
    if not effects or rows.estimate.isna().all():
        return "no sensitivity estimates of the seed"
    keys = list(dict.fromkeys(rows.parameter))
    if population is not None:
        keys = [k for k in drawn_keys(population) if k in keys] + [
            k for k in keys if k not in drawn_keys(population)]
    figure, axes = plt.subplots(1, len(HEATMAPS), squeeze=False, figsize=(
        1.6 + 1.1 * len(keys) * len(HEATMAPS), 1.4 + 0.35 * len(effects)))
    for ax, (method, title) in zip(axes[0], HEATMAPS):
        chosen = rows[rows.method == method]
        values = chosen.pivot_table(index="effect", columns="parameter",
                                    values="estimate", aggfunc="first")
        values = values.reindex(index=effects, columns=keys).abs().to_numpy(float)
        shown = ax.imshow(values, cmap="viridis", vmin=0.0, vmax=1.0, aspect="auto")
        for (i, j), value in np.ndenumerate(values):
            if np.isfinite(value):
                ax.text(j, i, f"{value:.2f}", ha="center", va="center", fontsize=5,
                        color="white" if value < 0.6 else "black")
        ax.set_xticks(range(len(keys)), keys, rotation=35, ha="right")
        ax.set_yticks(range(len(effects)), [f"{e} ({metrics[e]})" for e in effects])
        ax.set_title(f"{title} (seed)")
        figure.colorbar(shown, ax=ax, fraction=0.046, pad=0.04)
    figure.tight_layout()
    return figure
