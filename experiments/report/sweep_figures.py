"""Error-versus-parameter figures: every metric of every swept effect, with the noise floor.

``sweep_figure(table, parameter)`` draws one row of panels per effect the sweep measured and
one panel per metric (``panels``), except that the shadows' false-shadow (acne) and
false-light (peter-panning) fractions share one panel, where the report's bias trade-off shows
as two crossing lines. Each line is one scene and variant (the same colour in every panel of a
row; a panel with several metrics tells them apart by line style). The shaded band of each line
is where a score cannot be told from the reference's own seed-to-seed noise: from 0 up to the
floor for errors, from the floor up to the best value (1 for SSIM) for similarities.

The x axis (``axis_scale``) is logarithmic when the swept values span a decade or more (map
sizes, biases); symmetric-logarithmic, linear around zero, when they also hold 0 or negative
values; linear otherwise; string values (culling modes) are categories. The ticks are the swept
values. A panel of errors whose values span two decades gets a logarithmic y axis
(``error_scale``), so that small rates and where they cross stay visible. Points whose render
failed (``missing``, ``experiments.runs.failures.missing_cells``) are left out of their lines and
named in a note on the effect's first panel; the x axis still spans them.

Example::

    >>> figure = sweep_figure(read_results("results/default"), "realtime.shadow_bias")
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from experiments.measure.effects import EFFECTS
from experiments.measure.metrics import METRICS
from experiments.report.tables import metric_label

SHARED_PANELS = {"shadows": ("false_shadow", "false_light")}
ROLES = {"false_shadow": "acne", "false_light": "peter-panning"}
LINE_STYLES = ("-", "--", ":", "-.")
DECADE = 10.0  # values spanning at least this ratio get a log axis


def panels(effect: str, metrics) -> list[tuple[str, ...]]:
    """The panels of one effect's row: each a tuple of the metrics it plots, in the effect's
    metric order (metrics the effect does not list come last)."""
    present = set(metrics)
    order = [m for m in EFFECTS[effect].metrics if m in present]
    order += sorted(present - set(order))
    shared = tuple(m for m in SHARED_PANELS.get(effect, ()) if m in present)
    result = []
    for metric in order:
        if metric in shared and len(shared) > 1:
            if metric == shared[0]:
                result.append(shared)
        else:
            result.append((metric,))
    return result


def sweep_values(values: pd.Series, labels: list[str] | None = None
                 ) -> tuple[np.ndarray, list[str] | None]:
    """x positions of swept values: the numbers, or 0..n-1 with tick labels for strings
    (``labels``: every category of the axis, so that a line missing one keeps its places)."""
    numbers = pd.to_numeric(values, errors="coerce")
    if numbers.notna().all() and labels is None:
        return numbers.to_numpy(float), None
    labels = labels if labels is not None else list(dict.fromkeys(values))
    return np.array([labels.index(v) for v in values], float), labels


def categories(values: pd.Series) -> list[str] | None:
    """The categories of an axis of swept values (None when they are numbers)."""
    return sweep_values(values)[1]


def axis_scale(x) -> tuple[str, dict]:
    """(matplotlib scale name, its keyword arguments) for swept numeric values ``x``."""
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    magnitudes = np.unique(np.abs(x[x != 0]))
    if len(magnitudes) < 2 or magnitudes.max() / magnitudes.min() < DECADE:
        return "linear", {}
    if (x <= 0).any():
        return "symlog", {"linthresh": float(magnitudes.min()), "linscale": 0.5}
    powers_of_two = all(float(v).is_integer() and int(v) & (int(v) - 1) == 0 for v in x)
    return "log", {"base": 2 if powers_of_two else 10}


def band_limit(metric: str, scores: np.ndarray, floors: np.ndarray) -> float:
    """The far edge of the noise band: 0 for errors, the best value for similarities."""
    if not METRICS[metric].higher_is_better:
        return 0.0
    best = METRICS[metric].valid[1]  # SSIM's 1, JOD's 10; PSNR has none
    if np.isfinite(best):
        return float(best)
    finite = np.concatenate([scores[np.isfinite(scores)], floors[np.isfinite(floors)]])
    return float(finite.max()) if finite.size else 0.0


def _draw_line(ax, group: pd.DataFrame, metric: str, label: str, color, style: str,
               labels: list[str] | None = None, link=None) -> None:
    x, labels = sweep_values(group.value, labels)
    order = np.argsort(x, kind="stable")
    x = x[order]
    scores = group.score.to_numpy(float)[order]
    floors = group.noise_floor.to_numpy(float)[order]
    shown = np.where(np.isfinite(scores), scores, np.nan)
    ax.plot(x, shown, marker="o", ms=3, color=color, linestyle=style, label=label)
    if link is not None:  # the points again, each a link (kept by the SVG backend)
        points = ax.scatter(x, shown, s=14, color=color, zorder=3)
        points.set_urls([link(r.scene, r.effect, r.variant, r.value)
                         for r in group.iloc[order].itertuples()])
    finite = np.isfinite(floors)
    if finite.any():
        ax.fill_between(x[finite], floors[finite], band_limit(metric, scores, floors),
                        color=color, alpha=0.12, linewidth=0)
    if labels is not None:
        ax.set_xticks(range(len(labels)), labels)


def _set_x_axis(ax, values: pd.Series, parameter: str) -> None:
    x, labels = sweep_values(values)
    if labels is None:
        scale, options = axis_scale(x)
        ax.set_xscale(scale, **options)
        ticks = np.unique(x[np.isfinite(x)])
        if scale != "linear" and len(ticks) <= 8:
            ax.set_xticks(ticks, [f"{v:.3g}" for v in ticks])
            ax.minorticks_off()
            if len(ticks) > 4:
                ax.tick_params(axis="x", labelrotation=60, labelsize=6)
    ax.set_xlabel(parameter)


def error_scale(scores) -> tuple[str, dict]:
    """(scale, keyword arguments) of a panel's y axis: errors whose non-zero values span two
    decades or more (acne from 0.5 down to 0.0003 next to peter-panning of 0.005) get a
    logarithmic axis, symmetric-logarithmic when a score is 0, so that small rates and their
    crossing stay visible; everything else is linear."""
    y = np.asarray(scores, float)
    y = y[np.isfinite(y)]
    positive = np.unique(y[y > 0])
    if (y < 0).any() or len(positive) < 2 or positive.max() / positive.min() < DECADE**2:
        return "linear", {}
    if (y == 0).any():
        return "symlog", {"linthresh": float(positive.min()), "linscale": 0.3}
    return "log", {}


def failed_points(gone: pd.DataFrame) -> str:
    """A note naming the sweep points of one effect that a failed render left out."""
    points = [f"{scene} {variant} at {', '.join(dict.fromkeys(group.value))}"
              for (scene, variant), group in gone.groupby(["scene", "variant"], sort=False)]
    shown = "; ".join(points[:3]) + (f"; +{len(points) - 3} more" if len(points) > 3 else "")
    return f"not shown, a render failed: {shown}"


def sweep_figure(table: pd.DataFrame, parameter: str, missing: pd.DataFrame | None = None,
                 link=None):
    """The figure of one swept parameter: rows = effects, panels = metrics (see ``panels``);
    ``missing`` holds the cells a failed render left out; ``link(scene, effect, variant,
    value)``, where given, is the URL of each point (the SVG backend writes it)."""
    import matplotlib.pyplot as plt

    rows = table[table.parameter == parameter]
    gone = (missing[missing.parameter == parameter] if missing is not None
            else rows.iloc[:0][["scene", "effect", "variant", "parameter", "value", "metric"]])
    effects = [e for e in EFFECTS if e in set(rows.effect) | set(gone.effect)]
    layout = {e: panels(e, set(rows[rows.effect == e].metric) | set(gone[gone.effect == e].metric))
              for e in effects}
    columns = max(len(p) for p in layout.values())
    figure, axes = plt.subplots(len(effects), columns, figsize=(2.7 * columns,
                                                                2.3 * len(effects)),
                                squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, effect in enumerate(effects):
        chosen = rows[rows.effect == effect]
        left_out = gone[gone.effect == effect]
        values = pd.concat([chosen.value, left_out.value], ignore_index=True) \
            if not left_out.empty else chosen.value
        labels = categories(values)
        groups = list(dict.fromkeys(zip(chosen.scene, chosen.variant)))
        for j in range(columns):
            ax = axes[i, j]
            if j >= len(layout[effect]):
                ax.remove()
                continue
            metrics = layout[effect][j]
            for k, (scene, variant) in enumerate(groups):
                for style, metric in zip(LINE_STYLES, metrics):
                    group = chosen[(chosen.scene == scene) & (chosen.variant == variant)
                                   & (chosen.metric == metric)]
                    if group.empty:
                        continue
                    label = f"{scene} {variant}"
                    if len(metrics) > 1:
                        role = ROLES.get(metric)
                        label += f": {metric_label(metric)}" + (f" ({role})" if role else "")
                    _draw_line(ax, group, metric, label, colors[k % len(colors)], style,
                               labels, link)
            _set_x_axis(ax, values, parameter)
            if j == 0 and not left_out.empty:
                ax.text(0.02, 0.02, failed_points(left_out), transform=ax.transAxes,
                        fontsize=5, color="tab:red", va="bottom", wrap=True)
            if not any(METRICS[m].higher_is_better for m in metrics):
                scale, options = error_scale(chosen[chosen.metric.isin(metrics)].score)
                ax.set_yscale(scale, **options)
            ax.set_title(f"{effect}: " + " vs ".join(
                f"{ROLES[m]}" if len(metrics) > 1 and m in ROLES else metric_label(m)
                for m in metrics))
            ax.set_ylabel(", ".join(metric_label(m) for m in metrics)
                          + _direction(metrics))
            if (j == 0 or len(metrics) > 1) and ax.get_lines():
                ax.legend(fontsize=5)
    note = "; red: points not measured, a render failed (failures.csv)" if len(gone) else ""
    figure.suptitle(f"{parameter}; shaded: within the reference's noise floor{note}",
                    fontsize=7)
    figure.tight_layout()
    return figure


def _direction(metrics) -> str:
    better = {METRICS[m].higher_is_better for m in metrics}
    if len(better) != 1:
        return ""
    return " (higher is better)" if better.pop() else " (lower is better)"

