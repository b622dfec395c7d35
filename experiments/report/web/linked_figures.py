"""The study's sweep and population figures as inline SVG whose every point is a link.

The figures are the study's own (``experiments.report.sweep_figures.sweep_figure`` and
``experiments.report.population_figures.parameter_figure``), drawn with a ``link`` that gives
each point the URL of its comparison page; Matplotlib's SVG backend wraps each point in an
``<a>``. ``svg_of(figure)`` is the ``<svg>`` element (no XML prolog), sized by CSS to the page.
Beside each figure, ``points_table_html`` lists the same points as a table of links, for a
reader who wants the numbers.

Example::

    >>> svg = sweep_svg(results, "realtime.caustic_map_size", missing, link)
"""

from __future__ import annotations

import io
import re
from html import escape

import pandas as pd

from experiments.report.figure_files import print_style
from experiments.report.population_figures import parameter_figure
from experiments.report.population_table import primary_metrics
from experiments.report.sweep_figures import sweep_figure
from experiments.report.tables import format_score, metric_label

_PROLOG = re.compile(r"^.*?(?=<svg)", re.DOTALL)
_SIZE = re.compile(r'(<svg[^>]*?)\s(width|height)="[^"]*"')


def svg_of(figure) -> str:
    """The figure as an ``<svg>`` element that scales with its container; closes it."""
    import matplotlib.pyplot as plt

    buffer = io.StringIO()
    try:
        figure.savefig(buffer, format="svg")
    finally:
        plt.close(figure)
    text = _PROLOG.sub("", buffer.getvalue(), count=1)
    while _SIZE.search(text[: text.find(">") + 1]):  # the viewBox keeps its aspect
        text = _SIZE.sub(r"\1", text, count=1)
    return text.replace("<svg", '<svg class="figure"', 1)


def sweep_svg(results: pd.DataFrame, parameter: str, missing: pd.DataFrame | None,
              link) -> str:
    """The sweep figure of ``parameter``; ``link(scene, effect, variant, value)``."""
    print_style()
    return svg_of(sweep_figure(results, parameter, missing, link=link))


def population_svgs(tables, link) -> list[tuple[str, str]]:
    """(effect, SVG or the reason there is none) of the score against each drawn parameter,
    per effect on its primary metric; ``link(scene, effect, variant)``."""
    print_style()
    found = []
    for effect, metric in primary_metrics(tables.summary).items():
        drawn = parameter_figure(tables.population, tables.summary, effect, metric,
                                 link=lambda scene, variant, e=effect: link(scene, e, variant))
        found.append((effect, drawn if isinstance(drawn, str) else svg_of(drawn)))
    return found


def points_table_html(rows: pd.DataFrame, link, columns: list[str]) -> str:
    """A table of result rows (one per point), ``columns`` first, then the metric and its
    score; the score links to ``link(row)`` where that gives a URL."""
    head = "".join(f"<th>{escape(c)}</th>" for c in columns)
    lines = ['<table class="numbers points">',
             f"<thead><tr>{head}<th>metric</th><th>score</th></tr></thead><tbody>"]
    for row in rows.itertuples():
        score = escape(format_score(row.score, bool(row.resolved),
                                    bool(getattr(row, "worse_than_seed", False)), False,
                                    getattr(row, "ci_low", float("nan")),
                                    getattr(row, "ci_high", float("nan"))))
        href = link(row)
        if href:
            score = f'<a href="{escape(href)}">{score}</a>'
        cells = "".join(f"<td>{escape(str(getattr(row, c)))}</td>" for c in columns)
        lines.append(f"<tr>{cells}<td>{escape(metric_label(row.metric))}</td>"
                     f"<td>{score}</td></tr>")
    lines.append("</tbody></table>")
    return "\n".join(lines)
