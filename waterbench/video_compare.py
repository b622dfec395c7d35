"""`waterbench video --compare STUDY_OUT`: a study's animation as real-time | reference | error.

The frames of one animated scene, effect and variant (``--scene``, ``--effect``,
``--variant``; defaults: the first scene, ``composite``, ``seed``) come from the study's cached
renders, in time order (``experiments.report.animation_clip``), at the animation's frame rate
unless ``--fps`` is given; ``viewer.animation_video`` draws and encodes them, one video frame
per animation frame. Nothing is rendered: a frame that is not in the cache is a one-line
error, like a study output without an animation or a scene that is not animated.

Example::

    waterbench video --compare results/animation --scene pond --effect caustics --out pond.mp4
"""

from __future__ import annotations

from pathlib import Path

import typer

from experiments.report.animation_clip import animation_clip
from viewer.animation_video import ComparedFrame, write_animation_video


def compare_video(study_out: Path, out: Path, scene: str | None, effect: str | None,
                  variant: str | None, fps: float | None, progress: bool) -> None:
    """Write the comparison video of ``study_out``'s animation and say what was written."""
    clip = animation_clip(study_out, scene, effect, variant)
    frames = [ComparedFrame(f.time, f.realtime_dir, f.reference_dir, f.score, f.floor)
              for f in clip.frames]
    rate = clip.fps if fps is None else fps
    summary = write_animation_video(
        frames, out, rate, clip.effect, f"{clip.scene} {clip.effect} {clip.variant}",
        clip.metric, clip.temporal, variant=clip.variant, progress=progress)
    w, h = summary.size
    scores = ", ".join(f"{'JOD' if name == 'jod' else name} {value:.4g}"
                       for name, (value, _) in clip.temporal.items())
    typer.echo(f"{summary.path}: {summary.frames} frames {w}x{h} at {rate:g} fps of "
               f"{clip.scene} {clip.effect} {clip.variant} (real-time | reference | error"
               + (f"; {scores}" if scores else "") + f") in {summary.wall_s:.1f} s")
