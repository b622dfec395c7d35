"""The summary table of a study: baseline scores per scene, effect and variant.

One row per (scene, effect, variant) at the scene's own parameter values, one column per
metric; each cell is the score, marked with ``*`` where it is *not* beyond the reference's
noise floor (not resolved). Written as Markdown and as LaTeX (booktabs).

Example::

    >>> table = summary_table(read_results("results/smoke"))
    >>> print(to_markdown(table))
"""

from __future__ import annotations

import math

import pandas as pd

from experiments.effects import EFFECTS
from experiments.metrics import METRICS

UNRESOLVED_MARK = "*"
NOTE = (f"Scores at each scene's own settings; {UNRESOLVED_MARK} marks a score within the "
        "reference's seed-to-seed noise floor.")


def format_score(score: float, is_resolved: bool) -> str:
    if math.isnan(score):
        return "n/a"
    if math.isinf(score):
        text = "inf" if score > 0 else "-inf"
    elif abs(score) >= 100 or abs(score) < 1e-3 and score != 0:
        text = f"{score:.3g}"
    else:
        text = f"{score:.4f}" if abs(score) < 1 else f"{score:.3f}"
    return text if is_resolved else text + UNRESOLVED_MARK


def summary_table(results: pd.DataFrame) -> pd.DataFrame:
    rows = results[results.parameter == ""]
    metric_order = [m for m in METRICS if m in set(rows.metric)]
    cells = rows.assign(cell=[format_score(s, r) for s, r in zip(rows.score, rows.resolved)])
    table = cells.pivot_table(index=["scene", "effect", "variant"], columns="metric",
                              values="cell", aggfunc="first")
    table = table.reindex(columns=metric_order).fillna("")
    table.columns.name = None
    table = table.reset_index()
    effect_order = {name: i for i, name in enumerate(EFFECTS)}
    order = sorted(range(len(table)), key=lambda i: (
        table.scene[i], effect_order.get(table.effect[i], 99), table.variant[i] != "seed",
        table.variant[i]))
    return table.iloc[order].reset_index(drop=True)


def to_markdown(table: pd.DataFrame) -> str:
    header = [str(c) for c in table.columns]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for row in table.itertuples(index=False):
        lines.append("| " + " | ".join(str(v) for v in row) + " |")
    return "\n".join(lines) + f"\n\n{NOTE}\n"


def to_latex(table: pd.DataFrame) -> str:
    escaped = table.rename(columns=lambda c: str(c).replace("_", r"\_"))
    escaped = escaped.map(lambda v: str(v).replace("_", r"\_").replace("*", r"$^*$"))
    body = escaped.to_latex(index=False, escape=False, column_format="lll" + "r" * (
        len(table.columns) - 3))
    return f"% {NOTE}\n% Needs \\usepackage{{booktabs}}.\n{body}"
