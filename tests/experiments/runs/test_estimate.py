"""``study run`` says, before it renders, how many renders are missing and how long they take,
estimated from the wall times of the renders already in the cache (``experiments.runs.estimate``);
``--dry-run`` says only that."""

from __future__ import annotations

import json
import shutil

import tomli_w

from experiments.runs import estimate, render_cost
from experiments.runs.cache import render_dir
from experiments.runs.render_cost import STAGE_WORK
from experiments.study.runner import run_study
from reference.quality import preset
from scene.files import write_json
from tests.experiments.study_fixtures import STUDY, VARIANTS
from waterbench.cli import main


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


# stage times that follow t = a + b w exactly, for the extrapolation tests (s, s per work)
LAW = {"scene_build": (0.5, 2e-6), "hybrid_build": (0.3, 1e-6), "light_tracing": (1.0, 4e-8),
       "direct_light": (0.4, 1e-5), "view_render": (3.0, 2e-6), "view_refine": (0.0, 2e-6),
       "decomposed_terms": (2.0, 3e-6), "write": (0.1, 1e-7)}
OVERHEAD_S = 1.5


def _law_seconds(quality: str, size) -> dict[str, float]:
    settings = preset(quality).as_dict()
    return {stage: a + b * STAGE_WORK[stage](settings, size) for stage, (a, b) in LAW.items()
            if STAGE_WORK[stage](settings, size) > 0.0}


def _cache_reference(cache_dir, name, quality, size, scene="pool"):
    stages = _law_seconds(quality, size)
    folder = cache_dir / f"reference-{name}"
    folder.mkdir(parents=True)
    write_json(folder / "meta.json", {
        "renderer": "reference", "quality": quality, "size": list(size),
        "settings": preset(quality).as_dict(),
        "timings": {stage: 1000.0 * s for stage, s in stages.items()},
        "total_ms": 1000.0 * sum(stages.values())})
    write_json(folder / "spec.json", {
        "renderer": "reference", "size": list(size), "scene": {"name": scene},
        "options": {"quality": quality, "seed": 0},
        "wall_s": sum(stages.values()) + OVERHEAD_S})


def _reference_spec(quality, size, scene="pool"):
    return {"renderer": "reference", "size": list(size), "scene": {"name": scene},
            "options": {"quality": quality, "seed": 0}}


def test_a_quality_not_cached_is_extrapolated_stage_by_stage(tmp_path):
    """With two qualities cached at two sizes (two amounts of work per stage), a third quality
    at a third size is priced by each stage's line: exactly the law the cached times follow."""
    _cache_reference(tmp_path, "a", "preview", (128, 128))
    _cache_reference(tmp_path, "b", "standard", (96, 64))
    guess = estimate.estimate_renders([_reference_spec("paper", (512, 512))], tmp_path)
    expected = sum(_law_seconds("paper", (512, 512)).values()) + OVERHEAD_S
    assert guess.unknown == 0 and guess.extrapolated == 1
    assert abs(guess.seconds - expected) < 1e-6 * expected
    line = estimate.describe(guess, 1)
    assert "1 extrapolated stage by stage" in line and "not in that time" not in line, line


def test_one_amount_of_work_per_stage_is_not_extrapolated(tmp_path, study_out):
    """A cache of one quality at one size says nothing about another quality: those renders
    are named apart, and the line's time is only that of the renders it can price."""
    _study, plan, out = study_out
    _cache_reference(tmp_path, "a", "preview", (128, 128))
    paper = [_reference_spec("paper", (512, 512), scene) for scene in ("pool", "pond")]
    realtime = [s for s in plan.renders.values() if s["renderer"] == "realtime"][:2]
    guess = estimate.estimate_renders(paper + realtime, out / "renders")
    assert guess.unknown == 2 and guess.unknown_kinds == {"reference paper": 2}
    guess = estimate.estimate_renders(paper, tmp_path)
    assert guess.unknown == 2 and guess.seconds == 0.0
    # the same quality at another size: the pixel stages cannot be scaled from one size either
    guess = estimate.estimate_renders([_reference_spec("preview", (512, 512))], tmp_path)
    assert guess.unknown == 0 and guess.extrapolated == 0  # the quality's median stands in
    mixed = estimate.estimate_renders(paper + [_reference_spec("preview", (128, 128))],
                                      tmp_path)
    line = estimate.describe(mixed, 10)
    assert line.startswith("3 of 10 renders missing (3 reference): the 1 that can be "
                           "estimated take about"), line
    assert "not in that time: 2 reference paper with nothing cached" in line, line


def test_each_stage_line_goes_through_the_cached_renders(tmp_path):
    """Fitted on a preview and a standard render, each stage's line is the law they follow;
    a stage only one of them ran (the second view pass) is one amount of work."""
    _cache_reference(tmp_path, "a", "preview", (64, 64))
    _cache_reference(tmp_path, "b", "standard", (96, 96))
    model = render_cost.fit_stages(estimate.cached_timings(tmp_path).records)
    for stage, (a, b) in LAW.items():
        line = model[stage]
        if stage == "view_refine":  # run by standard only: one amount of work
            assert line.at(line.works[0]) is not None and line.at(1.0) is None
            continue
        assert abs(line.per_work_s - b) < 1e-9 * max(1.0, b) and abs(line.fixed_s - a) < 1e-6
