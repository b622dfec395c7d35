"""The video (JOD) rows of an animation: one per image effect and variant, beside the flicker
rows, computed where ColorVideoVDP runs and added later without recomputing anything else
when it is installed after a run; where it does not run, ``study run`` says so in one line
and writes no such rows. On the known render directories of ``animation_fixtures``."""

from __future__ import annotations

import math

import pytest

from experiments.measure import video_metric
from experiments.measure.temporal import FLICKER
from experiments.measure.video_metric import JOD
from experiments.report.animation_figures import animation_figures
from experiments.study import runner
from experiments.study.plan import TemporalEvaluation, make_plan
from experiments.study.results import read_results
from experiments.study.study_file import load_study, study_from_dict
from tests.experiments.animation_fixtures import ANIMATED, FPS, fill_animated_cache
from tests.experiments.study_fixtures import VARIANTS

UNUSABLE = video_metric.video_metric_unusable()
needs_cvvdp = pytest.mark.skipif(UNUSABLE is not None, reason=UNUSABLE or "")
REASON = UNUSABLE or "ColorVideoVDP cannot run: made unusable by the test"
ANIMATION = {"seconds": 0.5, "fps": FPS, "effects": ["fresnel", "composite"]}
VIDEO_STUDY = {**ANIMATED, "effects": ["fresnel", "composite"], "animation": ANIMATION}
STUDY_FILE = f"""name = "video"
scenes = ["pool"]
effects = ["fresnel", "composite"]
size = [48, 40]
quality = "preview"
seeds = [0, 1, 2]
[variants]
fresnel = ["seed", "schlick"]
[animation]
seconds = 0.5
fps = {FPS}
effects = ["fresnel", "composite"]
"""


def _row(markdown: str, start: str) -> list[str]:
    line = next(line for line in markdown.splitlines() if line.startswith(start))
    return [cell.strip() for cell in line.strip("|").split("|")]


def _without_cvvdp(monkeypatch) -> None:
    monkeypatch.setattr(video_metric, "video_metric_unusable", lambda: REASON)


@needs_cvvdp
def test_the_jod_rows_join_an_animation_once_cvvdp_runs(tmp_path, monkeypatch):
    study = study_from_dict(dict(VIDEO_STUDY), "video.toml", known_variants=VARIANTS)
    out = tmp_path / "out"
    with monkeypatch.context() as patch:  # a first run without the extra
        _without_cvvdp(patch)
        plan = make_plan(study, VARIANTS)
        fill_animated_cache(plan, out / "renders")
        first = runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    assert JOD not in set(first.table.metric)
    videos = [e for e in make_plan(study, VARIANTS).evaluations
              if isinstance(e, TemporalEvaluation) and JOD in e.metrics]
    assert [(e.effect, e.variant) for e in videos] == [("composite", "seed")]  # images only
    second = runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    assert second.renders_done == 0 and second.evaluations_done == 1  # only the JOD
    jod = second.table[second.table.metric == JOD]
    assert len(jod) == 1
    row = jod.iloc[0]
    flicker = second.table[(second.table.metric == FLICKER)
                           & (second.table.effect == "composite")].iloc[0]
    assert (row.parameter, row.value) == (flicker.parameter, flicker.value) == (
        "animation", "scene+0.5s@8fps")
    assert math.isnan(row.time) and row.seeds == 3 and len(row.seed_scores.split()) == 3
    assert row.higher_is_better and row.realtime_hash == ""
    assert row.ci_low <= row.score <= row.ci_high < row.noise_floor_ci_low
    assert row.noise_floor <= 10.0 and not row.noise_floor_exact
    assert row.resolved  # the seed's bias and flicker lie beyond the reference's noise
    assert math.isnan(row.debiased_score) and not row.worse_than_seed

    animation_figures(read_results(out), out / "figures")
    markdown = (out / "figures" / "animation.md").read_text()
    assert "| JOD | JOD floor |" in markdown
    composite = _row(markdown, "| pool | composite | seed |")
    assert composite[10].startswith(f"{row.score:.3f}") and "*" not in composite[10]
    assert _row(markdown, "| pool | fresnel | seed |")[10] == "n/a"  # a scalar map


def test_without_cvvdp_study_run_says_so_in_one_line(tmp_path, capsys, monkeypatch):
    from waterbench.cli import main

    _without_cvvdp(monkeypatch)
    path = tmp_path / "video.toml"
    path.write_text(STUDY_FILE)
    out = tmp_path / "out"
    known = runner.known_variants()
    fill_animated_cache(make_plan(load_study(path, known), known), out / "renders")
    assert main(["study", "run", str(path), "--out", str(out), "--no-progress"]) == 0
    printed = capsys.readouterr().out.splitlines()
    said = [line for line in printed if "JOD" in line]
    assert said == [f"the JOD rows of composite are left out: {REASON}"]
    table = read_results(out)
    assert JOD not in set(table.metric) and (table.metric == FLICKER).sum() == 3
