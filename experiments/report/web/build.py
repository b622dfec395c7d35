"""``build_report``: a study's supplemental web report, a folder that opens from ``file://``.

From the results, the budget, the population tables and the cached renders of a study output
directory (never re-rendering anything), it writes ``OUT/report/``:

- ``index.html``: the paper table and the error budget, every cell a link to its comparison,
  then every comparison page by scene, the sweeps and the population;
- ``pages/<scene>--<effect>[--<parameter>=<value>].html`` and ``pages/<scene>--budget.html``:
  one comparison each (``catalogue``), its images, error maps and scores (``manifest``);
- ``sweeps/<parameter>.html``: the sweep's figure as SVG, every point a link, and its points;
- ``population.html`` (when the study drew a population): the score against each drawn
  parameter, every point a link to that scene's comparison;
- ``data/``: the arrays and render settings the pages load (``data_folder``), each once;
- ``assets/`` (this package's ``static/``) and ``vendor/`` (the npm components, ``vendor``).

The folder is written as ``OUT/report.part`` and moved into place at the end, so that an
interrupted build leaves the previous report whole. A comparison whose renders cannot be read
is left out and named on the index (``ReportSummary.skipped``); the others are still built.

Example::

    >>> summary = build_report("results/default")
    >>> summary.pages, summary.size_bytes
"""

from __future__ import annotations

import shutil
import time
from dataclasses import dataclass, field
from html import escape
from pathlib import Path

from experiments.report.figures import study_cache_dir
from experiments.report.paper_table import paper_cells
from experiments.report.population_table import read_population_tables
from experiments.report.web.catalogue import (
    Comparison,
    budget_comparisons,
    comparisons,
    slug,
)
from experiments.report.web.data_folder import DataFolder, RenderReader
from experiments.report.web.index_page import (
    PAGES_FOLDER,
    budget_html,
    page_link,
    pages_list_html,
    paper_table_html,
)
from experiments.report.web.linked_figures import points_table_html, population_svgs, sweep_svg
from experiments.report.web.manifest import UNREADABLE, comparison_manifest
from experiments.report.web.page_html import comparison_html, document_html
from experiments.report.web.vendor import copy_vendor, vendor_sources
from experiments.runs.failures import missing_cells, study_failures
from experiments.study.budget import read_budget
from experiments.study.results import read_results
from scene.files import read_json, write_text

STATIC = Path(__file__).resolve().parent / "static"
SWEEPS_FOLDER = "sweeps"
POPULATION_PAGE = "population.html"


@dataclass
class ReportSummary:
    path: Path  # the report folder; open path / "index.html"
    pages: int  # comparison pages written
    size_bytes: int  # every file of the report
    seconds: float
    skipped: list[str] = field(default_factory=list)  # comparisons left out, with why


def build_report(out_dir, report_dir=None) -> ReportSummary:
    """Write the report of the study in ``out_dir`` to ``report_dir`` (``OUT/report``)."""
    started = time.perf_counter()
    out_dir = Path(out_dir)
    target = Path(report_dir) if report_dir is not None else out_dir / "report"
    vendor_sources()  # the missing components are named before anything is written
    results = read_results(out_dir)
    cache_dir = study_cache_dir(out_dir)
    info = read_json(out_dir / "study.json")
    study = str(info.get("name", out_dir.name)) if isinstance(info, dict) else out_dir.name
    work = target.with_name(target.name + ".part")
    shutil.rmtree(work, ignore_errors=True)
    copy_vendor(work)
    shutil.copytree(STATIC, work / "assets")

    missing = missing_cells(study_failures(out_dir))
    budget = read_budget(out_dir)
    found = comparisons(results, cache_dir) + budget_comparisons(budget, cache_dir)
    reader, data = RenderReader(cache_dir), DataFolder(work)
    written, skipped = [], []
    for comparison in found:
        try:
            manifest = comparison_manifest(comparison, reader, data)
        except UNREADABLE as error:
            skipped.append(f"{comparison.title}: {error}")
            continue
        skipped += [f"{comparison.title}: {line}" for line in manifest["unreadable"]]
        html = comparison_html(study, manifest, _navigation(comparison, found))
        write_text(work / PAGES_FOLDER / comparison.page_name, html)
        written.append(comparison)

    pages = {_page_key(c): c.page_name for c in written}
    sweeps = sorted({c.parameter for c in written if c.parameter})
    for parameter in sweeps:
        write_text(work / SWEEPS_FOLDER / f"{slug(parameter)}.html",
                   _sweep_page(study, results, parameter, missing, pages))
    tables = read_population_tables(out_dir)
    if tables is not None and tables.population is not None:
        write_text(work / POPULATION_PAGE, _population_page(study, tables, pages))
    write_text(work / "index.html",
               _index_page(study, results, missing, budget, pages, written, sweeps,
                           tables is not None and tables.population is not None, skipped))
    if target.exists():
        old = target.with_name(target.name + ".old")
        shutil.rmtree(old, ignore_errors=True)
        target.rename(old)
        work.rename(target)
        shutil.rmtree(old, ignore_errors=True)
    else:
        target.parent.mkdir(parents=True, exist_ok=True)
        work.rename(target)
    size = sum(p.stat().st_size for p in target.rglob("*") if p.is_file())
    return ReportSummary(target, len(written), size, time.perf_counter() - started, skipped)


def _page_key(comparison: Comparison) -> tuple:
    if comparison.budget:
        return (comparison.scene, "budget")
    if comparison.parameter:
        return (comparison.scene, comparison.effect, comparison.parameter, comparison.value)
    return (comparison.scene, comparison.effect)


def _navigation(comparison: Comparison, found: list[Comparison]) -> str:
    """Links to the same scene's other comparisons at its own settings, and to the sweep."""
    links = []
    for other in found:
        if other.scene == comparison.scene and not other.parameter and other is not comparison:
            label = "budget" if other.budget else other.effect
            links.append(f'<a href="{escape(other.page_name)}">{escape(label)}</a>')
    if comparison.parameter:
        links.append(f'<a href="../{SWEEPS_FOLDER}/{escape(slug(comparison.parameter))}.html">'
                     f"sweep of {escape(comparison.parameter)}</a>")
    return (f' · {escape(comparison.scene)}: ' + " · ".join(links)) if links else ""


def _sweep_page(study, results, parameter, missing, pages) -> str:
    def link(scene, effect, variant, value):
        page = pages.get((scene, effect, parameter, str(value)))
        return f"../{page_link(page, variant)}" if page else None

    rows = results[results.parameter == parameter]
    svg = sweep_svg(results, parameter, missing, link)
    table = points_table_html(rows, lambda r: link(r.scene, r.effect, r.variant, r.value),
                              ["scene", "effect", "variant", "value"])
    body = (f"<p>Every point of the figure links to its comparison; the table lists the same "
            f"points.</p>\n<figure>{svg}</figure>\n{table}")
    return document_html(study, f"sweep of {parameter}", body, root="..")


def _population_page(study, tables, pages) -> str:
    def link(scene, effect, variant):
        page = pages.get((scene, effect))
        return page_link(page, variant) if page else None

    parts = [f"<p>{tables.population.scene.nunique()} scenes drawn. Every point links to the "
             f"comparison of its scene and effect.</p>"]
    for effect, drawn in population_svgs(tables, link):
        parts.append(f"<h2>{escape(effect)}</h2>")
        parts.append(f"<figure>{drawn}</figure>" if drawn.startswith("<svg")
                     else f"<p>Not drawn: {escape(drawn)}.</p>")
    return document_html(study, "population", "\n".join(parts))


def _index_page(study, results, missing, budget, pages, written, sweeps, population,
                skipped) -> str:
    parts = ["<h2>Paper table</h2>", paper_table_html(paper_cells(results, missing), pages)]
    budget_part = budget_html(budget, pages)
    if budget_part:
        parts += ["<h2>Error budget of the composite</h2>", budget_part]
    by_scene: dict[str, list] = {}
    for comparison in written:
        if not comparison.parameter:
            label = "budget" if comparison.budget else comparison.effect
            by_scene.setdefault(comparison.scene, []).append((label, comparison.page_name))
    parts += ["<h2>Every comparison</h2>", pages_list_html(by_scene)]
    if sweeps:
        parts.append("<h2>Sweeps</h2><ul>" + "".join(
            f'<li><a href="{SWEEPS_FOLDER}/{escape(slug(p))}.html">{escape(p)}</a></li>'
            for p in sweeps) + "</ul>")
    if population:
        parts.append(f'<h2>Population</h2><p><a href="{POPULATION_PAGE}">the score against '
                     f"each drawn parameter</a></p>")
    if skipped:
        parts.append('<h2>Not shown</h2><ul class="skipped">' + "".join(
            f"<li>{escape(s)}</li>" for s in skipped) + "</ul>")
    return document_html(study, f"{study}: supplemental material", "\n".join(parts))

