"""The scores a comparison page shows beside each image, as the study's tables write them.

``score_cells(rows)`` turns an entry's result rows (one per metric) into the page's cells:
metric name with its better direction, the score with its 95% interval and the marks
(``*`` not resolved, the dagger worse than the seed), the noise floor with its interval (or
``exact``), and the raw numbers (``score``, ``noise_floor``) the page's tests read back. The
formatting is ``experiments.report.tables``', so a page reads like the paper table.

Example::

    >>> score_cells(rows)[0]
    {'metric': 'ssim', 'label': 'SSIM \u2191', 'text': '0.9120 \u00b1 0.004', ...}
"""

from __future__ import annotations

import math

import pandas as pd

from experiments.measure.effects import EFFECTS
from experiments.report.paper_table import direction_arrow
from experiments.report.tables import format_floor, format_score, interval_columns, metric_label


def _number(value) -> float | None:
    """A JSON-safe float: None for NaN (the page shows the text, which says n/a)."""
    value = float(value)
    return None if math.isnan(value) else value


def score_cells(rows: pd.DataFrame) -> list[dict]:
    """One cell per metric of ``rows`` (an entry's result or budget rows), in the effect's
    metric order where the rows name an effect."""
    rows = interval_columns(rows)
    if "effect" in rows and len(rows):
        order = {m: i for i, m in enumerate(EFFECTS[rows.effect.iloc[0]].metrics)}
        rows = rows.iloc[sorted(range(len(rows)),
                                key=lambda i: order.get(rows.metric.iloc[i], 99))]
    cells = []
    for r in rows.itertuples():
        worse = bool(getattr(r, "worse_than_seed", False))
        cells.append({
            "metric": r.metric,
            "label": f"{metric_label(r.metric)} {direction_arrow(r.metric, False)}",
            "text": format_score(r.score, bool(r.resolved), worse, False, r.ci_low, r.ci_high),
            "floor": format_floor(r.noise_floor, r.noise_floor_ci_low, r.noise_floor_ci_high,
                                  bool(r.noise_floor_exact)),
            "score": _number(r.score), "noise_floor": _number(r.noise_floor),
            "resolved": bool(r.resolved), "worse": worse})
    return cells
