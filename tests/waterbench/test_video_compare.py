"""`waterbench video --compare`: from the cached frames of a synthetic animation study
(``animation_fixtures``), a video of as many frames as the animation, each with the real-time
render, the reference's first seed and the error map side by side and the scores below
(decoded back and held to the panels' known pixels); bad input is one line and exit 2."""

from __future__ import annotations

import numpy as np
import pytest

from experiments.measure import video_metric
from experiments.report.animation_clip import animation_clip
from experiments.study import runner
from experiments.study.plan import make_plan
from experiments.study.results import write_results
from experiments.study.study_file import study_from_dict
from scene.files import write_json
from scene.images import tonemap
from tests.experiments.animation_fixtures import ANIMATED, animated_buffers, fill_animated_cache
from tests.experiments.study_fixtures import VARIANTS, H, W
from tests.viewer.test_video_encode import decoded
from viewer.animation_video import frame_size, scale_for
from waterbench.cli import main

FRAMES = 4  # 0.5 s at 8 fps
STUDY = {**ANIMATED, "effects": ["fresnel", "composite"],
         "animation": {**ANIMATED["animation"], "effects": ["fresnel", "composite"]}}


@pytest.fixture(scope="module")
def animated_out(tmp_path_factory):
    """The synthetic animation study, run on its known render directories (no JOD rows)."""
    study = study_from_dict(dict(STUDY), "animated.toml", known_variants=VARIANTS)
    out = tmp_path_factory.mktemp("compare") / "out"
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(video_metric, "video_metric_unusable", lambda: "left out here")
        plan = make_plan(study, VARIANTS)
        fill_animated_cache(plan, out / "renders")
        runner.run_study(study, out, show_progress=False, variants=VARIANTS)
    return out, plan


def _panel(frame: np.ndarray, k: int) -> np.ndarray:
    """The k-th panel of a decoded frame, its label's corner left out."""
    scale = scale_for(H)
    panel = frame[:H * scale, k * W * scale:(k + 1) * W * scale].astype(np.float64) / 255
    return panel[H * scale // 3:]


def test_the_video_has_a_frame_per_animation_frame_with_three_panels(animated_out, tmp_path,
                                                                    capsys):
    out, plan = animated_out
    video = tmp_path / "pool.mp4"
    assert main(["video", "--compare", str(out), "--out", str(video), "--no-progress"]) == 0
    said = capsys.readouterr().out
    assert "4 frames" in said and "pool composite seed" in said and "flicker" in said
    frames, meta = decoded(video)
    assert len(frames) == FRAMES and meta["fps"] == pytest.approx(8.0)
    assert meta["size"] == frame_size((W, H))
    clip = animation_clip(out)
    assert (clip.scene, clip.effect, clip.variant, clip.metric) == ("pool", "composite", "seed",
                                                                    "ssim")
    scale = scale_for(H)
    for frame, shown in zip(frames, clip.frames):
        specs = {spec["key"]: spec for spec in plan.renders.values()}
        test = animated_buffers(specs[shown.realtime_dir.name.split("-", 1)[1]])["final"]
        reference = animated_buffers(specs[shown.reference_dir.name.split("-", 1)[1]])["final"]

        def big(image):
            return np.repeat(np.repeat(image, scale, 0), scale, 1)[H * scale // 3:]

        expected = [big(tonemap(test)), big(tonemap(reference))]
        for k in (0, 1):  # real-time and reference, as the LDR metrics see them
            assert np.abs(_panel(frame, k) - expected[k]).mean() < 0.03, k
        error = _panel(frame, 2)
        assert error.mean() < _panel(frame, 0).mean()  # a small error: dark magma
        assert np.abs(error[..., 2] - error[..., 1]).mean() > 0.02  # coloured, not grey
        band = frame[H * scale:].astype(np.float64)
        assert (band > 128).mean() > 0.005  # the score lines are written below


def test_a_scalar_effect_and_variant_are_chosen_by_name(animated_out, tmp_path):
    out, _ = animated_out
    video = tmp_path / "fresnel.mp4"
    assert main(["video", "--compare", str(out), "--effect", "fresnel", "--variant", "schlick",
                 "--scene", "pool", "--fps", "4", "--out", str(video), "--no-progress"]) == 0
    frames, meta = decoded(video)
    assert len(frames) == FRAMES and meta["fps"] == pytest.approx(4.0)


@pytest.mark.parametrize("arguments, message", [
    (["--scene", "pond"], "--scene pond: not animated in"),
    (["--effect", "caustics"], "--effect caustics: not animated in"),
    (["--variant", "exact"], "--variant exact: not animated in"),
    (["pool"], "give a SCENE or --compare, not both"),
])
def test_bad_input_is_one_line_and_exit_2(animated_out, tmp_path, capsys, arguments, message):
    out, _ = animated_out
    video = tmp_path / "bad.mp4"
    assert main(["video", "--compare", str(out), *arguments, "--out", str(video),
                 "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err and not video.exists()


def test_a_study_without_an_animation_is_one_line(tmp_path, capsys):
    write_results(tmp_path, [])
    write_json(tmp_path / "study.json", {"name": "still", "cache_dir": str(tmp_path)})
    assert main(["video", "--compare", str(tmp_path), "--out", str(tmp_path / "x.mp4")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "the study has no animation" in err
    assert main(["video", "--scene", "pool", "--out", str(tmp_path / "x.mp4")]) == 2
    assert "--scene needs --compare" in capsys.readouterr().err
