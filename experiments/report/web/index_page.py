"""The report's index: the paper table and the error budget as HTML, each cell a link.

``paper_table_html(cells, pages)`` draws the paper table (``experiments.report.paper_table``:
one row per scene and configuration, one column per effect's primary metric) with the same
cell text as ``paper.md``; each cell links to the comparison page of its scene and effect,
opened at its configuration's image, and carries the raw numbers it shows (``data-score``,
``data-floor``, ``data-metric``, ``data-variant``) so that a test can hold them to
``results.csv``. ``budget_html(budget, pages)`` draws each scene's error budget
(``experiments.report.budget_figures.scene_rows``: upgrades, the seed's oracle rows, best's)
under the largest-source sentences of the seed and of best, with a link to the scene's budget
page.
``pages`` maps a (scene, effect) pair, or (scene, "budget"), to the page's file name; a cell
without a page (its renders are not in the cache) is plain text.

Example::

    >>> pages = {("pool", "composite"): "pool--composite.html"}
    >>> html = paper_table_html(paper_cells(results), pages)
"""

from __future__ import annotations

import math
from html import escape
from urllib.parse import quote

import pandas as pd

from experiments.report.budget_figures import COLUMNS as BUDGET_COLUMNS
from experiments.report.budget_figures import NOTE as BUDGET_NOTE
from experiments.report.budget_figures import largest_sources, scene_rows
from experiments.report.paper_table import caption, direction_arrow, grid_rows
from experiments.report.tables import format_floor, format_score, metric_label
from experiments.runs.failures import FAILED_MARK

PAGES_FOLDER = "pages"


def page_link(name: str, image: str = "") -> str:
    """The href of a comparison page from the report's root, at ``image`` (a toolbar label)."""
    return f"{PAGES_FOLDER}/{quote(name, safe='=')}" + (f"#image={quote(image)}" if image else "")


def _number(value) -> str:
    """A raw number as an attribute: Python's repr of the float, so it reads back exactly."""
    value = float(value)
    return "nan" if math.isnan(value) else repr(value)


def paper_cell_html(row, pages: dict) -> str:
    """One ``<td>`` of the paper table for a row of ``paper_cells``."""
    if bool(getattr(row, "failed", False)):
        return f'<td class="failed">{FAILED_MARK}</td>'
    text = format_score(row.score, row.resolved, row.worse, False, row.ci_low, row.ci_high)
    floor = format_floor(row.noise_floor, row.noise_floor_ci_low, row.noise_floor_ci_high,
                         bool(row.noise_floor_exact))
    page = pages.get((row.scene, row.effect))
    shown = escape(text)
    if page:
        shown = f'<a href="{escape(page_link(page, row.variant))}">{shown}</a>'
    attributes = (f'data-scene="{escape(row.scene)}" data-effect="{escape(row.effect)}" '
                  f'data-variant="{escape(row.variant)}" data-metric="{escape(row.metric)}" '
                  f'data-score="{_number(row.score)}" data-floor="{_number(row.noise_floor)}"')
    floor = f'<span class="floor">({escape(floor)})</span>'
    return f'<td class="score" {attributes}>{shown} {floor}</td>'


def paper_table_html(cells: pd.DataFrame, pages: dict) -> str:
    """The paper table (``<table id="paper-table">``) with its caption."""
    if cells.empty:
        return "<p>The study has no baseline scores.</p>"
    effects, rows = grid_rows(cells, lambda r: r)  # each cell: a row of cells, or "-"
    metrics = dict(zip(cells.effect, cells.metric))
    header = "".join(f"<th>{escape(e)}<br><small>{escape(metric_label(metrics[e]))} "
                     f"{direction_arrow(metrics[e], False)}</small></th>" for e in effects)
    lines = ['<table id="paper-table" class="numbers">',
             f"<caption>{escape(caption(cells))}</caption>",
             f"<thead><tr><th>scene</th><th>configuration</th>{header}</tr></thead><tbody>"]
    for scene, configuration, *found in rows:
        tds = [paper_cell_html(r, pages) if not isinstance(r, str) else
               f'<td class="empty">{escape(r)}</td>' for r in found]
        lines.append(f"<tr><th>{escape(scene)}</th><td>{escape(configuration)}</td>"
                     + "".join(tds) + "</tr>")
    lines.append("</tbody></table>")
    return "\n".join(lines)


def budget_html(budget: pd.DataFrame | None, pages: dict) -> str:
    """Each scene's error budget (``<table class="budget">``), or an empty string."""
    if budget is None or budget.empty:
        return ""
    parts = []
    for scene in sorted(set(budget.scene)):
        page = pages.get((scene, "budget"))
        title = escape(scene)
        if page:
            title = f'<a href="{escape(page_link(page))}">{title}</a>'
        header = "".join(f"<th>{escape(label)}</th>" for _, label in BUDGET_COLUMNS)
        parts.append(f"<h3>{title}</h3>")
        parts += [f"<p>{escape(sentence)}</p>" for sentence in largest_sources(budget, scene)]
        parts += [f'<table class="numbers budget" data-scene="{escape(scene)}">',
                  f"<thead><tr><th>configuration</th>{header}<th>ms</th><th>x seed</th>"
                  "</tr></thead><tbody>"]
        for row in scene_rows(budget, scene):
            name = escape(row["configuration"])
            if page and row["kind"] != "floor":
                name = f'<a href="{escape(page_link(page, row["configuration"]))}">{name}</a>'
            cells = "".join(f"<td>{escape(row[m])}</td>" for m, _ in BUDGET_COLUMNS)
            parts.append(f'<tr data-configuration="{escape(row["configuration"])}">'
                         f"<td>{name}</td>{cells}<td>{row['ms']}</td><td>{row['ratio']}</td></tr>")
        parts.append("</tbody></table>")
    parts.append(f'<p class="note">{escape(BUDGET_NOTE)}</p>')
    return "\n".join(parts)


def pages_list_html(groups: dict[str, list[tuple[str, str]]]) -> str:
    """Every comparison page, grouped (by scene or sweep): ``{group: [(title, page)]}``."""
    parts = ['<div class="page-list">']
    for group, pages in groups.items():
        links = " · ".join(f'<a href="{escape(page_link(page))}">{escape(title)}</a>'
                           for title, page in pages)
        parts.append(f"<p><strong>{escape(group)}</strong>: {links}</p>")
    parts.append("</div>")
    return "\n".join(parts)
