"""Runner, cache keys, resume and results, on a cache filled with known render directories."""

import math
import os

import pandas as pd
import pytest

from experiments.measure.effects import EFFECTS, compare_dirs
from experiments.runs.cache import PARTIAL, clean_partials, code_version, render_dir, render_spec
from experiments.study import runner
from experiments.study.plan import make_plan
from experiments.study.results import COLUMNS, read_results
from experiments.study.study_file import study_from_dict
from scene.loading import load_scene, with_overrides
from tests.experiments.study_fixtures import STUDY, VARIANTS, fill_cache


def test_plan_shares_reference_renders_between_realtime_knobs(study_out):
    study, plan, _ = study_out
    kinds = pd.Series([s["renderer"] for s in plan.renders.values()]).value_counts()
    # baseline + the caustic-map point share their two reference seeds
    assert kinds["reference"] == 2
    assert kinds["realtime"] == 3  # seed, geometry=normal_map, caustic_map_size=64
    assert len(plan.evaluations) == 9 + 1 + 1


def test_cache_keys_follow_what_determines_a_render():
    scene = load_scene("pool")
    options = {"quality": "preview", "seed": 0}
    ref = render_spec("reference", scene, (64, 64), options)
    assert ref["key"] == render_spec("reference", scene, (64, 64), options)["key"]
    knob = with_overrides(scene, {"realtime.caustic_map_size": 8})
    assert render_spec("reference", knob, (64, 64), options)["key"] == ref["key"]
    waves = with_overrides(scene, {"water.waves.0.amplitude": 0.04})
    assert render_spec("reference", waves, (64, 64), options)["key"] != ref["key"]
    assert render_spec("reference", scene, (64, 48), options)["key"] != ref["key"]
    assert render_spec("reference", scene, (64, 64), {**options, "seed": 1})["key"] != ref["key"]
    rt_options = {"variants": {"fresnel": "seed"}, "geometry": "auto"}
    rt = render_spec("realtime", scene, (64, 64), rt_options)
    assert render_spec("realtime", knob, (64, 64), rt_options)["key"] != rt["key"]
    other = {"variants": {"fresnel": "schlick"}, "geometry": "auto"}
    assert render_spec("realtime", scene, (64, 64), other)["key"] != rt["key"]
    assert rt["code"] == code_version("realtime") and len(rt["code"]) == 16


def test_run_from_cache_writes_known_rows_and_reuses_them(study_out):
    study, plan, out = study_out
    summary = runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    assert summary.renders_done == 0 and summary.evaluations_done == len(plan.evaluations)
    table = read_results(out)
    assert list(table.columns) == list(COLUMNS)
    expected_rows = sum(len(e.metrics) for e in plan.evaluations)
    assert len(table) == expected_rows
    csv = pd.read_csv(out / "results.csv")
    assert len(csv) == expected_rows
    fresnel = table[(table.effect == "fresnel") & (table.parameter == "")]
    first = next(e for e in plan.evaluations if e.effect == "fresnel")
    direct = [compare_dirs(EFFECTS["fresnel"], render_dir(out / "renders", plan.renders[
        first.realtime]), render_dir(out / "renders", plan.renders[key]))
        for key in first.references]
    for row in fresnel.itertuples():  # the mean over the seeds, each one kept
        per_seed = [d[row.metric] for d in direct]
        assert row.score == pytest.approx(sum(per_seed) / len(per_seed))
        assert [float(v) for v in row.seed_scores.split()] == pytest.approx(per_seed)
        assert row.seeds == 2
    composite = table[table.effect == "composite"].set_index("metric")
    assert composite.loc["ssim", "score"] < composite.loc["ssim", "noise_floor"] < 1.0
    assert composite["resolved"].all()
    assert (table.realtime_ms == 12.5).all() and (table.reference_s == 2.0).all()
    assert (table.realtime_cold_ms == 125.0).all()
    assert table.worse_than_seed.dtype == bool and not table.worse_than_seed[
        table.variant == "seed"].any()
    sweep = table[table.parameter == "realtime.caustic_map_size"]
    assert set(sweep.value) == {"64"} and set(sweep.effect) == {"caustics"}
    stamps = {p: p.stat().st_mtime_ns for p in (out / "rows").iterdir()}
    again = runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    assert again.evaluations_done == 0 and again.evaluations_cached == len(plan.evaluations)
    assert {p: p.stat().st_mtime_ns for p in (out / "rows").iterdir()} == stamps
    pd.testing.assert_frame_equal(read_results(out), table)


def test_interrupted_run_keeps_finished_rows_and_resumes(study_out, monkeypatch):
    study, plan, out = study_out
    real_evaluate = runner.evaluate
    calls = []

    def interrupt_third(*args):
        calls.append(args)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real_evaluate(*args)

    monkeypatch.setattr(runner, "evaluate", interrupt_third)
    with pytest.raises(KeyboardInterrupt):
        runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    assert len(list((out / "rows").iterdir())) == 2
    assert read_results(out).shape[0] > 0  # the finished part is already in the results
    assert not [p for p in out.rglob("*.part")]
    monkeypatch.setattr(runner, "evaluate", real_evaluate)
    resumed = runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    assert resumed.evaluations_cached == 2
    assert resumed.evaluations_done == len(plan.evaluations) - 2


def test_changed_metric_choice_recomputes_only_what_changed(study_out):
    study, plan, out = study_out
    runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    narrower = study_from_dict({**STUDY, "metrics": ["ssim", "mae", "position_error"]},
                               "synthetic.toml", known_variants=VARIANTS)
    summary = runner.run_study(narrower, out, show_progress=False, variants=VARIANTS)
    assert summary.evaluations_done == len(plan.evaluations)
    assert set(read_results(out).metric) == {"ssim", "mae", "position_error"}


def test_stale_partial_renders_are_removed(tmp_path):
    root = tmp_path / PARTIAL
    (root / "realtime-abc.999999999.x").mkdir(parents=True)
    (root / f"realtime-def.{os.getpid()}.y").mkdir()
    assert clean_partials(tmp_path) == 1
    assert [p.name for p in root.iterdir()] == [f"realtime-def.{os.getpid()}.y"]


def test_identical_reference_buffers_give_a_zero_noise_floor(study_out):
    study, plan, out = study_out
    runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    table = read_results(out)
    # both reference seeds have the same position buffer: a zero noise floor
    geometry = table[(table.effect == "geometry") & (table.metric == "normal_error")]
    assert (geometry.noise_floor == 0.0).all()
    assert geometry.noise_floor_exact.all()  # said as exact, not as noise
    assert not any(math.isnan(s) for s in table.score)


def test_a_sweep_value_equal_to_the_baseline_keeps_both_rows(tmp_path):
    data = {**STUDY, "sweeps": [{"parameter": "realtime.caustic_map_size",
                                 "values": [64, 512], "effects": ["caustics"]}]}
    study = study_from_dict(data, "synthetic.toml", known_variants=VARIANTS)
    plan = make_plan(study, VARIANTS)
    fill_cache(plan, tmp_path / "renders")
    table = runner.run_study(study, tmp_path, show_progress=False, variants=VARIANTS).table
    caustics = table[(table.effect == "caustics") & (table.metric == "mae")]
    assert sorted(zip(caustics.parameter, caustics.value)) == [
        ("", ""), ("realtime.caustic_map_size", "512"), ("realtime.caustic_map_size", "64")]
    baseline, same = (caustics[caustics.value == v].score.iloc[0] for v in ("", "512"))
    assert baseline == same  # 512 is the pool's own map size: the same render


def test_progress_shows_what_runs_and_what_is_left(capsys):
    from experiments.runs.progress import StudyProgress

    with StudyProgress(3) as progress:
        progress.start("reference pool seed 0")
        progress.start("realtime pool")
        assert progress._describe() == "3 left | reference pool seed 0; realtime pool"
        progress.finish("reference pool seed 0")
        assert progress._describe() == "2 left | realtime pool"
        progress.finish("realtime pool")
        progress.finish("comparing pool fresnel")
        assert progress._describe() == "0 left | waiting"
    assert "3/3" in capsys.readouterr().err
