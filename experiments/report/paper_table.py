"""The paper table: one row per scene and configuration, one column per effect.

A *configuration* is the all-``seed`` pipeline (the report's techniques) or one non-seed variant
(which the study evaluates on its own effect, every other effect at ``seed``; a variant name
shared by several effects, such as a preset, fills each of their columns). Each effect's column
holds one metric, the effect's primary one (``EFFECTS[e].primary_metric``: position error for
geometry, SSIM for the images, MAE for the scalar maps, shadows included; the first metric the
study computed where it skipped that one). Each cell holds the score at the scene's own settings
(the mean over the reference seeds, +/- the half-width of its 95% interval), marked ``*`` where
it is not resolved and ``\u2020`` where a variant is worse than the seed (the one rule of
``experiments.measure.flags``), and the noise floor (the same metric between pairs of reference
seeds, with its interval, or ``exact`` for an analytic term) in parentheses: after the score in
Markdown, on a second line in LaTeX. ``-`` marks a configuration the study did not measure for
that effect and ``failed`` one whose render failed (``experiments.runs.failures``). The caption
names each column's metric and its direction (lower or higher is better).

Example::

    >>> cells = paper_cells(read_results("results/smoke"))
    >>> print(to_paper_markdown(cells))
"""

from __future__ import annotations

import pandas as pd

from experiments.measure.effects import EFFECTS
from experiments.measure.metrics import METRICS
from experiments.report.tables import (
    UNRESOLVED_MARK,
    WORSE_MARK,
    format_floor,
    format_score,
    interval_columns,
    latex_cell,
    metric_label,
    with_missing,
)
from experiments.runs.failures import FAILED_MARK, FAILED_NOTE
from experiments.study.plan import PRESET_LABEL

SEED_LABEL = "seed (all effects)"
NOT_MEASURED = "-"
LATEX_PACKAGES = "% Needs \\usepackage{booktabs} and \\usepackage{makecell} (two-line cells)."


def column_metrics(results: pd.DataFrame) -> dict[str, str]:
    """Effect -> the metric of its column, in the effects' order."""
    chosen = {}
    for effect in [e for e in EFFECTS if e in set(results.effect)]:
        present = list(dict.fromkeys(results[results.effect == effect].metric))
        primary = EFFECTS[effect].primary_metric
        chosen[effect] = primary if primary in present else present[0]
    return chosen


def configuration_label(variant: str, effects_of) -> str:
    """``seed (all effects)``, ``best preset (all effects)`` or ``pcf (shadows)``."""
    if variant == "seed":
        return SEED_LABEL
    if variant.startswith(PRESET_LABEL):
        return f"{variant[len(PRESET_LABEL):]} preset (all effects)"
    return f"{variant} ({effects_of[variant]})"


def paper_cells(results: pd.DataFrame, missing: pd.DataFrame | None = None) -> pd.DataFrame:
    """The baseline rows of each column's metric, with the configuration they belong to:
    columns scene, configuration, variant, effect, metric, score, noise_floor, resolved, worse,
    failed (``missing``: the cells a failed render left out, ``with_missing``)."""
    results = interval_columns(with_missing(results, missing))
    metrics = column_metrics(results)
    rows = results[(results.parameter == "")
                   & (results.metric == results.effect.map(metrics))].copy()
    rows["worse"] = rows.worse_than_seed.astype(bool).to_numpy()
    effects_of = rows[rows.variant != "seed"].groupby("variant").effect.agg(
        lambda e: ", ".join(x for x in EFFECTS if x in set(e)))
    rows["configuration"] = [configuration_label(v, effects_of) for v in rows.variant]
    first_effect = {v: -0.5 if v.startswith(PRESET_LABEL) else
                    list(EFFECTS).index(e.split(", ")[0]) for v, e in effects_of.items()}
    rows["_is_variant"] = rows.variant != "seed"
    rows["_effect"] = rows.variant.map(first_effect).fillna(-1)
    rows = rows.sort_values(["scene", "_is_variant", "_effect", "variant"], kind="stable")
    return rows[["scene", "configuration", "variant", "effect", "metric", "score", "ci_low",
                 "ci_high", "noise_floor", "noise_floor_ci_low", "noise_floor_ci_high",
                 "noise_floor_exact", "resolved", "worse", "failed"]].reset_index(drop=True)


def grid_rows(cells: pd.DataFrame, cell) -> tuple[list[str], list[list[str]]]:
    """(effect columns, rows of [scene, configuration, cell per effect]); ``cell(row)`` makes
    the text of one result row."""
    effects = [e for e in EFFECTS if e in set(cells.effect)]
    rows = []
    for (scene, configuration), group in cells.groupby(["scene", "configuration"], sort=False):
        by_effect = {r.effect: r for r in group.itertuples()}
        rows.append([scene, configuration] + [cell(by_effect[e]) if e in by_effect
                                              else NOT_MEASURED for e in effects])
    return effects, rows


def direction_arrow(metric: str, latex: bool) -> str:
    """The metric's better direction: up where higher is better, else down."""
    up = METRICS[metric].higher_is_better
    if latex:
        return r"$\uparrow$" if up else r"$\downarrow$"
    return "\u2191" if up else "\u2193"


def caption(cells: pd.DataFrame, latex: bool = False) -> str:
    """What each column measures and how to read a cell."""
    metrics = dict(zip(cells.effect, cells.metric))
    columns = "; ".join(
        f"{effect}: {metric_label(metrics[effect])} {direction_arrow(metrics[effect], latex)}"
        for effect in EFFECTS if effect in metrics)
    star, dagger = ("$^*$", r"$^\dagger$") if latex else (UNRESOLVED_MARK, WORSE_MARK)
    arrows = ((r"$\downarrow$", r"$\uparrow$") if latex else ("\u2193", "\u2191"))
    pm = r"$\pm$" if latex else "\u00b1"
    return (f"Error of each optical effect against the physically based reference, at each "
            f"scene's own settings. Columns ({arrows[0]} lower is better, {arrows[1]} higher "
            f"is better): {columns}. Rows: the report's techniques (seed) and each improved "
            f"variant, which changes only its own effect. Each cell: the score (the mean over "
            f"the reference seeds) and, in parentheses, the noise floor (the same metric "
            f"between two reference seeds, the mean over every pair), each {pm} the half-width "
            f"of its 95% interval over the seeds (Student's t for the score, the jackknife "
            f"over seeds for the floor; none where two seeds give no interval); exact: a "
            f"reference term every seed gives alike, so its floor is not noise. {star}: the "
            f"score's interval does not lie beyond the floor's (not resolved); {dagger}: worse "
            f"than the seed, the interval of the per-seed paired difference lying above 0; "
            f"{NOT_MEASURED}: not measured."
            + (f" {FAILED_NOTE}" if _any_failed(cells) else ""))


def _any_failed(cells: pd.DataFrame) -> bool:
    return "failed" in cells and bool(cells.failed.any())


def _floor(r) -> str:
    return format_floor(r.noise_floor, r.noise_floor_ci_low, r.noise_floor_ci_high,
                        bool(r.noise_floor_exact))


def _failed(r) -> bool:
    return bool(getattr(r, "failed", False))


def to_paper_markdown(cells: pd.DataFrame) -> str:
    def cell(r):
        if _failed(r):
            return FAILED_MARK
        text = format_score(r.score, r.resolved, r.worse, False, r.ci_low, r.ci_high)
        return text if text == "n/a" else f"{text} ({_floor(r)})"

    effects, rows = grid_rows(cells, cell)
    metrics = dict(zip(cells.effect, cells.metric))
    header = ["scene", "configuration"] + [
        f"{e}: {metric_label(metrics[e])} {direction_arrow(metrics[e], False)}"
        for e in effects]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(
        ["---", "---"] + ["---:"] * len(effects)) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + f"\n\n{caption(cells)}\n"


def to_paper_latex(cells: pd.DataFrame, label: str = "tab:waterbench") -> str:
    def cell(r):
        text = latex_cell(format_score(r.score, r.resolved, r.worse, _failed(r), r.ci_low,
                                       r.ci_high))
        if text in ("n/a", FAILED_MARK):
            return text
        return (f"\\makecell{{{text}\\\\ {{\\scriptsize "
                f"({latex_cell(_floor(r))})}}}}")

    effects, rows = grid_rows(cells, cell)
    metrics = dict(zip(cells.effect, cells.metric))
    header = ["scene", "configuration"] + [
        f"\\makecell{{{e}\\\\ {latex_cell(metric_label(metrics[e]))} "
        f"{direction_arrow(metrics[e], True)}}}" for e in effects]
    lines = [LATEX_PACKAGES, r"\begin{table}[t]", r"\centering",
             f"\\caption{{{caption(cells, latex=True)}}}", f"\\label{{{label}}}",
             f"\\begin{{tabular}}{{ll{'c' * len(effects)}}}", r"\toprule",
             " & ".join(header) + r" \\", r"\midrule"]
    previous = None
    for row in rows:
        if previous is not None and row[0] != previous:
            lines.append(r"\midrule")
        previous = row[0]
        lines.append(" & ".join([latex_cell(row[0]), latex_cell(row[1])] + row[2:]) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}", r"\end{table}"]
    return "\n".join(lines) + "\n"
