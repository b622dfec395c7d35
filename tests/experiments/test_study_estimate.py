"""``study run`` says, before it renders, how many renders are missing and how long they take,
estimated from the wall times of the renders already in the cache (``experiments.estimate``);
``--dry-run`` says only that."""

from __future__ import annotations

import json
import shutil

import tomli_w
from study_fixtures import STUDY, VARIANTS

from experiments import estimate
from experiments.cache import render_dir
from experiments.cli import main
from experiments.runner import run_study
from scene.images import write_json


def _drop(plan, cache_dir, renderer, count):
    keys = [k for k, s in plan.renders.items() if s["renderer"] == renderer][:count]
    for key in keys:
        shutil.rmtree(render_dir(cache_dir, plan.renders[key]))
    return keys


def test_missing_renders_are_estimated_from_like_cached_ones(study_out):
    _study, plan, out = study_out
    cache_dir = out / "renders"
    missing = _drop(plan, cache_dir, "reference", 1) + _drop(plan, cache_dir, "realtime", 2)
    # meta.json only (fill_cache): reference total_ms 2000, real-time cold_ms 125; a
    # reference's meta names its quality
    for spec in plan.renders.values():
        meta = render_dir(cache_dir, spec) / "meta.json"
        if spec["renderer"] == "reference" and meta.exists():
            write_json(meta, {**json.loads(meta.read_text()), "quality": "preview"})
    guess = estimate.estimate_renders([plan.renders[k] for k in missing], cache_dir)
    assert guess.missing == 3 and guess.unknown == 0
    assert guess.by_renderer == {"reference": 1, "realtime": 2}
    assert abs(guess.seconds - (2.0 + 2 * 0.125)) < 1e-9
    # spec.json's wall_s, the whole render, wins over meta.json
    for key, spec in plan.renders.items():
        if key not in missing and spec["renderer"] == "realtime":
            write_json(render_dir(cache_dir, spec) / "spec.json", {**spec, "wall_s": 1.5})
    guess = estimate.estimate_renders([plan.renders[k] for k in missing], cache_dir)
    assert abs(guess.seconds - (2.0 + 2 * 1.5)) < 1e-9
    line = estimate.describe(guess, len(plan.renders))
    assert line.startswith(f"3 of {len(plan.renders)} renders missing (2 real-time, "
                           "1 reference): about 5 s on one worker"), line


def test_with_nothing_of_its_kind_cached_a_render_is_unknown(tmp_path, study_out):
    _study, plan, _out = study_out
    specs = list(plan.renders.values())
    guess = estimate.estimate_renders(specs, tmp_path)
    assert guess.unknown == len(specs) and guess.seconds == 0.0
    assert "no timing in the cache" in estimate.describe(guess, len(specs))
    assert estimate.describe(estimate.Estimate(), 7) == "0 of 7 renders missing: everything " \
                                                        "is cached"


def test_study_run_announces_before_rendering(study_out, monkeypatch):
    study, plan, out = study_out
    missing = _drop(plan, out / "renders", "reference", 1)
    events = []
    import reference

    def fake_reference(*_args, **_kwargs):
        events.append("render")
        raise KeyboardInterrupt  # stop the run here: only the order matters

    monkeypatch.setattr(reference, "render_reference", fake_reference)
    try:
        run_study(study, out, workers=0, show_progress=False, variants=VARIANTS,
                  announce=lambda _plan, needed, _cache: events.append(list(needed)))
    except KeyboardInterrupt:
        pass
    assert events == [missing, "render"]


def test_dry_run_prints_the_estimate_and_writes_nothing(study_out, tmp_path, capsys):
    _study, plan, out = study_out
    _drop(plan, out / "renders", "realtime", 2)
    path = tmp_path / "synthetic.toml"
    path.write_text(tomli_w.dumps(STUDY))
    before = sorted(p.relative_to(out) for p in out.rglob("*"))
    assert main(["study", "run", str(path), "--out", str(out), "--dry-run"]) == 0
    stdout = capsys.readouterr().out
    assert f"study synthetic: 2 of {len(plan.renders)} renders missing (2 real-time)" in stdout
    assert "dry run" in stdout
    assert sorted(p.relative_to(out) for p in out.rglob("*")) == before
