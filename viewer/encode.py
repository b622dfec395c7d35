"""H.264 MP4 encoding of display frames through imageio-ffmpeg (yuv420p, even sizes).

Frames are (height, width, 3) arrays, float in [0, 1] (display values, already tone-mapped and
sRGB-encoded, as ``LiveView.image`` gives them) or uint8. yuv420p stores colour at half
resolution in both directions, so H.264 in it needs an even width and height: an odd size is
refused (``VideoSizeError``) rather than silently resized. The file is written under a
temporary name beside the target and renamed when the encoder has finished, so an interrupted
run never leaves a half-written ``OUT``; ``VideoWriter.keep_partial`` instead closes what was
encoded so far as a playable ``OUT.partial.mp4``.

Example::

    with VideoWriter("demo.mp4", (640, 360), fps=24) as video:
        for frame in frames:          # float32 (360, 640, 3) in [0, 1]
            video.write(frame)
    video.frames_written              # how many frames the file holds
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from scene.errors import UserError

CODEC = "libx264"
PIXEL_FORMAT = "yuv420p"
QUALITY = 8  # imageio-ffmpeg's 0..10 scale; 8 keeps the tile grout and the caption text sharp


class VideoSizeError(UserError):
    """A video size that H.264 in yuv420p cannot hold."""


class EncoderError(UserError):
    """ffmpeg refused to write the file (a folder that cannot be written, a full disk)."""


def check_video_size(size) -> tuple[int, int]:
    """``(width, height)`` as ints, both even and at least 2; otherwise ``VideoSizeError``."""
    width, height = (int(v) for v in size)
    if width < 2 or height < 2 or width % 2 or height % 2:
        raise VideoSizeError(f"--size {width}x{height}: H.264 in yuv420p needs an even width "
                             "and height of at least 2 pixels (e.g. 640x360)")
    return width, height


def to_uint8(frame) -> np.ndarray:
    """Display values in [0, 1] (or uint8 already) -> contiguous uint8 RGB."""
    frame = np.asarray(frame)
    if frame.dtype == np.uint8:
        return np.ascontiguousarray(frame)
    values = np.nan_to_num(frame.astype(np.float32), nan=0.0)
    return np.ascontiguousarray(np.clip(values * 255.0 + 0.5, 0, 255).astype(np.uint8))


def partial_path(path) -> Path:
    path = Path(path)
    return path.with_name(f"{path.stem}.partial{path.suffix or '.mp4'}")


class VideoWriter:
    """An H.264 MP4 being written; frames must all have the size given."""

    def __init__(self, path, size, fps: float):
        import imageio_ffmpeg

        self.path = Path(path)
        self.size = check_video_size(size)
        if not fps > 0:
            raise UserError(f"--fps must be positive, got {fps}")
        self.fps = fps
        self.frames_written = 0
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._work = self.path.with_name(f".{self.path.name}.{os.getpid()}.tmp.mp4")
        # macro_block_size=2: keep the size asked for (the default 16 would rescale it).
        self._encoder = imageio_ffmpeg.write_frames(
            str(self._work), self.size, fps=fps, codec=CODEC, pix_fmt_out=PIXEL_FORMAT,
            quality=QUALITY, macro_block_size=2, ffmpeg_log_level="error")
        try:
            self._encoder.send(None)  # starts ffmpeg
        except (OSError, RuntimeError) as error:
            raise EncoderError(f"{self.path}: ffmpeg cannot start: {error}") from None

    def write(self, frame) -> None:
        pixels = to_uint8(frame)
        width, height = self.size
        if pixels.shape != (height, width, 3):
            raise ValueError(f"frame of shape {pixels.shape}, the video is {width}x{height}")
        try:
            self._encoder.send(pixels)
        except (OSError, RuntimeError) as error:
            self._discard()
            raise EncoderError(f"{self.path}: ffmpeg stopped: {error}") from None
        self.frames_written += 1

    def close(self) -> Path:
        """Finish the file and move it to ``path``; returns ``path``."""
        self._finish()
        os.replace(self._work, self.path)
        return self.path

    def keep_partial(self) -> Path | None:
        """Finish what was encoded so far as ``OUT.partial.mp4`` (None if nothing was)."""
        self._finish()
        if self.frames_written == 0:
            self._work.unlink(missing_ok=True)
            return None
        target = partial_path(self.path)
        os.replace(self._work, target)
        return target

    def _finish(self) -> None:
        if self._encoder is None:
            return
        encoder, self._encoder = self._encoder, None
        try:
            encoder.close()
        except (OSError, RuntimeError) as error:
            self._work.unlink(missing_ok=True)
            raise EncoderError(f"{self.path}: ffmpeg could not finish the file: {error}") \
                from None

    def _discard(self) -> None:
        encoder, self._encoder = self._encoder, None
        if encoder is not None:
            try:
                encoder.close()
            except (OSError, RuntimeError):
                pass
        self._work.unlink(missing_ok=True)

    def __enter__(self):
        return self

    def __exit__(self, kind, error, traceback):
        if kind is None:
            self.close()
        elif issubclass(kind, KeyboardInterrupt):
            self.keep_partial()
        else:
            self._discard()
        return False
