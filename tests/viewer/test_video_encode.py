"""``viewer.encode``: an H.264 MP4 that decodes with the size, frame count, frame rate and
colours written; odd sizes refused; an interruption keeps a playable partial file and no OUT."""

from __future__ import annotations

import gc
import warnings

import imageio.v2 as imageio
import numpy as np
import pytest

from viewer.encode import VideoSizeError, VideoWriter, check_video_size, partial_path

SIZE = (96, 64)
COLOURS = ((0.8, 0.1, 0.1), (0.1, 0.8, 0.1), (0.1, 0.1, 0.8))


def solid_frames(count: int) -> list[np.ndarray]:
    width, height = SIZE
    return [np.broadcast_to(np.float32(COLOURS[i % 3]), (height, width, 3)).copy()
            for i in range(count)]


def decoded(path) -> tuple[list[np.ndarray], dict]:
    """Every frame of a video file and its metadata, read with imageio. Its ffmpeg reader
    leaves pipes to the garbage collector, which warns (a ResourceWarning, raised as an
    error by the suite's settings): they are collected here, with that one warning off."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResourceWarning)
        with imageio.get_reader(path) as reader:
            frames = [reader.get_data(i) for i in range(reader.count_frames())]
            meta = reader.get_meta_data()
        gc.collect()
    return frames, meta


def test_video_decodes_with_its_size_frame_count_fps_and_colours(tmp_path):
    out = tmp_path / "solid.mp4"
    frames = solid_frames(7)
    with VideoWriter(out, SIZE, fps=3) as video:
        for frame in frames:
            video.write(frame)
    assert video.frames_written == 7
    images, meta = decoded(out)
    assert len(images) == 7
    assert meta["fps"] == pytest.approx(3.0)
    assert meta["codec"] == "h264" and meta["pix_fmt"].startswith("yuv420p")
    assert images[0].shape == (SIZE[1], SIZE[0], 3)
    for image, frame in zip(images, frames):
        # Solid colours survive yuv420p within a few code values.
        assert np.abs(image.mean(axis=(0, 1)) - frame[0, 0] * 255).max() < 8
    assert not list(tmp_path.glob(".*tmp*")), "the temporary file must be renamed"


@pytest.mark.parametrize("size", [(97, 64), (96, 63), (1, 2)])
def test_odd_sizes_are_refused_with_one_line(size):
    with pytest.raises(VideoSizeError) as error:
        check_video_size(size)
    assert "\n" not in str(error.value) and "even" in str(error.value)


def test_a_frame_of_another_size_is_a_bug_not_a_video(tmp_path):
    with VideoWriter(tmp_path / "x.mp4", SIZE, fps=2) as video:
        with pytest.raises(ValueError, match="96x64"):
            video.write(np.zeros((64, 98, 3), np.float32))
        video.write(solid_frames(1)[0])
    assert len(decoded(tmp_path / "x.mp4")[0]) == 1


def test_interruption_keeps_the_frames_as_a_partial_video(tmp_path):
    out = tmp_path / "cut.mp4"
    with pytest.raises(KeyboardInterrupt):
        with VideoWriter(out, SIZE, fps=4) as video:
            for frame in solid_frames(3):
                video.write(frame)
            raise KeyboardInterrupt
    assert not out.exists()
    images, _ = decoded(partial_path(out))
    assert len(images) == 3


def test_an_error_leaves_no_file(tmp_path):
    out = tmp_path / "failed.mp4"
    with pytest.raises(RuntimeError):
        with VideoWriter(out, SIZE, fps=4) as video:
            video.write(solid_frames(1)[0])
            raise RuntimeError("a bug")
    assert list(tmp_path.iterdir()) == []
