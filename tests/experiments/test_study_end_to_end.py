"""The smoke study for real (both renderers), the regression thresholds, and a degraded knob.

The smoke study runs once per session through the command line; the other tests reuse its
output and its render cache (the reference ignores ``realtime.*`` knobs, so the degraded run
re-renders the real-time side only).
"""

import math
import shutil

import pytest

from experiments.measure import thresholds as th
from experiments.measure.effects import EFFECTS
from experiments.runs.cache import render_dir
from experiments.study.plan import make_plan
from experiments.study.results import read_results
from experiments.study.runner import known_variants, run_study
from experiments.study.study_file import load_study, study_from_dict
from waterbench.cli import main

pytestmark = [pytest.mark.gl, pytest.mark.mitsuba, pytest.mark.slow]


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    out = tmp_path_factory.mktemp("smoke") / "out"
    assert main(["study", "run", "smoke", "--out", str(out), "--no-progress"]) == 0
    return out


def test_smoke_covers_every_effect_with_a_noise_floor(smoke):
    table = read_results(smoke)
    baseline = table[(table.parameter == "") & (table.variant == "seed")]
    assert set(baseline.effect) == set(EFFECTS)
    for effect in EFFECTS.values():
        rows = baseline[baseline.effect == effect.name]
        assert set(rows.metric) == set(effect.metrics), effect.name
        assert all(math.isfinite(s) for s in rows.score), effect.name
        assert not rows.noise_floor.isna().any(), effect.name
    assert (table.realtime_ms > 0).all() and (table.reference_s > 0).all()
    assert (table.realtime_cold_ms > 0).all()  # warm median and cold first frame, both kept
    variants = set(zip(table.effect, table.variant))
    assert {("geometry", "normal_map"), ("fresnel", "schlick")} <= variants


def test_rerun_renders_nothing(smoke, capsys):
    assert main(["study", "run", "smoke", "--out", str(smoke), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "0 renders made" in out and "0 comparisons made" in out


def test_smoke_scores_stay_within_the_shipped_thresholds(smoke):
    bounds = th.load_thresholds()
    table = read_results(smoke)
    assert th.checked_count(table, bounds) >= 20
    failures = th.check(table, bounds)
    assert not failures, "\n".join(str(f) for f in failures)


def test_a_degraded_caustic_map_crosses_its_bound(smoke, tmp_path):
    smoke_study = load_study("smoke")
    data = {"name": "degraded", "scenes": list(smoke_study.scenes), "effects": ["caustics"],
            "size": list(smoke_study.size), "quality": smoke_study.quality,
            "overrides": {"realtime.caustic_map_size": 8}}
    study = study_from_dict(data, "degraded.toml", known_variants=known_variants())
    summary = run_study(study, tmp_path / "degraded", cache_dir=smoke / "renders",
                        show_progress=False)
    assert summary.renders_done == 1  # the reference came from the smoke study's cache
    failures = th.check(summary.table, th.load_thresholds())
    assert any(f.effect == "caustics" for f in failures), summary.table[["metric", "score"]]


def test_figures_of_the_smoke_study(smoke):
    assert main(["study", "figures", str(smoke)]) == 0
    figures = smoke / "figures"
    assert (figures / "crops_caustics.pdf").is_file()
    assert (figures / "sweep_realtime_caustic_map_size.png").is_file()
    assert "| pool | caustics | seed |" in (figures / "summary.md").read_text()
    assert "| pool | seed (all effects) |" in (figures / "paper.md").read_text()


def test_dask_local_cluster_gives_the_local_results(smoke, tmp_path):
    """A dask LocalCluster renders the smoke study's reference (its first seed) and real-time
    view afresh; the scores equal the ones of the local run (the other seeds' references are
    copied over from the smoke cache to keep the test short)."""
    smoke_study = load_study("smoke")
    data = {"name": "smoke", "scenes": ["pool"], "effects": ["fresnel", "caustics", "composite"],
            "size": list(smoke_study.size), "quality": smoke_study.quality,
            "seeds": list(smoke_study.seeds)}
    study = study_from_dict(data, "dask.toml", known_variants=known_variants())
    plan = make_plan(study, known_variants())
    evaluation = plan.evaluations[0]
    cache = tmp_path / "cache"
    for key in evaluation.references[1:]:
        copied = render_dir(smoke / "renders", plan.renders[key])
        shutil.copytree(copied, cache / copied.name)
    summary = run_study(study, tmp_path / "dask", executor="dask", workers=1, cache_dir=cache,
                        show_progress=False)
    assert summary.renders_done == 2
    assert summary.renders_cached == len(evaluation.references) - 1
    local = read_results(smoke)
    columns = ["effect", "metric", "realtime_hash", "reference_hash", "noise_hash"]
    local = local[(local.parameter == "") & (local.variant == "seed")
                  & local.effect.isin(data["effects"])]
    a = local.sort_values(columns).reset_index(drop=True)
    b = summary.table.sort_values(columns).reset_index(drop=True)
    assert a[columns].equals(b[columns])  # the same render keys
    for x, y, metric in zip(a.score, b.score, a.metric):
        assert x == pytest.approx(y, rel=1e-6, abs=1e-9), metric


def test_error_budget_of_the_smoke_scene(smoke, tmp_path):
    """The error budget from the smoke study's cache (only the `best` variants render anew).
    With all four reference terms the seed's composite gains SSIM; FLIP and CIEDE2000 need not
    fall, since the composite formula itself lacks the 1/eta^2 of the transmitted radiance.
    The twin's own seed equals the real-time final image, and so does its recomputation of
    best (best's composite and absorption variants); a re-run reuses the rows."""
    from experiments.report.figures import make_figures
    from experiments.study import budget

    smoke_study = load_study("smoke")
    data = {"name": "budget", "scenes": list(smoke_study.scenes), "effects": ["composite"],
            "size": list(smoke_study.size), "quality": smoke_study.quality, "budget": True}
    study = study_from_dict(data, "budget.toml", known_variants=known_variants())
    out = tmp_path / "budget"
    assert run_study(study, out, cache_dir=smoke / "renders", show_progress=False).budgets_done
    table = budget.read_budget(out)
    scores = table.set_index(["configuration", "metric"]).score
    assert scores["oracle:all", "ssim"] > scores["seed", "ssim"]
    for metric in budget.METRICS_SHOWN:
        assert scores["oracle:none", metric] == pytest.approx(scores["seed", metric], rel=1e-3,
                                                              abs=1e-4), metric
        assert scores["best+oracle:none", metric] == pytest.approx(
            scores["best", metric], rel=1e-3, abs=1e-4), metric
    again = run_study(study, out, cache_dir=smoke / "renders", show_progress=False)
    assert again.budgets_done == 0 and again.renders_done == 0
    make_figures(out)
    markdown = (out / "figures" / "budget.md").read_text()
    latex = (out / "figures" / "budget.tex").read_text()
    for configuration in set(table.configuration):
        assert f"| {configuration} |" in markdown, configuration
        assert configuration.split(":")[-1].split("=")[-1].replace("_", r"\_") in latex
    assert (out / "figures" / "budget.pdf").is_file()


def test_the_best_preset_beats_the_seed_on_the_composite(smoke):
    table = read_results(smoke)
    rows = table[(table.effect == "composite") & (table.parameter == "")]
    score = {(r.variant, r.metric): r for r in rows.itertuples()}
    seed, best = score[("seed", "ssim")], score[("preset:best", "ssim")]
    assert (1 - seed.score) - (1 - best.score) > 1 - seed.noise_floor  # beyond the noise floor
    assert score[("preset:best", "flip")].score < score[("seed", "flip")].score
    assert set(rows[rows.variant == "preset:best"].effect) == {"composite"}
    assert set(table[table.variant == "preset:best"].effect) == set(EFFECTS)
