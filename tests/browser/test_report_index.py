"""The report's index, sweep page and links in a real browser, from ``file://``: the numbers
the reader sees are ``results.csv``'s, every link opens a file of the report, and a cell
opens its comparison at its own configuration's image."""

from pathlib import Path
from urllib.parse import unquote, urlparse

import pandas as pd
import pytest

from experiments.report.tables import format_score, interval_columns

pytestmark = pytest.mark.browser

CELLS_JS = """tds => tds.map(td => ({...td.dataset,
    text: td.querySelector("a") ? td.querySelector("a").textContent : "",
    href: td.querySelector("a") ? td.querySelector("a").href : ""}))"""
LINKS_JS = "anchors => anchors.map(a => a.href || a.getAttribute('xlink:href'))"


def file_of(url: str) -> Path:
    parsed = urlparse(url)
    assert parsed.scheme == "file", url
    return Path(unquote(parsed.path))


def results_csv(out: Path) -> pd.DataFrame:
    table = pd.read_csv(out / "results.csv")
    table["parameter"] = table.parameter.fillna("")
    return interval_columns(table)


def test_the_index_shows_the_numbers_of_results_csv(open_page, report_study):
    out, report = report_study
    page = open_page(report.path / "index.html")
    cells = page.eval_on_selector_all("#paper-table td.score", CELLS_JS)
    table = results_csv(out)
    baseline = table[table.parameter == ""].set_index(["scene", "effect", "variant", "metric"])
    assert len(cells) == 20
    for cell in cells:
        row = baseline.loc[(cell["scene"], cell["effect"], cell["variant"], cell["metric"])]
        assert float(cell["score"]) == pytest.approx(row.score, rel=1e-12, abs=0)
        assert float(cell["floor"]) == pytest.approx(row.noise_floor, rel=1e-12, abs=0)
        assert cell["text"] == format_score(row.score, bool(row.resolved),
                                            bool(row.worse_than_seed), False, row.ci_low,
                                            row.ci_high)
    budget = page.locator("table.budget tr[data-configuration]")
    assert budget.count() == len(pd.read_csv(out / "budget.csv").configuration.unique()) + 1


def test_every_link_of_the_index_and_the_sweep_opens_a_report_file(open_page, report_study):
    _, report = report_study
    page = open_page(report.path / "index.html")
    links = page.eval_on_selector_all("a", LINKS_JS)
    assert len(links) > 40
    for link in links:
        assert file_of(link).is_file(), link
        assert report.path in file_of(link).parents, link
    sweep = [link for link in links if "/sweeps/" in link]
    assert len(set(sweep)) == 1
    page = open_page(file_of(sweep[0]))
    points = page.eval_on_selector_all("svg a", "anchors => anchors.map(a => "
                                       "new URL(a.getAttribute('xlink:href') || "
                                       "a.getAttribute('href'), location.href).href)")
    assert points, "the sweep figure's points carry no links"
    for link in points:
        assert file_of(link).is_file(), link


def test_a_paper_table_cell_opens_its_comparison_at_its_image(open_page, report_study):
    _, report = report_study
    page = open_page(report.path / "index.html")
    cell = page.locator('#paper-table td[data-effect="composite"][data-variant="preset:best"] a')
    cell.click()
    page.wait_for_function("() => document.body.dataset.ready === 'true'")
    assert page.url.endswith("pages/pool--composite.html#image=preset%3Abest")
    shown = page.evaluate("() => report.current")
    labels = page.evaluate("() => JSON.parse(document.getElementById('manifest').textContent)"
                           ".images.map(image => image.label)")
    assert labels[shown] == "preset:best" and shown > 0
