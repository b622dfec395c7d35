"""The closing comparison: reference frames keyed and cached as the study caches them (a second
run renders none, counted at the renderer), scores computed as the study computes them, and
the frame's layout. The plumbing runs against real-time render directories standing in for the
reference (same buffers, so the scores are known); one Mitsuba run at a tiny size checks the
cache end to end."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

from experiments.runs.cache import render_spec
from scene.loading import load_scene, with_overrides
from viewer.comparison import (
    RunningScores,
    panel_size,
    reference_spec,
    reference_times,
    score_effects,
)
from viewer.segments import choose_segments
from viewer.video import comparison_frames
from waterbench.cli import main

VIDEO = (96, 64)


def test_reference_frames_use_the_study_cache_key():
    scene = load_scene("pool")
    times = reference_times(scene, 3)
    assert times == pytest.approx([scene.water.time + k * 0.5 for k in range(3)])
    spec = reference_spec(scene, times[1], (32, 32))
    at_time = with_overrides(scene, {"water.time": times[1]}, source="test")
    study = render_spec("reference", at_time, (32, 32), {"quality": "preview", "seed": 0})
    assert spec["key"] == study["key"]
    assert reference_spec(scene, times[2], (32, 32))["key"] != spec["key"]
    # The reference ignores the real-time knobs, so they share its renders.
    tuned = with_overrides(scene, {"realtime.shadow_bias": 0.01}, source="test")
    assert reference_spec(tuned, times[1], (32, 32))["key"] == spec["key"]


def test_running_scores_keep_each_effect_and_its_mean():
    scores = RunningScores()
    scores.add({"fresnel": ("mae", 0.4), "composite": ("ssim", 0.8)})
    scores.add({"fresnel": ("mae", 0.2), "composite": ("ssim", 0.6)})
    lines = scores.lines()
    assert lines[0] == "fresnel mae 0.200 (mean of 2: 0.300)"
    assert lines[1] == "composite ssim 0.600 (mean of 2: 0.700)"


@pytest.fixture(scope="module")
def stand_in_references(tmp_path_factory):
    """Real-time renders in place of reference renders: at the comparison's first time (the
    same buffers the segment's real-time side draws) and half a second later."""
    from realtime import render_realtime
    from realtime.context import get_context
    from realtime.errors import ContextError
    from viewer.comparison import ReferenceFrame

    try:
        get_context()
    except ContextError as error:
        pytest.skip(str(error))
    scene = load_scene("pool")
    frames = []
    for time in reference_times(scene, 2):
        out = tmp_path_factory.mktemp("stand_in")
        at_time = dataclasses.replace(scene, water=dataclasses.replace(scene.water, time=time))
        render_realtime(at_time, out, size=panel_size(VIDEO), geometry="auto", warm_frames=1)
        frames.append(ReferenceFrame(time, out, rendered=False))
    return scene, frames


@pytest.mark.gl
def test_comparison_frames_score_and_show_both_sides(gl, stand_in_references):
    from experiments.measure.effects import load_buffers
    from viewer.comparison import load_reference

    scene, refs = stand_in_references
    segment = choose_segments("comparison")[0]
    frames = list(comparison_frames(gl, scene, segment, 4, refs, VIDEO))
    assert len(frames) == 4 and frames[0].shape == (VIDEO[1], VIDEO[0], 3)
    assert np.array_equal(frames[0], frames[1]) and not np.array_equal(frames[1], frames[2])
    same = load_reference(refs[0].path)
    scores = score_effects(same, same)
    assert scores["composite"] == ("ssim", pytest.approx(1.0))
    assert scores["fresnel"] == ("mae", pytest.approx(0.0))
    moved = load_buffers(refs[1].path, same.keys())
    worse = score_effects(same, moved)
    assert worse["composite"][1] < 0.999 and worse["fresnel"][1] > 0.0


@pytest.mark.mitsuba
@pytest.mark.slow
def test_second_run_renders_no_reference(tmp_path, capsys, monkeypatch):
    import reference

    calls = []
    real_render = reference.render_reference

    def counted(*args, **kwargs):
        calls.append(kwargs.get("size"))
        return real_render(*args, **kwargs)

    monkeypatch.setattr(reference, "render_reference", counted)
    args = ["video", "pool", "--segments", "comparison", "--size", "x".join(map(str, VIDEO)),
            "--fps", "2", "--seconds", "1", "--reference-frames", "1",
            "--cache", str(tmp_path / "cache"), "--no-progress"]
    assert main([*args, "--out", str(tmp_path / "first.mp4")]) == 0
    first = capsys.readouterr().out
    assert calls == [panel_size(VIDEO)]
    assert re.search(r"reference frames: 1 rendered, 0 reused", first)
    assert main([*args, "--out", str(tmp_path / "second.mp4")]) == 0
    second = capsys.readouterr().out
    assert len(calls) == 1, "the cached reference must not be rendered again"
    assert re.search(r"reference frames: 0 rendered, 1 reused", second)
    assert (tmp_path / "second.mp4").stat().st_size > 0
