"""A tiny animation through the plan and the runner, on render directories whose temporal error
is known (``animation_fixtures``): one render per frame, renderer, variant and seed, frame rows
with their time, flicker rows with intervals and floors, and a resumed run that renders
nothing twice."""

from __future__ import annotations

import functools
import math

import pandas as pd
import pytest

from experiments.measure.temporal import FLICKER
from experiments.runs import executors
from experiments.study import runner
from experiments.study.plan import TemporalEvaluation, make_plan
from experiments.study.results import COLUMNS, read_results
from experiments.study.study_file import study_from_dict
from tests.experiments.animation_fixtures import (
    ANIMATED,
    BASE_MAP,
    BIAS,
    fill_animated_cache,
)
from tests.experiments.animation_fixtures import FLICKER as FLICKER_AMPLITUDE
from tests.experiments.counting_renderers import read_log, synthetic_execute_render
from tests.experiments.study_fixtures import VARIANTS

FRAMES, SEEDS = 4, 3


def _frames(plan):
    """The plan's frame evaluations (those with a time)."""
    return [e for e in plan.evaluations
            if not isinstance(e, TemporalEvaluation) and e.time is not None]


@pytest.fixture
def animated(tmp_path):
    study = study_from_dict(dict(ANIMATED), "animated.toml", known_variants=VARIANTS)
    return study, make_plan(study, VARIANTS), tmp_path / "out"


def test_the_plan_has_one_render_per_frame_renderer_variant_and_seed(animated):
    study, plan, _ = animated
    frames = _frames(plan)
    times = sorted({e.time for e in frames})
    assert times == list(study.animation.times(study.scenes["pool"])) and len(times) == FRAMES
    references = {(e.time, key) for e in frames for key in e.references}
    assert len(references) == FRAMES * SEEDS
    seeds = {plan.renders[key]["options"]["seed"] for _, key in references}
    assert len(seeds) == FRAMES * SEEDS  # every frame with seeds of its own
    realtime = {(e.time, e.variant, e.realtime) for e in frames}
    assert len({key for *_, key in realtime}) == FRAMES * 2  # seed and schlick per frame
    for key in {key for _, key in references} | {key for *_, key in realtime}:
        spec = plan.renders[key]
        time = spec["scene"]["water"]["time"]
        assert time in times and spec["scene"]["camera"] == plan.renders[
            frames[0].realtime]["scene"]["camera"]
    # frame 0 is the still render (the pool's own time): 3 + 2 still renders, then 3 + 2 per
    # further frame
    assert len(plan.renders) == SEEDS + 2 + (FRAMES - 1) * (SEEDS + 2)
    temporal = [e for e in plan.evaluations if isinstance(e, TemporalEvaluation)]
    assert [(e.effect, e.variant, len(e.frames)) for e in temporal] == [
        ("fresnel", "seed", FRAMES), ("fresnel", "schlick", FRAMES)]
    assert len(plan.evaluations) == 3 + FRAMES * 2 + 2


def test_the_results_hold_frames_with_their_time_and_the_flicker_rows(animated):
    study, plan, out = animated
    fill_animated_cache(plan, out / "renders")
    table = runner.run_study(study, out, show_progress=False, variants=VARIANTS).table
    assert list(read_results(out).columns) == list(COLUMNS)
    still = table[table.parameter == ""]
    assert still.time.isna().all() and set(still.effect) == {"fresnel", "caustics"}
    frames = table[table.parameter == "water.time"]
    assert sorted(set(frames.time)) == list(study.animation.times(study.scenes["pool"]))
    assert (frames.value.astype(float) == frames.time).all()
    assert frames.noise_floor.notna().all() and (frames.seeds == SEEDS).all()
    mae = frames[(frames.variant == "seed") & (frames.metric == "mae")].sort_values("time")
    expected = [BIAS + FLICKER_AMPLITUDE * (-1) ** i for i in range(FRAMES)]
    assert mae.score.tolist() == pytest.approx(expected, abs=0.002)

    flicker = table[table.metric == FLICKER].set_index("variant")
    assert flicker.time.isna().all() and set(flicker.parameter) == {"animation"}
    assert set(flicker.value) == {"scene+0.5s@8fps"} and (flicker.seeds == SEEDS).all()
    seed, schlick = flicker.loc["seed"], flicker.loc["schlick"]
    true_error = 2.0 * FLICKER_AMPLITUDE  # alternating offsets, every element
    assert seed.debiased_ci_low <= true_error <= seed.debiased_ci_high
    assert seed.ci_low <= seed.score <= seed.ci_high and seed.resolved
    assert seed.noise_floor == pytest.approx(2.0 * 0.002, rel=0.1)  # sqrt(2 v), v = 2 sigma^2
    assert not schlick.resolved and schlick.score < schlick.noise_floor
    assert schlick.debiased_ci_low == 0.0
    assert not flicker.worse_than_seed.any()  # schlick flickers less: not worse
    assert len(seed.seed_scores.split()) == SEEDS and seed.realtime_hash == ""
    assert seed.realtime_ms == 12.5 and seed.reference_s == 2.0


def test_a_resumed_animation_renders_nothing_twice(animated, tmp_path, monkeypatch):
    study, plan, out = animated
    log = tmp_path / "renders.log"
    third = next(e for e in _frames(plan)
                 if e.time == study.animation.times(study.scenes["pool"])[2])
    stop = f"reference-{third.references[1]}"
    monkeypatch.setattr(executors, "execute_render", functools.partial(
        synthetic_execute_render, log=str(log), interrupt=(stop,)))
    with pytest.raises(KeyboardInterrupt):
        runner.run_study(study, out, workers=0, show_progress=False, variants=VARIANTS)
    done = read_results(out)
    assert not (done.metric == FLICKER).any()  # a frame is missing: no temporal score yet
    monkeypatch.setattr(executors, "execute_render", functools.partial(
        synthetic_execute_render, log=str(log)))
    summary = runner.run_study(study, out, workers=0, show_progress=False, variants=VARIANTS)
    made = pd.Series([name for name, _ in read_log(log)]).value_counts()
    assert set(made.index) == {f"{spec['renderer']}-{key}" for key, spec in plan.renders.items()}
    assert made.drop(stop).max() == 1 and made[stop] == 2  # only the interrupted one again
    assert summary.evaluations_cached > 0
    flicker = summary.table[summary.table.metric == FLICKER]
    assert len(flicker) == 2 and all(math.isfinite(s) for s in flicker.score)
    again = runner.run_study(study, out, workers=0, show_progress=False, variants=VARIANTS)
    assert again.renders_done == 0 and again.evaluations_done == 0


def test_an_animated_sweep_gives_every_point_its_flicker_row(tmp_path):
    sizes = [BASE_MAP // 4, BASE_MAP]
    data = {**ANIMATED, "sweeps": [{"parameter": "realtime.caustic_map_size", "values": sizes,
                                    "effects": ["fresnel"], "animate": True}]}
    study = study_from_dict(data, "animated.toml", known_variants=VARIANTS)
    plan = make_plan(study, VARIANTS)
    temporal = [e for e in plan.evaluations if isinstance(e, TemporalEvaluation)]
    points = {(e.parameter, e.value) for e in temporal}
    assert points == {("animation", "scene+0.5s@8fps")} | {
        ("realtime.caustic_map_size", str(size)) for size in sizes}
    # a real-time key: the sweep's frames share the animation's reference renders
    references = {key for e in temporal for frame in e.frames for key in frame.references}
    assert len(references) == FRAMES * SEEDS
    fill_animated_cache(plan, tmp_path / "out" / "renders")
    table = runner.run_study(study, tmp_path / "out", show_progress=False,
                             variants=VARIANTS).table
    swept = table[(table.metric == FLICKER) & (table.parameter == "realtime.caustic_map_size")]
    assert len(swept) == 2 * len(sizes) and swept.time.isna().all()
    for size in sizes:
        seed = swept[(swept.value == str(size)) & (swept.variant == "seed")].iloc[0]
        true_error = 2.0 * FLICKER_AMPLITUDE * BASE_MAP / size
        assert seed.debiased_ci_low <= true_error <= seed.debiased_ci_high, size
    frames = table[table.time.notna()]
    assert set(frames.parameter) == {"water.time"}  # the sweep's frames are not frame rows


def test_an_animated_sweep_needs_the_animation(tmp_path):
    from experiments.study.study_file import StudyError

    data = {**ANIMATED, "sweeps": [{"parameter": "realtime.caustic_map_size", "values": [64],
                                    "effects": ["fresnel"], "animate": True}]}
    del data["animation"]
    with pytest.raises(StudyError, match=r"sweeps\[0\]\.animate: needs the study's \[animation\]"):
        study_from_dict(data, "animated.toml", known_variants=VARIANTS)
