"""The summary table of a study: baseline scores per scene, effect and variant.

One row per (scene, effect, variant) at the scene's own parameter values, one column per metric;
each cell is the score, marked with ``*`` where it is *not* beyond the reference's noise floor (not
resolved) and with ``†`` where a variant is worse than the seed beyond the noise floor
(``experiments.measure.flags``). A cell whose render failed (``experiments.runs.failures``) reads
``failed``, with a note saying so. Written as Markdown and as LaTeX (booktabs): the long table, for
an appendix; ``experiments.report.paper_table`` is the compact one.

Example::

    >>> table = summary_table(read_results("results/smoke"))
    >>> print(to_markdown(table))
"""

from __future__ import annotations

import math

import pandas as pd

from experiments.measure import flags
from experiments.measure.effects import EFFECTS
from experiments.measure.metrics import METRICS
from experiments.runs.failures import CELL_COLUMNS, FAILED_MARK, FAILED_NOTE
from experiments.study.tuning import tuning_note

UNRESOLVED_MARK = "*"
WORSE_MARK = flags.WORSE_MARK
TUNED_VARIANT = "seed_tuned"  # experiments.study.tuning: the seed at its tuned knobs
INTERVAL_NOTE = ("+/- gives the half-width of the 95% interval over the reference seeds (Student's "
                 "t for a score, the mean over the seeds; the jackknife over seeds for a noise "
                 "floor, the mean over pairs of seeds); exact: a reference term every seed "
                 "gives alike (analytic), so its floor is not noise.")
NOTE = (f"Scores at each scene's own settings; {UNRESOLVED_MARK} marks a score whose interval "
        f"does not lie beyond the noise floor's; {flags.NOTE} {INTERVAL_NOTE}")
PLUS_MINUS = "\u00b1"
EXACT = "exact"


_METRIC_NAMES = {"mae": "MAE", "rmse": "RMSE", "ssim": "SSIM", "psnr": "PSNR", "flip": "FLIP",
                 "flip_hdr": "HDR-FLIP", "ciede2000": "CIEDE2000", "relmse": "relMSE",
                 "jod": "JOD"}


def metric_label(metric: str) -> str:
    """A metric's name for captions and axes: ``position error (m)``, ``SSIM``, ``PSNR (dB)``."""
    name = _METRIC_NAMES.get(metric, metric.replace("_", " "))
    unit = METRICS[metric].unit if metric in METRICS else ""
    return f"{name} ({unit})" if unit else name


def format_number(value: float) -> str:
    """A score or noise floor with four significant digits or so (``n/a`` for NaN)."""
    if math.isnan(value):
        return "n/a"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    if abs(value) >= 100 or abs(value) < 1e-3 and value != 0:
        return f"{value:.3g}"
    return f"{value:.4f}" if abs(value) < 1 else f"{value:.3f}"


def format_interval(value: float, low: float = math.nan, high: float = math.nan) -> str:
    """``value +/- half-width`` of its interval (two significant digits), or the value alone
    where the interval is undefined or of width 0."""
    text = format_number(value)
    if math.isnan(value) or math.isinf(value) or math.isnan(low) or math.isnan(high):
        return text
    half = max(value - low, high - value)
    if not math.isfinite(half) or half <= 0.0:
        return text
    return f"{text} {PLUS_MINUS} {half:.2g}"


def format_floor(value: float, low: float = math.nan, high: float = math.nan,
                 exact: bool = False) -> str:
    """A noise floor with its interval, or ``exact`` for an analytic reference term."""
    return EXACT if exact and not math.isnan(value) else format_interval(value, low, high)


def format_score(score: float, is_resolved: bool, worse: bool = False,
                 failed: bool = False, low: float = math.nan, high: float = math.nan) -> str:
    """The score (with its interval where given), then ``*`` if it is not resolved and the
    dagger if worse than the seed; ``failed`` where a render the score needs failed."""
    if failed:
        return FAILED_MARK
    if math.isnan(score):
        return "n/a"
    return (format_interval(score, low, high) + ("" if is_resolved else UNRESOLVED_MARK)
            + (WORSE_MARK if worse else ""))


def interval_columns(rows: pd.DataFrame) -> pd.DataFrame:
    """``rows`` with the interval columns a table shows, NaN (or False) where it has none."""
    defaults = {"ci_low": math.nan, "ci_high": math.nan, "noise_floor_ci_low": math.nan,
                "noise_floor_ci_high": math.nan, "noise_floor_exact": False}
    extra = {c: v for c, v in defaults.items() if c not in rows}
    rows = rows.assign(**extra) if extra else rows.copy()
    for column, default in defaults.items():
        rows[column] = rows[column].astype(object).where(rows[column].notna(), default)
    return rows


def worse_flags(rows: pd.DataFrame) -> pd.Series:
    """The rows' ``worse_than_seed`` column, computed if the table has none."""
    if "worse_than_seed" in rows:
        return rows["worse_than_seed"].astype(bool)
    return flags.worse_than_seed(rows)


def with_missing(results: pd.DataFrame, missing: pd.DataFrame | None) -> pd.DataFrame:
    """``results`` with a ``failed`` column, plus one row (score NaN, ``failed`` true) per
    cell of ``missing`` (``experiments.runs.failures.missing_cells``) that has no score."""
    table = results.assign(failed=False)
    if "worse_than_seed" not in table:
        table["worse_than_seed"] = worse_flags(table).to_numpy()
    if missing is None or missing.empty:
        return table
    measured = set(zip(*(table[c].astype(str) for c in CELL_COLUMNS)))
    absent = missing[[cell not in measured for cell in zip(
        *(missing[c].astype(str) for c in CELL_COLUMNS))]]
    extra = absent.assign(score=math.nan, noise_floor=math.nan, resolved=False,
                          worse_than_seed=False, failed=True,
                          higher_is_better=[METRICS[m].higher_is_better if m in METRICS
                                            else False for m in absent.metric])
    if table.empty:
        return extra.reset_index(drop=True)
    return pd.concat([table, extra], ignore_index=True)


def summary_table(results: pd.DataFrame, tuning: list[dict] | None = None,
                  missing: pd.DataFrame | None = None) -> pd.DataFrame:
    """``tuning`` (``OUT/tuning.json``) adds to the note where the ``seed_tuned`` knobs were
    fitted (``table.attrs["note"]``, which ``to_markdown`` and ``to_latex`` print);
    ``missing`` (``experiments.runs.failures.missing_cells``) adds the ``failed`` cells."""
    rows = interval_columns(with_missing(results, missing))
    rows = rows[rows.parameter == ""]
    metric_order = [m for m in METRICS if m in set(rows.metric)]
    cells = rows.assign(cell=[format_score(s, r, w, f, lo, hi) for s, r, w, f, lo, hi in zip(
        rows.score, rows.resolved, rows.worse_than_seed.astype(bool), rows.failed,
        rows.ci_low.astype(float), rows.ci_high.astype(float))])
    if cells.empty:
        return pd.DataFrame(columns=["scene", "effect", "variant"])
    table = cells.pivot_table(index=["scene", "effect", "variant"], columns="metric",
                              values="cell", aggfunc="first")
    table = table.reindex(columns=metric_order).fillna("")
    table.columns.name = None
    table = table.reset_index()
    effect_order = {name: i for i, name in enumerate(EFFECTS)}
    order = sorted(range(len(table)), key=lambda i: (
        table.scene[i], effect_order.get(table.effect[i], 99), table.variant[i] != "seed",
        table.variant[i] != TUNED_VARIANT, table.variant[i]))
    table = table.iloc[order].reset_index(drop=True)
    notes = []
    if tuning and (table.variant == TUNED_VARIANT).any():
        notes.append(tuning_note(tuning))
    if rows.failed.any():
        notes.append(FAILED_NOTE)
    if notes:
        table.attrs["note"] = " ".join(notes)
    return table


def to_markdown(table: pd.DataFrame) -> str:
    header = [str(c) for c in table.columns]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for row in table.itertuples(index=False):
        lines.append("| " + " | ".join(str(v) for v in row) + " |")
    return "\n".join(lines) + f"\n\n{_note(table)}\n"


def latex_cell(value) -> str:
    """A table cell in LaTeX: underscores escaped, the marks as superscripts."""
    return (str(value).replace("_", r"\_").replace(UNRESOLVED_MARK, r"$^*$")
            .replace(WORSE_MARK, r"$^\dagger$").replace(PLUS_MINUS, r"$\pm$"))


def to_latex(table: pd.DataFrame) -> str:
    escaped = table.rename(columns=lambda c: str(c).replace("_", r"\_"))
    escaped = escaped.map(latex_cell)
    body = escaped.to_latex(index=False, escape=False, column_format="lll" + "r" * (
        len(table.columns) - 3))
    return f"% {_note(table)}\n% Needs \\usepackage{{booktabs}}.\n{body}"


def _note(table: pd.DataFrame) -> str:
    extra = table.attrs.get("note", "")
    return f"{NOTE} {extra}" if extra else NOTE
