"""Knob calibration end to end: the closed form, never worse, deterministic, and in studies.

Calm clear water (``tests/calm_water.py``, absorption 0) has transmittance 1 everywhere, so
the best murk is none: the tuned seed murk must reach a transmittance MAE of 0.01 or less,
from 0.68 at the scene's own knobs (murk_z_scale 1.6, murk_z_power 1000). One preview
reference at 64x64 serves every test (a shared render cache).
"""

import pytest
import tomli_w

import experiments.study.tuner as tune_module
from experiments.study.plan import make_plan
from experiments.study.runner import known_variants, run_study
from experiments.study.study_file import study_from_dict
from experiments.study.tuner import tune_knobs
from experiments.study.tuning import cached_tune, reference_buffers, reference_spec
from scene.files import read_json
from scene.loading import dump_toml, load_scene, scene_from_dict
from tests.calm_water import calm_clear_data
from waterbench.cli import main

pytestmark = [pytest.mark.gl, pytest.mark.mitsuba, pytest.mark.slow]
SIZE = 64


@pytest.fixture(scope="module")
def calm(tmp_path_factory):
    """(scene file, render cache, the tune command's output folder) after one CLI tune."""
    root = tmp_path_factory.mktemp("tune")
    scene_file = root / "calm_clear.toml"
    scene_file.write_text(tomli_w.dumps(calm_clear_data(SIZE)))
    cache = root / "renders"
    out = root / "tune"
    assert main(["tune", "--scene", str(scene_file), "--effect", "absorption", "--size",
                 f"{SIZE}x{SIZE}", "--evaluations", "20", "--cache", str(cache), "--out",
                 str(out), "--no-progress"]) == 0
    return scene_file, cache, out


def test_clear_water_tunes_the_murk_away(calm):
    result = read_json(calm[2] / "tune.json")
    assert result["metric"] == "mae"
    assert result["score_default"] > 0.3  # the scene's own murk darkens clear water
    assert result["score_tuned"] <= 0.01


def test_the_tuned_score_is_the_best_evaluation_and_never_worse(calm):
    result = read_json(calm[2] / "tune.json")
    scores = [entry["score"] for entry in result["evaluations"]]
    assert result["evaluations"][0]["knobs"] == result["knobs_default"]
    assert result["score_default"] == scores[0]
    assert result["score_tuned"] == min(scores) <= result["score_default"]
    assert len(scores) <= 20


def test_the_knobs_fragment_replaces_the_scenes_realtime_section(calm, tmp_path, capsys):
    scene = load_scene(str(calm[0]))
    text = dump_toml(scene)
    body = text[:text.index("[realtime]")] + (calm[2] / "knobs.toml").read_text()
    tuned_file = tmp_path / "tuned.toml"
    tuned_file.write_text(body)
    assert main(["scene", "check", str(tuned_file)]) == 0
    tuned = load_scene(str(tuned_file)).realtime
    knobs = read_json(calm[2] / "tune.json")["knobs_tuned"]
    assert tuned.murk_z_scale == knobs["murk_z_scale"] != scene.realtime.murk_z_scale


def test_same_inputs_give_the_same_knobs(calm):
    scene = scene_from_dict(calm_clear_data(SIZE), "calm")
    spec = reference_spec(scene, (SIZE, SIZE), "preview", 0, calm[1])
    reference = reference_buffers("shadows", spec, calm[1])
    runs = [tune_knobs(scene, "shadows", reference, size=(SIZE, SIZE), evaluations=6)
            for _ in range(2)]
    assert runs[0].evaluations == runs[1].evaluations
    assert runs[0].knobs_tuned == runs[1].knobs_tuned
    assert len({e["knobs"]["shadow_bias"] for e in runs[0].evaluations}) > 1  # it moved


def test_a_budget_of_one_keeps_the_default(calm):
    scene = scene_from_dict(calm_clear_data(SIZE), "calm")
    spec = reference_spec(scene, (SIZE, SIZE), "preview", 0, calm[1])
    result = tune_knobs(scene, "absorption", reference_buffers("absorption", spec, calm[1]),
                        size=(SIZE, SIZE), evaluations=1)
    assert result.knobs_tuned == result.knobs_default
    assert result.score_tuned == result.score_default


def counting(monkeypatch):
    calls = []
    real = tune_module.score_of

    def counted(*args, **kwargs):
        calls.append(args[3])
        return real(*args, **kwargs)

    monkeypatch.setattr(tune_module, "score_of", counted)
    return calls


def test_an_interrupted_tune_resumes_where_it_stopped(calm, tmp_path, monkeypatch):
    scene = scene_from_dict(calm_clear_data(SIZE), "calm")
    spec = reference_spec(scene, (SIZE, SIZE), "preview", 0, calm[1])
    cache = tmp_path / "cache"
    (cache / "tuning").mkdir(parents=True)
    for name in ("reference-" + spec["key"],):
        (cache / name).symlink_to(calm[1] / name)
    calls = counting(monkeypatch)

    def interrupt(index, *_):
        if index == 4:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        cached_tune("calm", scene, "absorption", spec, (SIZE, SIZE), cache, evaluations=9,
                    on_evaluation=interrupt)
    assert len(calls) == 4
    resumed = cached_tune("calm", scene, "absorption", spec, (SIZE, SIZE), cache,
                          evaluations=9)
    assert resumed.rendered == len(calls) - 4 > 0  # the first four were not rendered again
    calls.clear()
    again = cached_tune("calm", scene, "absorption", spec, (SIZE, SIZE), cache, evaluations=9)
    assert calls == [] and again.knobs_tuned == resumed.knobs_tuned


def test_a_study_with_tune_has_seed_tuned_rows_and_reuses_its_tuning(calm, tmp_path,
                                                                      monkeypatch):
    data = {"name": "tuned", "scenes": [str(calm[0])], "effects": ["absorption"],
            "size": [SIZE, SIZE], "quality": "preview", "tune": ["absorption"],
            "tune_evaluations": 8, "budget": False}
    study = study_from_dict(data, str(tmp_path / "s.toml"))
    calls = counting(monkeypatch)
    out = tmp_path / "out"
    renders_when_announced = []
    summary = run_study(study, out, cache_dir=calm[1], workers=0, show_progress=False,
                        announce=lambda *_: renders_when_announced.append(len(calls)))
    assert renders_when_announced == [0]  # the estimate is said before tuning renders
    assert 0 < len(calls) <= 8
    table = summary.table[summary.table.metric == "mae"].set_index("variant").score
    assert set(table.index) == {"seed", "seed_tuned"}
    assert table["seed_tuned"] < table["seed"]
    assert read_json(out / "tuning.json")[0]["fitted_on"] == "calm_clear"
    calls.clear()
    again = run_study(study, out, cache_dir=calm[1], workers=0, show_progress=False)
    assert calls == [] and again.renders_done == 0 and again.evaluations_done == 0
    plan = make_plan(study, known_variants())
    assert {e.variant for e in plan.evaluations} == {"seed"}  # no tunings: no tuned rows


def test_ctrl_c_keeps_the_evaluations_made(calm, tmp_path, monkeypatch, capsys):
    calls = counting(monkeypatch)
    real = tune_module.score_of

    def interrupted(*args, **kwargs):
        if len(calls) == 2:  # the third render is interrupted
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(tune_module, "score_of", interrupted)
    out = tmp_path / "t"
    status = main(["tune", "--scene", str(calm[0]), "--effect", "shadows", "--size",
                   f"{SIZE}x{SIZE}", "--cache", str(calm[1]), "--out", str(out),
                   "--no-progress"])
    assert status == 130 and "interrupted" in capsys.readouterr().err
    kept = read_json(out / "tune.json")
    assert kept["complete"] is False and len(kept["evaluations"]) == 2
    assert not (out / "knobs.toml").exists()
