"""Headless viewer: play N frames of a ``viewer.session.ViewerSession`` through the EGL context
and write each as a PNG with its HUD, for tests and scripts.

Frame i (from 0) first applies the i-th scripted key (``--keys "f,1,space"``: one key per
frame, in order; frames after the last key get none), then draws, then the water clock moves
by ``seconds_per_frame`` (1/30 s by default, scripted time, so that runs are reproducible).
Frames are ``frame_0000.png``, ``frame_0001.png``... in ``out_dir``, each written whole under
its final name (``scene.files.atomic_write``), so an interruption keeps every finished frame.
A reference started by ``t`` is waited for before the next frame is drawn, so the frame after
it shows the comparison. ``escape`` ends the run early.

Example::

    ms = play(session, frames=10, out_dir="out/view", keys=["1", "v"])
    sum(ms) / len(ms)     # the HUD's mean frame time (ms)
"""

from __future__ import annotations

import time
from pathlib import Path

from scene.errors import UserError
from scene.images import write_display_png

SECONDS_PER_FRAME = 1.0 / 30.0
REFERENCE_POLL_SECONDS = 0.05


def frame_path(out_dir, index: int) -> Path:
    return Path(out_dir) / f"frame_{index:04d}.png"


def play(session, frames: int, out_dir, keys=(), seconds_per_frame: float = SECONDS_PER_FRAME,
         on_frame=None) -> list[float]:
    """Play ``frames`` frames; returns each drawn frame's pipeline time (the HUD's ms)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    keys = list(keys)
    frame_ms = []
    for index in range(frames):
        if index < len(keys):
            session.press(keys[index])
            if session.quit_requested:
                break
            wait_for_reference(session)
        image = session.frame()
        if session.comparison is None:
            frame_ms.append(session.last_timings["total"])
        write_display_png(frame_path(out, index), image)
        if on_frame is not None:
            on_frame(index, image)
        session.advance(seconds_per_frame)
    return frame_ms


def wait_for_reference(session) -> None:
    """Block until the session's reference job (if any) has finished."""
    if session.job is None:
        return
    while session.job.poll() == "running":
        time.sleep(REFERENCE_POLL_SECONDS)
    if session.job.state == "failed":
        raise UserError(session.job.progress_line())
