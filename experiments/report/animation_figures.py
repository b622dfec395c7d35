"""Figures and a table of a study's ``[animation]``: every metric against time, and each
effect's still-frame score beside its temporal (flicker) score.

- ``animation_<effect>`` (PDF, PNG): one panel per metric of the effect (the panels of
  ``experiments.report.sweep_figures``), the score of every frame against the time since the
  animation's first frame (t - t_0, s: scenes starting at their own times share the axis), one
  line per scene and variant, shaded where a score cannot be told from that frame's noise
  floor (as in the sweep figures); the legend gives each line's flicker score;
- ``animation.md`` and ``animation.tex``: per scene, effect and variant the effect's primary
  metric averaged over the frames with the mean noise floor and how many frames resolve, then
  the flicker score with its interval, its floor and its debiased value
  (``experiments.measure.temporal``); ``*`` marks a score not resolved beyond its floor and
  ``†`` a variant worse than the seed (``experiments.measure.flags``); ``failed``: a render
  that the cell needs failed. Where the results hold ``jod`` rows (ColorVideoVDP,
  ``experiments.measure.video_metric``), two more columns: the JOD with its interval and its
  floor between reference seeds (``n/a`` on the scalar maps, which it does not compare).

``without_animation(table, missing)`` gives the rows and failed cells that are not the
animation's, for the sweep figures.

Example::

    >>> paths = animation_figures(read_results("results/animation"), Path("figures"))
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from experiments.measure import flags
from experiments.measure.effects import EFFECTS
from experiments.measure.temporal import FLICKER
from experiments.measure.video_metric import JOD
from experiments.report.figure_files import save_figure
from experiments.report.sweep_figures import band_limit, panels
from experiments.report.tables import (
    PLUS_MINUS,
    UNRESOLVED_MARK,
    format_floor,
    format_number,
    format_score,
    latex_cell,
    metric_label,
)
from experiments.runs.failures import FAILED_MARK, FAILED_NOTE
from experiments.study.animation import ANIMATION, TIME_KEY
from scene.files import write_text

PANEL_COLUMNS = 3
HEADER = ["scene", "effect", "variant", "still metric", "still (mean of frames)", "still floor",
          "frames resolved", "flicker", "flicker floor", "flicker debiased"]
VIDEO_HEADER = ["JOD", "JOD floor"]  # where the results hold ColorVideoVDP's rows
VIDEO_NOTE = ("JOD: ColorVideoVDP's quality of the tone-mapped frame sequence against each "
              "reference seed's (10: identical, higher is better), the mean over the seeds "
              f"{PLUS_MINUS} its 95% interval; its floor is the JOD between two reference seeds' "
              f"sequences, and {UNRESOLVED_MARK} marks a JOD whose interval does not lie below "
              "the floor's; n/a: a scalar map, which the video metric does not compare.")
NOTE = (f"Still: the effect's primary metric averaged over the animation's frames, each frame "
        f"against its own reference seeds, with the mean noise floor and the frames whose score "
        f"is resolved beyond their floor. Flicker: the RMS error of the frame-to-frame "
        f"difference under the effect's mask, pooled over the frame pairs (tone-mapped values "
        f"for images), the mean over the reference seeds {PLUS_MINUS} its 95% interval; its "
        f"floor is the same between two reference seeds (the reference's own frame-to-frame "
        f"noise), and the debiased value removes that noise from the score. {UNRESOLVED_MARK} "
        f"marks a score whose interval does not lie beyond the floor's; {flags.NOTE}")


def is_animated(table: pd.DataFrame, missing: pd.DataFrame | None = None) -> bool:
    """Whether the results (or the cells a failure left out) hold an animation's rows."""
    frames = "time" in table and table["time"].notna().any()
    return bool(frames or (table.parameter == ANIMATION).any()
                or (missing is not None and (missing.parameter == ANIMATION).any()))


def without_animation(table: pd.DataFrame, missing: pd.DataFrame | None):
    """(rows, missing cells) that are not an animation's frames or temporal scores."""
    if not is_animated(table, missing):
        return table, missing
    animation = (TIME_KEY, ANIMATION)
    rows = table[~table.parameter.isin(animation)]
    return rows, (None if missing is None else missing[~missing.parameter.isin(animation)])


def frame_rows(table: pd.DataFrame) -> pd.DataFrame:
    rows = table[(table.parameter == TIME_KEY) & table["time"].notna()].copy()
    rows["since_start"] = rows["time"] - rows.groupby("scene")["time"].transform("min")
    return rows


def animation_figures(table: pd.DataFrame, figures_dir: Path,
                      missing: pd.DataFrame | None = None) -> list[Path]:
    """Every animation figure and the table, when the results hold an animation."""
    if "time" not in table or not is_animated(table, missing):
        return []
    frames = frame_rows(table)
    temporal = table[(table.parameter == ANIMATION) & (table.metric == FLICKER)]
    videos = table[(table.parameter == ANIMATION) & (table.metric == JOD)]
    gone = missing[missing.parameter.isin((TIME_KEY, ANIMATION))] if missing is not None \
        else None
    written = []
    for effect in [e for e in EFFECTS if e in set(frames.effect)]:
        written += save_figure(effect_figure(frames[frames.effect == effect],
                                             temporal[temporal.effect == effect], effect),
                               figures_dir / f"animation_{effect}")
    with_videos = len(videos) or (gone is not None and (gone.metric == JOD).any())
    table_rows = still_and_temporal(frames, temporal, gone, videos if with_videos else None)
    header = HEADER + (VIDEO_HEADER if with_videos else [])
    for name, text in (("animation.md", to_markdown(table_rows, header)),
                       ("animation.tex", to_latex(table_rows, header))):
        write_text(figures_dir / name, text)
        written.append(figures_dir / name)
    return written


def effect_figure(frames: pd.DataFrame, temporal: pd.DataFrame, effect: str):
    """One animated effect: a panel per metric, every frame's score against time."""
    import matplotlib.pyplot as plt

    layout = panels(effect, set(frames.metric))
    columns = min(PANEL_COLUMNS, len(layout))
    rows = -(-len(layout) // columns)
    figure, axes = plt.subplots(rows, columns, figsize=(2.9 * columns, 2.3 * rows),
                                squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    groups = list(dict.fromkeys(zip(frames.scene, frames.variant)))
    for index, ax in enumerate(axes.flat):
        if index >= len(layout):
            ax.remove()
            continue
        metrics = layout[index]
        for k, (scene, variant) in enumerate(groups):
            for style, metric in zip(("-", "--", ":", "-."), metrics):
                group = frames[(frames.scene == scene) & (frames.variant == variant)
                               & (frames.metric == metric)].sort_values("since_start")
                if group.empty:
                    continue
                label = f"{scene} {variant}" + (f": {metric}" if len(metrics) > 1 else "")
                if index == 0 and style == "-":
                    label += _flicker_label(temporal, scene, variant)
                _line(ax, group, metric, label, colors[k % len(colors)], style)
        ax.set_xlabel("t - t0 (s)")
        ax.set_ylabel(", ".join(metric_label(m) for m in metrics))
        ax.set_title(f"{effect}: " + " vs ".join(metric_label(m) for m in metrics))
        if index == 0 and ax.get_lines():
            ax.legend(fontsize=5)
    figure.suptitle(f"{effect} over the animation; shaded: within each frame's noise floor",
                    fontsize=7)
    figure.tight_layout()
    return figure


def _line(ax, group: pd.DataFrame, metric: str, label: str, color, style: str) -> None:
    x = group.since_start.to_numpy(float)
    scores = group.score.to_numpy(float)
    floors = group.noise_floor.to_numpy(float)
    ax.plot(x, np.where(np.isfinite(scores), scores, np.nan), marker="o", ms=2, color=color,
            linestyle=style, label=label)
    finite = np.isfinite(floors)
    if finite.any():
        ax.fill_between(x[finite], floors[finite], band_limit(metric, scores, floors),
                        color=color, alpha=0.12, linewidth=0)


def _flicker_label(temporal: pd.DataFrame, scene: str, variant: str) -> str:
    row = temporal[(temporal.scene == scene) & (temporal.variant == variant)]
    if row.empty:
        return ""
    r = row.iloc[0]
    return f" (flicker {format_number(r.score)}, floor {format_number(r.noise_floor)})"


def still_and_temporal(frames: pd.DataFrame, temporal: pd.DataFrame,
                       missing: pd.DataFrame | None = None,
                       videos: pd.DataFrame | None = None) -> list[list[str]]:
    """The table's rows (``HEADER``, then ``VIDEO_HEADER`` with ``videos``, the ``jod``
    rows): one per scene, effect and variant animated."""
    sources = [frames, temporal] + ([missing] if missing is not None else [])
    keys = list(dict.fromkeys(k for rows in sources
                              for k in zip(rows.scene, rows.effect, rows.variant)))
    effect_order = {name: i for i, name in enumerate(EFFECTS)}
    keys.sort(key=lambda k: (k[0], effect_order.get(k[1], 99), k[2] != "seed", k[2]))
    out = []
    for scene, effect, variant in keys:
        metric = EFFECTS[effect].primary_metric
        chosen = frames[(frames.scene == scene) & (frames.effect == effect)
                        & (frames.variant == variant) & (frames.metric == metric)]
        failed_frames = missing is not None and bool(
            ((missing.scene == scene) & (missing.effect == effect) & (missing.variant == variant)
             & (missing.parameter == TIME_KEY)).any())
        if chosen.empty:
            still = [FAILED_MARK if failed_frames else "n/a", "", ""]
        else:
            mean, floor = float(chosen.score.mean()), float(chosen.noise_floor.mean())
            still = [format_score(mean, flags.resolved(metric, mean, floor)),
                     format_number(floor),
                     f"{int(chosen.resolved.sum())}/{len(chosen)}"
                     + (f" ({FAILED_MARK}: some)" if failed_frames else "")]
        row = temporal[(temporal.scene == scene) & (temporal.effect == effect)
                       & (temporal.variant == variant)]
        if row.empty:
            failed = missing is not None and bool(
                ((missing.scene == scene) & (missing.effect == effect)
                 & (missing.variant == variant) & (missing.parameter == ANIMATION)).any())
            flicker = [FAILED_MARK if failed else "n/a", "", ""]
        else:
            r = row.iloc[0]
            flicker = [format_score(r.score, bool(r.resolved), bool(r.worse_than_seed),
                                    low=r.ci_low, high=r.ci_high),
                       format_floor(r.noise_floor, r.noise_floor_ci_low, r.noise_floor_ci_high,
                                    bool(r.noise_floor_exact)),
                       format_score(r.debiased_score, True, low=r.debiased_ci_low,
                                    high=r.debiased_ci_high)]
        video = [] if videos is None else _video_cells(videos[
            (videos.scene == scene) & (videos.effect == effect) & (videos.variant == variant)],
            missing is not None and bool(
                ((missing.scene == scene) & (missing.effect == effect)
                 & (missing.variant == variant) & (missing.metric == JOD)).any()))
        out.append([scene, effect, variant, metric_label(metric), *still, *flicker, *video])
    return out


def _video_cells(row: pd.DataFrame, failed: bool) -> list[str]:
    """The JOD and its floor (``n/a`` where the effect has no ``jod`` row, ``failed`` where a
    render it needs failed)."""
    if row.empty:
        return [FAILED_MARK if failed else "n/a", ""]
    r = row.iloc[0]
    return [format_score(r.score, bool(r.resolved), bool(r.worse_than_seed), low=r.ci_low,
                         high=r.ci_high),
            format_floor(r.noise_floor, r.noise_floor_ci_low, r.noise_floor_ci_high,
                         bool(r.noise_floor_exact))]


def _note(rows: list[list[str]], header: list[str]) -> str:
    failed = any(FAILED_MARK in cell for row in rows for cell in row)
    return (NOTE + (f" {VIDEO_NOTE}" if len(header) > len(HEADER) else "")
            + (f" {FAILED_NOTE}" if failed else ""))


def to_markdown(rows: list[list[str]], header: list[str] = HEADER) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + f"\n\n{_note(rows, header)}\n"


def to_latex(rows: list[list[str]], header: list[str] = HEADER) -> str:
    body = [r"\begin{tabular}{llll" + "r" * (len(header) - 4) + "}", r"\toprule",
            " & ".join(latex_cell(h) for h in header) + r" \\", r"\midrule"]
    body += [" & ".join(latex_cell(cell) for cell in row) + r" \\" for row in rows]
    body += [r"\bottomrule", r"\end{tabular}"]
    return (f"% {_note(rows, header)}\n% Needs \\usepackage{{booktabs}}.\n"
            + "\n".join(body) + "\n")
