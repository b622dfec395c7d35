"""The error budget's table and figure: ``figures/budget.md``, ``.tex``, ``.pdf``, ``.png``.

Per scene, one row per configuration (``experiments.study.budget``): the upgrades (seed, each
effect alone at its best variant, everything at best) with the warm frame time and its ratio to
the seed's, then the seed's oracle rows (the seed with one reference term, or all four), then
best's (``best+oracle:...``, the same on the best render), then ``reference:composed`` (the
reference's own terms, masks and solids composed by best's formula), then the noise floor.
Every cell but a baseline's carries, in parentheses, its fall in error against its baseline
(``seed``, ``oracle:none`` or ``best+oracle:none``; positive: closer to the reference; for
SSIM, the rise). ``*`` marks a score within the reference's noise floor. The Markdown names,
per scene, the term whose oracle lowers FLIP the most, once for the seed and once for best: the
largest error source of each, then how far above the floor ``reference:composed`` stays. The
figure is a bar chart of composite FLIP per configuration.
A scene whose budget a failed render left out (``experiments.runs.failures``) is listed as
``failed`` in both tables and named under the figure.

Example::

    >>> paths = budget_figures("results/default", "results/default/figures")
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from experiments.report.figure_files import save_figure
from experiments.report.tables import (
    INTERVAL_NOTE,
    PLUS_MINUS,
    UNRESOLVED_MARK,
    format_floor,
    format_score,
    interval_columns,
)
from experiments.runs.failures import FAILED_MARK
from experiments.study.budget import SEED, UPGRADE, read_budget
from experiments.study.budget_oracle import (
    AGGREGATES,
    ALL,
    BASES,
    BEST_ORACLE,
    COMPOSED,
    ORACLE,
    REFERENCE_COMPOSED,
    baseline,
    oracle_configuration,
    term_of,
)
from scene.files import write_text

COLUMNS = (("ssim", "SSIM"), ("flip", "FLIP"), ("ciede2000", "CIEDE2000"))
PRIMARY = "flip"
BASELINES = (SEED, baseline(ORACLE), baseline(BEST_ORACLE))  # the rows falls start from
NOTE = ("In parentheses: the fall in error against seed (upgrades), oracle:none (the seed's "
        "oracle rows) or best+oracle:none (best's); positive: closer to the reference (for "
        "SSIM, the rise). " + UNRESOLVED_MARK
        + " marks a score whose interval does not lie beyond the noise floor's. "
        + INTERVAL_NOTE + " ms: median warm "
        "frame time; x seed: its ratio to the seed's. oracle:none is the seed's composite "
        "recomputed by the composite twin (equal to seed); oracle:TERM takes TERM from the "
        "reference on the pixels where both renderers see water; oracle:all takes all four, "
        "and what error remains is the composite formula's own and the solids' and masks'. "
        "best+oracle:none, best+oracle:TERM and best+oracle:all are the same on the best "
        "render, with best's composite and absorption variants (best+oracle:none equals "
        "best). reference:composed composes the reference's own terms, water mask and solids "
        "by best's formula, once at each pixel's centre: what exact terms composed so leave; "
        "its fall is against best.")


FAILED_NOTE = (f"{FAILED_MARK}: the budget of this scene was not computed, a render it needs "
               "failed (failures.csv names it; the next study run tries it again).")


def budget_figures(out_dir, figures_dir, failed_scenes=()) -> list[Path]:
    """Write the budget's table and figure when ``out_dir`` has a budget; the paths.
    ``failed_scenes``: scenes whose budget a failed render left out."""
    table = read_budget(out_dir)
    failed = sorted(set(failed_scenes) - (set(table.scene) if table is not None else set()))
    if (table is None or table.empty) and not failed:
        return []
    if table is None:
        table = pd.DataFrame(columns=["scene", "kind", "configuration", "metric"])
    figures_dir = Path(figures_dir)
    written = []
    for name, text in (("budget.md", to_markdown(table, failed)),
                       ("budget.tex", to_latex(table, failed))):
        write_text(figures_dir / name, text)
        written.append(figures_dir / name)
    if not table.empty:
        written += save_figure(bar_figure(table, failed=failed), figures_dir / "budget")
    return written


def scene_rows(table: pd.DataFrame, scene: str) -> list[dict]:
    """The display rows of one scene: configuration, kind, cells per metric, ms, ratio."""
    rows = interval_columns(table[table.scene == scene])
    result = []
    for configuration in dict.fromkeys(rows.configuration):
        chosen = rows[rows.configuration == configuration]
        first = chosen.iloc[0]
        cells = {}
        for metric, _ in COLUMNS:
            row = chosen[chosen.metric == metric]
            if row.empty:
                cells[metric] = ""
                continue
            row = row.iloc[0]
            cell = format_score(row.score, bool(row.resolved), low=row.ci_low,
                                high=row.ci_high)
            if configuration not in BASELINES and math.isfinite(row.fall):
                cell += f" ({row.fall:+.3g})"
            cells[metric] = cell
        ms, ratio = first.realtime_ms, first.ratio_to_seed
        result.append({"configuration": configuration, "kind": first.kind, **cells,
                       "ms": f"{ms:.1f}" if math.isfinite(ms) else "",
                       "ratio": f"{ratio:.2f}" if math.isfinite(ratio) else ""})
    floors = rows.drop_duplicates("metric").set_index("metric")
    result.append({"configuration": "noise floor", "kind": "floor",
                   **{m: format_floor(floors.noise_floor[m], floors.noise_floor_ci_low[m],
                                      floors.noise_floor_ci_high[m],
                                      bool(floors.noise_floor_exact[m]))
                      if m in floors.index else "" for m, _ in COLUMNS},
                   "ms": "", "ratio": ""})
    return result


def single_terms(table: pd.DataFrame, scene: str, metric: str, kind: str = ORACLE
                 ) -> pd.DataFrame:
    """The oracle rows of ``kind`` of one term each (not none, not all) of ``scene`` and
    ``metric``."""
    return table[(table.scene == scene) & (table.metric == metric) & (table.kind == kind)
                 & ~table.configuration.isin(AGGREGATES)]


def largest_source(table: pd.DataFrame, scene: str, metric: str = PRIMARY,
                   kind: str = ORACLE) -> str:
    """Which term's oracle of ``kind`` (the seed's, or best's) lowers ``metric`` the most on
    ``scene``, in words."""
    base = BASES[kind]
    whose = "the seed's" if base == SEED else f"{base}'s"
    rows = table[(table.scene == scene) & (table.metric == metric) & (table.kind == kind)]
    singles = single_terms(table, scene, metric, kind)
    start = rows[rows.configuration == baseline(kind)]
    together = rows[rows.configuration == oracle_configuration(kind, ALL)]
    if singles.empty or start.empty:
        return f"**{scene}**: no oracle rows on {base}."
    top = singles.loc[singles.fall.idxmax()]
    term = term_of(top.configuration)
    name = metric.upper()
    if top.fall <= 0:
        text = f"**{scene}**: no single reference term lowers {whose} composite {name}"
    else:
        text = (f"**{scene}**: {whose} largest error source is **{term}**: the reference's "
                f"{term} lowers {whose} composite {name} from {start.score.iloc[0]:.4g} to "
                f"{top.score:.4g}")
    if not together.empty:
        text += (f"; all four terms together give {together.score.iloc[0]:.4g}, the error of "
                 f"{whose} composite formula itself, its solids and its water mask (noise "
                 f"floor {together.noise_floor.iloc[0]:.4g})")
    others = []
    for other, label in COLUMNS:
        chosen = single_terms(table, scene, other, kind)
        if other != metric and not chosen.empty:
            best = chosen.loc[chosen.fall.idxmax()]
            others.append(f"{label} {term_of(best.configuration)}" if best.fall > 0
                          else f"{label} none")
    if others:
        text += f". Largest by the other metrics: {', '.join(others)}"
    return text + "."


def composition_limit(table: pd.DataFrame, scene: str, metric: str = PRIMARY) -> str | None:
    """What composing exact terms by best's formula leaves of ``metric`` on ``scene``, in
    words (None without the ``reference:composed`` row)."""
    rows = table[(table.scene == scene) & (table.metric == metric)
                 & (table.configuration == REFERENCE_COMPOSED)]
    if rows.empty:
        return None
    row = rows.iloc[0]
    ratio = row.score / row.noise_floor if row.noise_floor else float("nan")
    return (f"**{scene}**: the reference's own terms, water mask and solids, composed by best's "
            f"formula at each pixel's centre, give composite {metric.upper()} {row.score:.4g}, "
            f"{ratio:.2f}x the noise floor of {row.noise_floor:.4g}: what exact terms composed "
            f"once per pixel leave.")


def largest_sources(table: pd.DataFrame, scene: str) -> list[str]:
    """The largest-source sentence of the seed and of best, in that order, then what the
    composition itself leaves (where the budget has that row)."""
    sentences = [largest_source(table, scene, kind=kind) for kind in BASES]
    limit = composition_limit(table, scene)
    return sentences + ([limit] if limit else [])


def to_markdown(table: pd.DataFrame, failed=()) -> str:
    lines = ["# Error budget of the composite", ""]
    for scene in sorted(set(table.scene) | set(failed)):
        if scene in failed:
            lines += [f"## {scene}", "", f"{FAILED_MARK} (see the note below).", ""]
            continue
        lines.append(f"## {scene}")
        for sentence in largest_sources(table, scene):
            lines += ["", sentence]
        lines += ["", "| configuration | " + " | ".join(label for _, label in COLUMNS)
                  + " | ms | x seed |", "|---" * (len(COLUMNS) + 3) + "|"]
        for row in scene_rows(table, scene):
            cells = [row["configuration"]] + [row[m] for m, _ in COLUMNS]
            lines.append("| " + " | ".join(cells + [row["ms"], row["ratio"]]) + " |")
        lines.append("")
    return "\n".join(lines) + "\n" + NOTE + (f" {FAILED_NOTE}" if failed else "") + "\n"


def _tex(text: str) -> str:
    text = (text.replace("_", r"\_").replace(UNRESOLVED_MARK, r"$^*$").replace("=", " = ")
            .replace(PLUS_MINUS, r"$\pm$"))
    return text.replace("oracle:", "oracle: ")


def to_latex(table: pd.DataFrame, failed=()) -> str:
    header = " & ".join(["configuration"] + [label for _, label in COLUMNS]
                        + ["ms", r"$\times$ seed"])
    note = NOTE + (f" {FAILED_NOTE}" if failed else "")
    lines = [f"% {note}", "% Needs \\usepackage{booktabs}.",
             r"\begin{tabular}{l" + "r" * (len(COLUMNS) + 2) + "}", r"\toprule",
             header + r" \\"]
    for scene in sorted(set(table.scene) | set(failed)):
        title = rf"\multicolumn{{{len(COLUMNS) + 3}}}{{l}}{{\textit{{{_tex(scene)}}}}} \\"
        lines += [r"\midrule", title]
        if scene in failed:
            lines.append(rf"\multicolumn{{{len(COLUMNS) + 3}}}{{l}}{{{FAILED_MARK}}} \\")
            continue
        kind = None
        for row in scene_rows(table, scene):
            if kind is not None and row["kind"] != kind:
                lines.append(r"\addlinespace")
            kind = row["kind"]
            cells = [row["configuration"]] + [row[m] for m, _ in COLUMNS] + [row["ms"],
                                                                              row["ratio"]]
            lines.append(" & ".join(_tex(c) for c in cells) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}", ""]
    return "\n".join(lines)


def bar_figure(table: pd.DataFrame, metric: str = PRIMARY, failed=()):
    import matplotlib.pyplot as plt

    scenes = sorted(set(table.scene))
    chosen = table[table.metric == metric]
    count = max(len(set(chosen[chosen.scene == s].configuration)) for s in scenes)
    figure, axes = plt.subplots(len(scenes), 1, figsize=(5.0, 0.5 + 0.22 * count * len(scenes)
                                                         + 0.4 * len(scenes)), squeeze=False)
    colours = {UPGRADE: "tab:blue", ORACLE: "tab:orange", BEST_ORACLE: "tab:purple",
               COMPOSED: "tab:red"}
    for ax, scene in zip(axes[:, 0], scenes):
        rows = chosen[chosen.scene == scene].drop_duplicates("configuration")
        y = range(len(rows))
        ax.barh(list(y), rows.score, color=[
            "tab:gray" if c in BASELINES else colours.get(k, "tab:green")
            for c, k in zip(rows.configuration, rows.kind)])
        floor = rows.noise_floor.iloc[0]
        if math.isfinite(floor):
            ax.axvline(floor, color="black", linestyle="--", linewidth=0.8,
                       label="noise floor")
            ax.legend(fontsize=6, loc="best")
        ax.set_yticks(list(y), list(rows.configuration))
        ax.invert_yaxis()
        ax.set_title(f"{scene}: composite {metric.upper()} (lower is better)")
        ax.set_xlabel(metric.upper())
    if failed:
        figure.suptitle(f"not shown, a render failed: {', '.join(failed)} (failures.csv)",
                        fontsize=6, color="tab:red")
    figure.tight_layout()
    return figure
