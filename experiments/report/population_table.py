"""The tables of a population of random scenes, in ``OUT/figures/``: ``population``,
``largest_source`` and ``sensitivity``, each as Markdown and LaTeX (booktabs).

They read only the population tables (``experiments.study.population_tables``):

- ``population.md|tex``, the paper table over N scenes: one row per effect (the composite
  first, then the effects in ``EFFECTS`` order), its primary metric (the first metric the
  summary holds where it lacks that one), one column for the seed and one per variant or
  preset. Each cell is the median over the scenes with its bootstrap 95% CI,
  ``median [ci_low, ci_high]``, marked ``⁺`` or ``⁻`` with the sign of the paired difference
  variant - seed when it is significant (``significant_sign``), and ``(n=k)`` where fewer than
  the N scenes were measured; ``-`` marks a variant that the effect does not have.
- ``largest_source.md|tex``: per budget kind and composite metric, how many scenes each
  effect's configuration removes the most error in.
- ``sensitivity.md|tex``: per effect, variant and primary metric, the ``TOP_PARAMETERS`` drawn
  parameters of largest Borgonovo delta (moment-independent, so it also ranks a parameter whose
  effect is not monotone), with the Spearman correlation and first-order index beside it.

Example::

    >>> tables = read_population_tables("results/population")
    >>> print(to_population_markdown(tables.summary, scene_count(tables)))
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from experiments.measure.effects import EFFECTS
from experiments.measure.metrics import METRICS
from experiments.report.paper_table import NOT_MEASURED, column_metrics, direction_arrow
from experiments.report.tables import format_number, latex_cell, metric_label
from experiments.study.plan import PRESET_LABEL
from experiments.study.population_files import TABLES
from experiments.study.population_tables import NO_SOURCE
from scene.files import write_text

POPULATION, SUMMARY, LARGEST, SENSITIVITY = (f"{table}.parquet" for table in TABLES)
COMPOSITE = "composite"
SIGNIFICANCE = 0.05  # Wilcoxon p below this (and a CI without 0) marks a difference
TOP_PARAMETERS = 3
SIGNS = {1: "\u207a", -1: "\u207b"}  # superscript plus and minus
LATEX_SIGNS = {SIGNS[1]: "$^{+}$", SIGNS[-1]: "$^{-}$"}  # the same marks in LaTeX
LATEX_PACKAGES = "% Needs \\usepackage{booktabs} and \\usepackage{makecell} (two-line cells)."


@dataclass(frozen=True)
class PopulationTables:
    """The population tables of one study output directory (None: not written)."""

    population: pd.DataFrame | None
    summary: pd.DataFrame
    largest: pd.DataFrame | None
    sensitivity: pd.DataFrame | None


def read_population_tables(out_dir) -> PopulationTables | None:
    """The tables in ``out_dir``, or None when it has no population summary."""
    out_dir = Path(out_dir)
    if not (out_dir / SUMMARY).is_file():
        return None

    def read(name):
        return pd.read_parquet(out_dir / name) if (out_dir / name).is_file() else None

    return PopulationTables(read(POPULATION), read(SUMMARY), read(LARGEST), read(SENSITIVITY))


def scene_count(tables: PopulationTables) -> int:
    """N: the scenes of the population (the largest ``n`` where no population table is)."""
    if tables.population is not None and not tables.population.empty:
        return tables.population.scene.nunique()
    return int(tables.summary.n.max()) if not tables.summary.empty else 0


def primary_metrics(summary: pd.DataFrame) -> dict[str, str]:
    """Effect -> the metric of its row, the composite first, then in ``EFFECTS`` order."""
    chosen = column_metrics(summary)
    return {e: chosen[e] for e in sorted(chosen, key=lambda e: e != COMPOSITE)}


def variant_order(summary: pd.DataFrame) -> list[str]:
    """The seed, the presets, then each variant in the order of its first effect."""
    effects = list(EFFECTS)

    def key(variant):
        of = summary[summary.variant == variant].effect
        first = min((effects.index(e) for e in of if e in EFFECTS), default=len(effects))
        return (variant != "seed", not variant.startswith(PRESET_LABEL), first, variant)

    return sorted(dict.fromkeys(summary.variant), key=key)


def variant_label(variant: str) -> str:
    """``seed``, ``best preset`` or the variant's own name."""
    if variant.startswith(PRESET_LABEL):
        return f"{variant[len(PRESET_LABEL):]} preset"
    return variant


def significant_sign(row) -> int:
    """+1 or -1 when the paired difference variant - seed is significant (its CI excludes 0
    and the Wilcoxon p < ``SIGNIFICANCE``), else 0 (and 0 for the seed's own rows)."""
    low, high, p = row.diff_ci_low, row.diff_ci_high, row.p_value
    if any(pd.isna(v) for v in (low, high, p)) or p >= SIGNIFICANCE:
        return 0
    return 1 if low > 0 else -1 if high < 0 else 0


def population_grid(summary: pd.DataFrame, scenes: int, latex: bool = False
                    ) -> tuple[list[str], list[list[str]]]:
    """(header, rows) of the paper table over ``scenes`` scenes."""
    metrics = primary_metrics(summary)
    variants = variant_order(summary[summary.effect.isin(metrics)])
    header = ["effect", "metric"] + [variant_label(v) for v in variants]
    rows = []
    for effect, metric in metrics.items():
        chosen = summary[(summary.effect == effect) & (summary.metric == metric)]
        by_variant = {r.variant: r for r in chosen.itertuples()}
        cells = [_cell(by_variant[v], scenes, latex) if v in by_variant else NOT_MEASURED
                 for v in variants]
        rows.append([effect, f"{metric_label(metric)} {direction_arrow(metric, latex)}"] + cells)
    return header, rows


def _cell(row, scenes: int, latex: bool) -> str:
    if pd.isna(row.median):
        return "n/a"
    sign = SIGNS.get(significant_sign(row), "")
    interval = f"[{format_number(row.ci_low)}, {format_number(row.ci_high)}]"
    count = f" (n={int(row.n)})" if int(row.n) < scenes else ""
    if not latex:
        return f"{format_number(row.median)}{sign} {interval}{count}"
    score = format_number(row.median) + LATEX_SIGNS.get(sign, "")
    return f"\\makecell{{{score}\\\\ {{\\scriptsize {interval}{count}}}}}"


def population_note(scenes: int, latex: bool = False) -> str:
    plus, minus = (LATEX_SIGNS[SIGNS[1]], LATEX_SIGNS[SIGNS[-1]]) if latex else (SIGNS[1],
                                                                                 SIGNS[-1])
    down, up = (r"$\downarrow$", r"$\uparrow$") if latex else ("\u2193", "\u2191")
    test = f"$p < {SIGNIFICANCE}$" if latex else f"p < {SIGNIFICANCE}"
    return (f"Error of each optical effect against the physically based reference over "
            f"{scenes} random scenes: the median of the effect's primary metric over the "
            f"scenes and its bootstrap 95% CI in brackets, for the report's techniques (seed) "
            f"and each variant, which changes only its own effect (a preset changes every "
            f"effect). {plus} / {minus}: the median paired difference variant - seed (same "
            f"scenes) is positive / negative, its 95% CI excludes 0 and the Wilcoxon "
            f"signed-rank {test}; {down} lower is better ({minus} is an "
            f"improvement), {up} higher is better ({plus} is). (n=k): measured on k of the "
            f"{scenes} scenes (a render failed). {NOT_MEASURED}: not measured.")


def _markdown(header: list[str], rows: list[list[str]], note: str, right_from: int) -> str:
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join("---" if i < right_from else "---:" for i in range(len(header)))
             + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + f"\n\n{note}\n"


def _latex(header: list[str], rows: list[list[str]], note: str, left: int,
           label: str = "") -> str:
    caption = note.replace("%", r"\%")  # a comment in LaTeX
    lines = [LATEX_PACKAGES, r"\begin{table}[t]", r"\centering", f"\\caption{{{caption}}}"]
    lines += [f"\\label{{{label}}}"] if label else []
    lines += [f"\\begin{{tabular}}{{{'l' * left}{'c' * (len(header) - left)}}}", r"\toprule",
              " & ".join(latex_cell(h) for h in header) + r" \\", r"\midrule"]
    lines += [" & ".join([latex_cell(c) for c in row[:left]] + row[left:]) + r" \\"
              for row in rows]
    return "\n".join(lines + [r"\bottomrule", r"\end{tabular}", r"\end{table}"]) + "\n"


def to_population_markdown(summary: pd.DataFrame, scenes: int, notes=()) -> str:
    """The paper table; ``notes``: lines printed under it (figures that were not drawn)."""
    header, rows = population_grid(summary, scenes)
    text = _markdown(header, rows, population_note(scenes), 2)
    return text + "".join(f"\n{line}\n" for line in notes)


def to_population_latex(summary: pd.DataFrame, scenes: int,
                        label: str = "tab:waterbench-population") -> str:
    header, rows = population_grid(summary, scenes, latex=True)
    return _latex(header, rows, population_note(scenes, latex=True), 2, label)


LARGEST_NOTE = ("Per kind of error-budget row and composite metric, the scenes in which each "
                "effect's configuration removes the most composite error of its kind (the "
                "largest fall; a tie counts for each configuration tied): upgrade, the effect "
                "alone at its best variant; oracle, the reference's own term. "
                f"{NO_SOURCE}: no configuration lowers the error.")
LARGEST_HEADER = ["kind", "metric", "effect", "configuration", "scenes", "fraction"]


def largest_rows(largest: pd.DataFrame) -> list[list[str]]:
    """One row per configuration (``LARGEST_HEADER``): kinds and metrics in a fixed order,
    the configurations of each by count, largest first."""
    metric_rank = {m: i for i, m in enumerate(METRICS)}
    table = largest.assign(
        _kind=(largest.kind != "upgrade"), _metric=largest.metric.map(metric_rank).fillna(99),
        _count=-largest["count"], _none=largest.effect == NO_SOURCE)
    table = table.sort_values(["_kind", "_metric", "_none", "_count", "effect"], kind="stable")
    return [[r.kind, r.metric, r.effect, r.configuration,
             f"{int(r.count)} of {int(r.n)}", f"{100 * r.fraction:.0f}%"]
            for r in table.itertuples()]


def largest_markdown(largest: pd.DataFrame) -> str:
    return _markdown(LARGEST_HEADER, largest_rows(largest), LARGEST_NOTE, 4)


def largest_latex(largest: pd.DataFrame) -> str:
    rows = [row[:5] + [row[5].replace("%", r"\%")] for row in largest_rows(largest)]
    return _latex(LARGEST_HEADER, rows, LARGEST_NOTE, 4)


SENSITIVITY_NOTE = (f"Per effect, variant and primary metric, the {TOP_PARAMETERS} drawn "
                    "parameters with the largest Borgonovo delta (how far knowing the "
                    "parameter moves the distribution of the error over the scenes), with the "
                    "Spearman rank correlation and the first-order index S1; each with its "
                    "95% CI.")
SENSITIVITY_METHODS = (("spearman", "Spearman"), ("delta", "delta"), ("S1", "S1"))


def sensitivity_rows(sensitivity: pd.DataFrame) -> list[list[str]]:
    """effect, variant, metric, parameter, then ``estimate [ci_low, ci_high]`` per method."""
    effects = primary_metrics(sensitivity)
    rows = []
    for effect in effects:
        chosen = sensitivity[sensitivity.effect == effect]
        for variant in variant_order(chosen):
            mine = chosen[chosen.variant == variant]
            delta = mine[mine.method == "delta"].set_index("parameter").estimate
            spearman = mine[mine.method == "spearman"].set_index("parameter")
            order = sorted(dict.fromkeys(mine.parameter), key=lambda p: (
                -_finite(delta.get(p)), -abs(_finite(spearman.estimate.get(p)))))
            for parameter in order[:TOP_PARAMETERS]:
                row = [effect, variant_label(variant), mine.metric.iloc[0], parameter]
                for method, _ in SENSITIVITY_METHODS:
                    found = mine[(mine.method == method)
                                 & (mine.parameter == parameter)]
                    row.append(NOT_MEASURED if found.empty else _estimate(found.iloc[0]))
                rows.append(row)
    return rows


def _finite(value) -> float:
    return float(value) if value is not None and not pd.isna(value) else -math.inf


def _estimate(row) -> str:
    return (f"{format_number(row.estimate)} "
            f"[{format_number(row.ci_low)}, {format_number(row.ci_high)}]")


def _sensitivity_header() -> list[str]:
    return ["effect", "variant", "metric", "parameter"] + [n for _, n in SENSITIVITY_METHODS]


def sensitivity_markdown(sensitivity: pd.DataFrame) -> str:
    return _markdown(_sensitivity_header(), sensitivity_rows(sensitivity), SENSITIVITY_NOTE, 4)


def sensitivity_latex(sensitivity: pd.DataFrame) -> str:
    return _latex(_sensitivity_header(), sensitivity_rows(sensitivity), SENSITIVITY_NOTE, 4)


def population_table_files(tables: PopulationTables, figures_dir, notes=()) -> list[Path]:
    """Write the tables that ``tables`` has data for into ``figures_dir``; the paths."""
    scenes = scene_count(tables)
    texts = {"population.md": to_population_markdown(tables.summary, scenes, notes),
             "population.tex": to_population_latex(tables.summary, scenes)}
    if tables.largest is not None and not tables.largest.empty:
        texts |= {"largest_source.md": largest_markdown(tables.largest),
                  "largest_source.tex": largest_latex(tables.largest)}
    if tables.sensitivity is not None and not tables.sensitivity.empty:
        texts |= {"sensitivity.md": sensitivity_markdown(tables.sensitivity),
                  "sensitivity.tex": sensitivity_latex(tables.sensitivity)}
    written = []
    for name, text in texts.items():
        write_text(Path(figures_dir) / name, text)
        written.append(Path(figures_dir) / name)
    return written
