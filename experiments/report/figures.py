"""Paper figures from a study's results and cached renders (never re-renders anything).

Written to ``OUT/figures/``, each as PDF (TrueType fonts embedded, ``pdf.fonttype`` 42) and PNG:

- ``crops_<effect>``: per scene a row real-time | reference | error map with a colour bar
  (and the best preset's image where the study measured it),
  cropped to the effect's mask, from the baseline ``seed`` renders;
- ``sweep_<parameter>``: every metric of every swept effect against the swept value, one line
  per scene and variant, with the noise-floor band (the region a score cannot be told from the
  reference's own seed-to-seed noise); acne and peter-panning on one panel
  (``experiments.report.sweep_figures``);
- ``summary.md`` and ``summary.tex``: the long summary table, every metric (for an appendix;
  ``experiments.report.tables``);
- ``paper.md`` and ``paper.tex``: the paper table, one row per scene and configuration, one
  column per effect's primary metric with its noise floor (``experiments.report.paper_table``);
- ``animation_<effect>``, ``animation.md|tex``: every metric of every animated effect against
  time with the noise band, and the still-frame score beside the temporal (flicker) score, when
  the study has an ``[animation]`` (``experiments.report.animation_figures``; its rows are left
  out of the sweep figures);
- ``population_*``, ``population.md|tex``, ``largest_source.md|tex``, ``sensitivity.md|tex``:
  statistics over a population of random scenes, when the study drew one
  (``OUT/population_summary.parquet``; ``experiments.report.population_figures``).

Cells and points that a failed render left out (``study.json``'s ``failures``,
``experiments.runs.failures``) read ``failed`` in every table and are named in a note on the
figures, which show everything else.

Example::

    >>> paths = make_figures("results/smoke")
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from experiments.measure.effects import EFFECTS, load_buffers
from experiments.report.animation_figures import animation_figures, without_animation
from experiments.report.budget_figures import budget_figures
from experiments.report.figure_files import print_style, save_figure
from experiments.report.paper_table import paper_cells, to_paper_latex, to_paper_markdown
from experiments.report.population_figures import population_figures
from experiments.report.population_table import SUMMARY as POPULATION_SUMMARY
from experiments.report.sweep_figures import sweep_figure
from experiments.report.tables import summary_table, to_latex, to_markdown
from experiments.runs.failures import missing_budgets, missing_cells, study_failures
from experiments.study.plan import PRESET_LABEL
from experiments.study.results import read_results
from experiments.study.tuning import read_tuning_summary
from scene.errors import UserError
from scene.files import read_json, write_text
from scene.images import tonemap

CROP_MARGIN = 4  # pixels around the mask's bounding box
BEST_VARIANT = PRESET_LABEL + "best"  # the rows of the best preset, if the study measured it


def make_figures(out_dir) -> list[Path]:
    """Every figure and table of the study in ``out_dir``; returns the written paths."""
    print_style()
    import matplotlib.pyplot as plt  # heavy: only when figures are drawn

    try:
        return _make_figures(Path(out_dir))
    finally:  # a figure that a failure left open would stay in memory until the process ends
        plt.close("all")


def _make_figures(out_dir: Path) -> list[Path]:
    table = read_results(out_dir)
    cache_dir = study_cache_dir(out_dir)
    failures = study_failures(out_dir)
    missing = missing_cells(failures)
    figures_dir = out_dir / "figures"
    figures_dir.mkdir(parents=True, exist_ok=True)
    written = []
    summary = summary_table(table, read_tuning_summary(out_dir), missing)  # seed_tuned notes
    cells = paper_cells(table, missing)
    for name, text in (("summary.md", to_markdown(summary)), ("summary.tex", to_latex(summary)),
                       ("paper.md", to_paper_markdown(cells)),
                       ("paper.tex", to_paper_latex(cells))):
        write_text(figures_dir / name, text)
        written.append(figures_dir / name)
    for effect in [e for e in EFFECTS if e in set(table.effect)]:
        figure = crops_figure(table, effect, cache_dir, missing)
        if figure is not None:
            written += save_figure(figure, figures_dir / f"crops_{effect}")
    swept, swept_missing = without_animation(table, missing)
    for parameter in sorted(p for p in set(swept.parameter) | set(swept_missing.parameter)
                            if p):
        written += save_figure(sweep_figure(swept, parameter, swept_missing),
                               figures_dir / f"sweep_{_slug(parameter)}")
    written += animation_figures(table, figures_dir, missing)
    written += budget_figures(out_dir, figures_dir, missing_budgets(failures))
    if (out_dir / POPULATION_SUMMARY).is_file():
        written += population_figures(out_dir, figures_dir)
    return written


def study_cache_dir(out_dir: Path) -> Path:
    """The render cache a study's results were computed from (``study.json``'s cache_dir)."""
    info = out_dir / "study.json"
    if not info.is_file():
        raise UserError(f"{out_dir}: not a study output directory (no study.json)")
    cache_dir = read_json(info).get("cache_dir") if isinstance(read_json(info), dict) else None
    if not isinstance(cache_dir, str):
        raise UserError(f"{info}: cache_dir: missing (rerun `waterbench study run`)")
    return Path(cache_dir)


def _slug(text: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in text)


def crop_box(mask: np.ndarray | None, shape, margin: int = CROP_MARGIN) -> tuple[slice, slice]:
    """Rows and columns of the mask's bounding box, grown by ``margin`` (all if empty)."""
    if mask is None or not mask.any():
        return slice(0, shape[0]), slice(0, shape[1])
    rows, cols = np.nonzero(mask)
    return (slice(max(rows.min() - margin, 0), min(rows.max() + margin + 1, shape[0])),
            slice(max(cols.min() - margin, 0), min(cols.max() + margin + 1, shape[1])))


def display_and_error(effect_name: str, test: dict, reference: dict):
    """(test image, reference image, error map, error label) for display, masked."""
    effect = EFFECTS[effect_name]
    buffer = effect.buffer
    a, b = np.asarray(test[buffer], np.float64), np.asarray(reference[buffer], np.float64)
    mask = None
    if effect.mask is not None:
        mask = (test[effect.mask] > 0.5) & (reference[effect.mask] > 0.5)
    if effect.kind == "geometry":
        error, label = np.linalg.norm(a - b, axis=-1), "position error (m)"
        a, b = _normal_display(test["normal"]), _normal_display(reference["normal"])
    elif effect.kind == "image":
        a, b = tonemap(a), tonemap(b)
        error, label = np.abs(a - b).mean(-1), "|tone-mapped difference|"
    else:
        error, label = np.abs(a - b), "absolute error"
        if error.ndim == 3:
            error = error.mean(-1)
        a, b = np.clip(a / effect.value_range, 0, 1), np.clip(b / effect.value_range, 0, 1)
    if mask is not None:
        error = np.where(mask, error, np.nan)
    return a, b, error, label, mask


def _normal_display(normal) -> np.ndarray:
    return np.clip(0.5 * (np.asarray(normal, np.float64) + 1.0), 0.0, 1.0)


def crops_figure(table: pd.DataFrame, effect_name: str, cache_dir: Path,
                 missing: pd.DataFrame | None = None):
    """Per scene: seed | reference | error map, and a fourth column with the best preset's
    image where the study measured it (``presets = ["best"]``); the scenes and best-preset
    images that a failed render left out (``missing``) are named in a note."""
    import matplotlib.pyplot as plt

    rows = _baseline_rows(table, effect_name, "seed", cache_dir)
    if not rows:
        return None
    best = {r.scene: r for r in _baseline_rows(table, effect_name, BEST_VARIANT, cache_dir)}
    effect = EFFECTS[effect_name]
    stems = {effect.buffer} | ({effect.mask} if effect.mask else set())
    if effect.kind == "geometry":
        stems |= {"normal"}
    # Every buffer is read before the figure exists, so that a damaged render leaves no
    # figure open behind its error.
    loaded = []
    for row in rows:
        test = load_buffers(cache_dir / f"realtime-{row.realtime_hash}", stems)
        reference = load_buffers(cache_dir / f"reference-{row.reference_hash}", stems)
        improved = None
        if row.scene in best:
            improved = load_buffers(cache_dir / f"realtime-{best[row.scene].realtime_hash}", stems)
        loaded.append((row, test, reference, improved))
    columns = 4 if best else 3
    figure, axes = plt.subplots(len(rows), columns, figsize=(2.35 * columns, 2.4 * len(rows)),
                                squeeze=False)
    for i, (row, test, reference, improved) in enumerate(loaded):
        a, b, error, label, mask = display_and_error(effect_name, test, reference)
        ys, xs = crop_box(mask, error.shape)
        panels = [(axes[i, 0], a, "real-time seed"), (axes[i, 1], b, "reference")]
        if improved is not None:
            other = best[row.scene]
            shown_best = display_and_error(effect_name, improved, reference)[0]
            panels.append((axes[i, 3], shown_best,
                           f"best preset ({other.metric} {other.score:.3g})"))
        for ax, image, title in panels:
            ax.imshow(image[ys, xs], cmap="gray" if image.ndim == 2 else None, vmin=0, vmax=1,
                      interpolation="nearest")
            ax.set_title(f"{row.scene}: {title}")
        shown = axes[i, 2].imshow(error[ys, xs], cmap="magma", interpolation="nearest")
        axes[i, 2].set_title(f"seed error ({row.metric} {row.score:.3g})")
        figure.colorbar(shown, ax=axes[i, 2], label=label, fraction=0.046, pad=0.04)
        for ax in axes[i]:
            ax.set_xticks([])
            ax.set_yticks([])
    note = _failed_note(missing, effect_name)
    if note:
        figure.suptitle(note, fontsize=6, color="tab:red")
    figure.tight_layout()
    return figure


def _failed_note(missing: pd.DataFrame | None, effect_name: str) -> str:
    """Which baseline images of ``effect_name`` a failed render left out, in words."""
    if missing is None or missing.empty:
        return ""
    gone = missing[(missing.effect == effect_name) & (missing.parameter == "")
                   & missing.variant.isin(["seed", BEST_VARIANT])]
    if gone.empty:
        return ""
    names = [f"{scene} {'seed' if variant == 'seed' else 'best preset'}"
             for scene, variant in dict.fromkeys(zip(gone.scene, gone.variant))]
    return f"not shown, a render failed: {', '.join(names)} (failures.csv)"


def _baseline_rows(table: pd.DataFrame, effect_name: str, variant: str, cache_dir: Path):
    """One row per scene of ``variant``'s baseline scores (the effect's primary metric where
    measured) whose real-time and reference renders are in the cache."""
    chosen = table[(table.effect == effect_name) & (table.parameter == "")
                   & (table.variant == variant)]
    primary = chosen[chosen.metric == EFFECTS[effect_name].primary_metric]
    rows = (primary if not primary.empty else chosen).drop_duplicates("scene")
    return [r for r in rows.itertuples()
            if (cache_dir / f"realtime-{r.realtime_hash}").is_dir()
            and (cache_dir / f"reference-{r.reference_hash}").is_dir()]

