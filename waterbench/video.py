"""`waterbench video SCENE --out demo.mp4`: the demonstration video (``viewer.video``); and
`waterbench video --compare STUDY_OUT --out F.mp4`: a study's animation as real-time |
reference | error map (``waterbench.video_compare``), with ``--scene``, ``--effect``,
``--variant`` and ``--fps`` (default the animation's); the walk-through's other options do
not apply to it.

Options: ``--size WxH`` (even; default 640x360), ``--fps`` (default 24), ``--seconds``
(default 45), ``--segments name,name`` (default all, see ``viewer.segments``), ``--set
KEY=VALUE`` (scene overrides, as on ``render realtime``), ``--no-reference`` (leave out the
closing comparison, which needs Mitsuba), ``--reference-frames N`` (reference times in the
comparison, default 3), ``--cache DIR`` (the render cache of the reference frames, default the
default study's ``results/default/renders``), ``--no-progress``. Every mistake (an unknown
segment, an odd size, no GL context) is one line on stderr and exit status 2.

Example::

    waterbench video pool --out demo.mp4
    waterbench video pool --out short.mp4 --size 320x180 --fps 12 --seconds 8 \\
        --segments waves,fresnel,shadows --set realtime.shadow_map_size=1024
    waterbench video --compare results/animation --scene pond --effect caustics --out pond.mp4
"""

from __future__ import annotations

import math
from pathlib import Path

import typer

from realtime.texture_memory import check_fits
from scene.errors import UserError
from scene.loading import load_scene
from viewer.encode import check_video_size
from viewer.segments import choose_segments, frame_counts, segment_names
from viewer.video import (
    DEFAULT_CACHE,
    DEFAULT_FPS,
    DEFAULT_REFERENCE_FRAMES,
    DEFAULT_SECONDS,
    DEFAULT_SIZE,
    VideoOptions,
    make_video,
)
from waterbench.options import parse_size
from waterbench.overrides import apply_sets, set_option
from waterbench.video_compare import compare_video

app = typer.Typer()  # its one command joins the top level: `waterbench video`


class VideoOptionError(UserError):
    """A malformed ``waterbench video`` option."""


def positive_number(text: str, option: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or value <= 0:
        raise VideoOptionError(f"{option} must be a positive number, got {text!r}")
    return value


@app.command("video")
def video(
    scene: str = typer.Argument(None, help="shipped scene name or TOML file (the "
                                           "walk-through; not with --compare)"),
    out: Path = typer.Option(..., "--out", help="MP4 file to write"),
    compare: Path = typer.Option(None, "--compare", metavar="STUDY_OUT",
                                 help="a study output with an animation: its cached frames "
                                      "as real-time | reference | error"),
    compare_scene: str = typer.Option(None, "--scene",
                                      help="--compare: the animated scene (default the first)"),
    effect: str = typer.Option(None, "--effect",
                               help="--compare: the effect shown (default composite)"),
    variant: str = typer.Option(None, "--variant",
                                help="--compare: the variant shown (default seed)"),
    size: str = typer.Option("x".join(map(str, DEFAULT_SIZE)), "--size",
                             help="WxH, both even"),
    fps: str = typer.Option(None, "--fps",
                            help=f"frames per second (default {DEFAULT_FPS:g}; with "
                                 "--compare the animation's)"),
    seconds: str = typer.Option(f"{DEFAULT_SECONDS:g}", "--seconds",
                                help="length of the video (s)"),
    segments: str = typer.Option(None, "--segments", metavar="NAME,NAME",
                                 help=f"parts to show: {', '.join(segment_names())}"),
    sets: list[str] = set_option(),
    reference: bool = typer.Option(True, "--reference/--no-reference",
                                   help="end with real-time | reference | error"),
    reference_frames: str = typer.Option(str(DEFAULT_REFERENCE_FRAMES),
                                         "--reference-frames",
                                         help="reference times in the comparison"),
    cache: Path = typer.Option(DEFAULT_CACHE, "--cache",
                               help="render cache of the reference frames"),
    progress: bool = typer.Option(True, "--progress/--no-progress"),
) -> None:
    """Render the walk-through of the real-time techniques as an H.264 MP4 (or, with
    --compare, a study's animation as real-time | reference | error)."""
    if compare is not None:
        if scene is not None:
            raise VideoOptionError(f"give a SCENE or --compare, not both (got {scene!r} and "
                                   f"--compare {compare})")
        compare_video(compare, out, compare_scene, effect, variant,
                      None if fps is None else positive_number(fps, "--fps"), progress)
        return
    for name, given in (("--scene", compare_scene), ("--effect", effect),
                        ("--variant", variant)):
        if given is not None:
            raise VideoOptionError(f"{name} needs --compare STUDY_OUT (the walk-through takes "
                                   "its scene as the argument SCENE)")
    if scene is None:
        raise VideoOptionError("give a SCENE to film, or --compare STUDY_OUT")
    chosen_size = check_video_size(parse_size(size))
    rate = positive_number(f"{DEFAULT_FPS:g}" if fps is None else fps, "--fps")
    length = positive_number(seconds, "--seconds")
    if not reference_frames.isdigit() or int(reference_frames) < 1:
        raise VideoOptionError(f"--reference-frames must be a positive integer, got "
                               f"{reference_frames!r}")
    chosen = choose_segments(segments, reference=reference)
    frame_counts(chosen, round(length * rate))  # too few frames: one line before any work
    loaded = apply_sets(load_scene(scene), sets)
    check_fits(loaded, chosen_size)
    summary = make_video(loaded, out, VideoOptions(
        size=chosen_size, fps=rate, seconds=length, segments=tuple(chosen),
        reference_frames=int(reference_frames), cache_dir=cache, progress=progress))
    w, h = summary.size
    typer.echo(f"{summary.path}: {summary.frames} frames {w}x{h} at {summary.fps:g} fps "
               f"({summary.seconds:.1f} s) in {summary.wall_s:.1f} s, "
               f"{summary.wall_s / summary.seconds:.1f} s per second of footage")
    if any(s.name == "comparison" for s in chosen):
        typer.echo(f"reference frames: {summary.references_rendered} rendered, "
                   f"{summary.references_reused} reused (cache {cache}) in "
                   f"{summary.reference_s:.1f} s")
