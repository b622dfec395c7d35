"""The animation's figures and its still-versus-temporal table, from a tiny animated study on
known render directories (``animation_fixtures``); a failed frame shows as ``failed``."""

from __future__ import annotations

import functools

import pandas as pd

from experiments.report.animation_figures import without_animation
from experiments.report.figures import make_figures
from experiments.runs import executors
from experiments.study import runner
from experiments.study.plan import TemporalEvaluation, make_plan
from experiments.study.study_file import study_from_dict
from tests.experiments.animation_fixtures import ANIMATED, fill_animated_cache
from tests.experiments.counting_renderers import synthetic_execute_render
from tests.experiments.study_fixtures import VARIANTS


def _row(markdown: str, start: str) -> list[str]:
    line = next(line for line in markdown.splitlines() if line.startswith(start))
    return [cell.strip() for cell in line.strip("|").split("|")]


def _study():
    return study_from_dict(dict(ANIMATED), "animated.toml", known_variants=VARIANTS)


def test_figures_draw_each_metric_against_time_and_the_table(tmp_path):
    study = _study()
    plan = make_plan(study, VARIANTS)
    out = tmp_path / "out"
    fill_animated_cache(plan, out / "renders")
    runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    names = {path.name for path in make_figures(out)}
    assert {"animation_fresnel.png", "animation_fresnel.pdf", "animation.md",
            "animation.tex"} <= names
    assert not [n for n in names if n.startswith("sweep_")]  # frames are no sweep
    figures = out / "figures"
    assert (figures / "animation_fresnel.png").read_bytes()[:4] == b"\x89PNG"
    markdown = (figures / "animation.md").read_text()
    seed = _row(markdown, "| pool | fresnel | seed |")
    assert seed[3] == "MAE" and seed[4].startswith("0.0500") and seed[6] == "4/4"
    assert seed[7].startswith("0.020") and "*" not in seed[7]  # resolved flicker
    schlick = _row(markdown, "| pool | fresnel | schlick |")
    assert schlick[7].endswith("*")  # within the reference's frame-to-frame noise
    assert "caustics" not in markdown  # not animated
    latex = (figures / "animation.tex").read_text()
    assert r"\toprule" in latex and "pool & fresnel & schlick" in latex
    summary = (figures / "summary.md").read_text()
    assert "| pool | fresnel | seed |" in summary and "water.time" not in summary


def test_a_failed_frame_is_marked_failed_and_leaves_the_rest(tmp_path, monkeypatch):
    study = _study()
    plan = make_plan(study, VARIANTS)
    schlick = next(e for e in plan.evaluations
                   if isinstance(e, TemporalEvaluation) and e.variant == "schlick")
    failing = f"realtime-{schlick.frames[2].realtime}"
    monkeypatch.setattr(executors, "execute_render", functools.partial(
        synthetic_execute_render, log=str(tmp_path / "renders.log"), fail=(failing,)))
    out = tmp_path / "out"
    summary = runner.run_study(study, out, workers=0, show_progress=False, variants=VARIANTS)
    assert len(summary.failures) == 1
    make_figures(out)
    markdown = (out / "figures" / "animation.md").read_text()
    row = _row(markdown, "| pool | fresnel | schlick |")
    assert row[6].endswith("/3 (failed: some)")  # three of the four frames measured
    assert row[7] == "failed"
    assert not _row(markdown, "| pool | fresnel | seed |")[7].startswith("failed")
    assert "failures.csv" in markdown


def test_animation_rows_stay_out_of_the_sweeps():
    table = pd.DataFrame({"parameter": ["", "water.time", "animation", "realtime.x"],
                          "time": [float("nan"), 1.0, float("nan"), float("nan")]})
    missing = pd.DataFrame({"parameter": ["water.time", "realtime.x"]})
    rows, cells = without_animation(table, missing)
    assert list(rows.parameter) == ["", "realtime.x"] and list(cells.parameter) == ["realtime.x"]
    plain = table.iloc[[0, 3]].assign(parameter=["", "water.time"])  # a still sweep of time
    assert without_animation(plain, None)[0] is plain
