"""`waterbench video`: a short video decodes with the requested size, frame count and frame
rate; its segments differ from each other and the water moves; captions are drawn (a frame
with its caption differs from the same frame without, in the caption's band only); bad
options are one line and exit 2, before anything is written."""

from __future__ import annotations

import numpy as np
import pytest

from scene.loading import load_scene
from tests.viewer.test_video_encode import decoded
from viewer.segments import choose_segments, frame_counts
from viewer.video import LiveViews, walkthrough_frames
from waterbench.cli import main

pytestmark = pytest.mark.gl
SIZE = (96, 64)
FPS, SECONDS = 4, 2
CHOSEN = "phong,waves,shadows"


@pytest.fixture(scope="module")
def short_video(tmp_path_factory):
    from realtime.context import get_context
    from realtime.errors import ContextError

    try:
        get_context()
    except ContextError as error:
        pytest.skip(str(error))
    out = tmp_path_factory.mktemp("video") / "short.mp4"
    status = main(["video", "pool", "--out", str(out), "--size", "x".join(map(str, SIZE)),
                   "--fps", str(FPS), "--seconds", str(SECONDS), "--segments", CHOSEN,
                   "--no-reference", "--no-progress"])
    assert status == 0
    return decoded(out)


def test_short_video_has_the_requested_size_frame_count_and_fps(short_video):
    frames, meta = short_video
    assert len(frames) == FPS * SECONDS
    assert meta["fps"] == pytest.approx(FPS)
    assert meta["size"] == SIZE
    assert all(frame.shape == (SIZE[1], SIZE[0], 3) for frame in frames)


def test_segments_differ_from_each_other(short_video):
    frames, _ = short_video
    counts = frame_counts(choose_segments(CHOSEN), FPS * SECONDS)
    starts = np.cumsum([0] + counts[:-1])
    firsts = [frames[i].astype(np.float64) for i in starts]
    for a in range(len(firsts)):
        for b in range(a + 1, len(firsts)):
            assert np.abs(firsts[a] - firsts[b]).mean() > 5.0, (a, b)


def test_the_water_moves_between_frames(gl):
    segment = choose_segments("reflection")[0]
    views = LiveViews(gl, load_scene("pool"), SIZE)
    try:
        first, second = list(walkthrough_frames(views, segment, 2, 0, fps=4))
    finally:
        views.release()
    assert np.abs(first - second).max() > 0.05


def test_a_captioned_frame_differs_from_the_same_frame_without(gl):
    segment = choose_segments("refraction")[0]
    views = LiveViews(gl, load_scene("pool"), (192, 128))
    try:
        frames = walkthrough_frames(views, segment, 3, 0, fps=4)
        captioned = next(frames)
        bare = views.live.image(segment.steps[0].view)  # the state of that very frame
        frames.close()
    finally:
        views.release()
    changed = np.abs(captioned - bare).max(axis=-1) > 1e-6
    rows, cols = np.nonzero(changed)
    assert changed.sum() > 200, "the caption must be drawn"
    # Only the caption's band in the top-left corner changes; the picture is untouched.
    assert rows.max() < 128 // 2 and cols.min() < 16
    assert not changed[100:].any()


def run(capsys, *args) -> tuple[int, str]:
    status = main(["video", "pool", *args])
    return status, capsys.readouterr().err.strip()


@pytest.mark.parametrize("segments", ["phong,bogus", "nothing"])
def test_unknown_segment_is_one_line_listing_the_names(tmp_path, capsys, segments):
    out = tmp_path / "x.mp4"
    status, err = run(capsys, "--out", str(out), "--segments", segments, "--no-progress")
    assert status == 2
    assert len(err.splitlines()) == 1 and "phong" in err and "comparison" in err
    assert not out.exists()


@pytest.mark.parametrize("size, says", [("97x64", "even"), ("big", "512x512"),
                                        ("0x64", "512x512")])
def test_bad_size_is_one_line(tmp_path, capsys, size, says):
    out = tmp_path / "x.mp4"
    status, err = run(capsys, "--out", str(out), "--size", size, "--no-progress")
    assert status == 2 and len(err.splitlines()) == 1 and says in err
    assert not out.exists()


@pytest.mark.parametrize("args, says", [
    (["--fps", "0"], "--fps"), (["--seconds", "nan"], "--seconds"),
    (["--seconds", "0.5", "--fps", "2"], "fewer than"),
    (["--set", "realtime.shadow_bias=-1"], "shadow_bias"),
    (["--reference-frames", "0"], "--reference-frames"),
])
def test_other_bad_options_are_one_line(tmp_path, capsys, args, says):
    status, err = run(capsys, "--out", str(tmp_path / "x.mp4"), "--no-progress", *args)
    assert status == 2 and len(err.splitlines()) == 1 and says in err
