"""``waterbench video``: the walk-through of ``viewer.segments`` rendered into an H.264 MP4.

Every segment's frames come from a ``viewer.live.LiveView`` of the scene (``--set`` overrides
applied), one per step's scene overrides, switched between variant sets as the steps ask. The
water is animated in real time: frame k of the video shows water time ``scene.water.time +
k / fps``. The camera turns slowly about the scene camera's look-at along each segment's
``Orbit``. Each frame is captioned (``viewer.text.draw_lines``: the technique, one line of what
it does, the step). The closing comparison (``viewer.comparison``) renders its reference frames
first, through the study's render cache, so that a Mitsuba problem shows before any frame is
made and a second run renders no reference at all. A rich progress bar counts the frames and
the reference renders (``experiments.runs.progress``).

Sizes are pixels (width, height), both even; ``fps`` frames per second; ``seconds`` the
video's length, split among the chosen segments by their shares (at least one frame each).
An interruption or a user error after frames were made keeps them as ``OUT.partial.mp4``;
cached references stay in the cache.

Example::

    summary = make_video(load_scene("pool"), "demo.mp4", VideoOptions(size=(640, 360)))
    summary.wall_s / summary.seconds     # render time per second of footage
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from experiments.runs.progress import StudyProgress
from realtime.context import get_context
from realtime.presets import resolve_preset
from realtime.render import check_finite
from scene.errors import UserError
from scene.images import tonemap
from scene.loading import with_overrides
from viewer.comparison import (
    RunningScores,
    comparison_frame,
    load_reference,
    panel_size,
    prepare_references,
    reference_times,
    score_effects,
)
from viewer.encode import VideoWriter, check_video_size
from viewer.live import LiveView
from viewer.segments import (
    COMPARISON,
    SEGMENTS,
    SOLIDS,
    camera_on_orbit,
    frame_counts,
    split_frames,
)
from viewer.text import draw_lines

DEFAULT_SIZE = (640, 360)
DEFAULT_FPS = 24.0
DEFAULT_SECONDS = 45.0
DEFAULT_REFERENCE_FRAMES = 3
DEFAULT_CACHE = Path("results/default/renders")  # the default study's render cache


@dataclass(frozen=True)
class VideoOptions:
    size: tuple[int, int] = DEFAULT_SIZE
    fps: float = DEFAULT_FPS
    seconds: float = DEFAULT_SECONDS
    segments: tuple = SEGMENTS  # viewer.segments.Segment, in order
    reference_frames: int = DEFAULT_REFERENCE_FRAMES
    cache_dir: Path = DEFAULT_CACHE
    progress: bool = True


@dataclass
class VideoSummary:
    path: Path
    size: tuple[int, int]
    fps: float
    frames: int = 0
    wall_s: float = 0.0
    segment_frames: dict[str, int] = field(default_factory=dict)
    references_rendered: int = 0
    references_reused: int = 0
    reference_s: float = 0.0  # of wall_s, spent getting the reference frames

    @property
    def seconds(self) -> float:
        return self.frames / self.fps


def step_scene(scene, step):
    """The scene a step draws: its overrides, and every wave stilled where it asks."""
    overrides = dict(step.sets)
    if step.still_water:
        overrides.update({f"water.waves.{i}.amplitude": 0.0
                          for i in range(len(scene.water.waves))})
    return with_overrides(scene, overrides, source="video") if overrides else scene


def step_variants(step) -> dict[str, str]:
    return resolve_preset(step.preset, dict(step.variants))


def caption(frame, segment, label: str = "") -> np.ndarray:
    return draw_lines(frame, [segment.title, segment.line, label], corner="top-left")


def solids_image(buffers: dict) -> np.ndarray:
    """The solids as the refraction pass shaded them, the water left out: where water is in
    front, the refraction buffer (the scene behind it, which with still water and no du/dv
    offset is the straight view); elsewhere the final image, which there is the solid itself."""
    water = buffers["water_mask"][..., None] > 0.5
    return tonemap(np.where(water, buffers["refraction"], buffers["final"]))


class LiveViews:
    """One ``LiveView`` at a time: rebuilt when a step changes the scene, switched between
    variant sets otherwise."""

    def __init__(self, ctx, scene, size):
        self.ctx, self.scene, self.size = ctx, scene, size
        self.live, self.key = None, None

    def for_step(self, step):
        key = (step.sets, step.still_water)
        variants = step_variants(step)
        if self.live is None or key != self.key:
            self.release()
            self.live = LiveView(self.ctx, step_scene(self.scene, step), self.size, variants)
            self.key = key
        else:
            self.live.set_variants(variants)
        self.live.draw()  # a NaN comes from the scene's knobs: checked once per step
        check_finite(self.scene.name, self.live.buffers())
        return self.live

    def release(self) -> None:
        if self.live is not None:
            self.live.release()
            self.live = None


def draw_view(live, view: str) -> np.ndarray:
    return solids_image(live.buffers()) if view == SOLIDS else live.image(view)


def walkthrough_frames(views: LiveViews, segment, count: int, first_index: int, fps: float):
    """The captioned display frames of one walk-through segment."""
    camera = views.scene.camera
    steps = segment.steps
    done = 0
    for step, step_count in zip(steps, split_frames([1.0] * len(steps), count)):
        if step_count == 0:
            continue
        live = views.for_step(step)
        for _ in range(step_count):
            fraction = done / max(count - 1, 1)
            position, target = camera_on_orbit(camera, segment.orbit, fraction)
            live.set_camera(position, target, camera.fov_deg)
            live.set_time(views.scene.water.time + (first_index + done) / fps)
            live.draw()
            yield caption(draw_view(live, step.view), segment, step.label)
            done += 1


def comparison_frames(ctx, scene, segment, count: int, references, video_size):
    """The closing segment's frames: each reference time shown for its share of ``count``."""
    live = LiveView(ctx, scene, panel_size(video_size), "seed")
    scores = RunningScores()
    try:
        for k, (ref, shown) in enumerate(zip(references, split_frames([1.0] * len(references),
                                                                      count))):
            live.set_time(ref.time)
            live.draw()
            test, reference = live.buffers(), load_reference(ref.path)
            scores.add(score_effects(test, reference))
            if shown == 0:
                continue
            frame = comparison_frame(test, reference, scores, video_size)
            label = f"t = {ref.time:g} s ({k + 1} of {len(references)}), the scene's camera"
            frame = caption(frame, segment, label)
            for _ in range(shown):
                yield frame
    finally:
        live.release()


def make_video(scene, out, options: VideoOptions = VideoOptions()) -> VideoSummary:
    """Render ``options.segments`` of ``scene`` into the MP4 ``out``; returns the summary."""
    size = check_video_size(options.size)
    total = round(options.seconds * options.fps)
    counts = frame_counts(options.segments, total)
    summary = VideoSummary(Path(out), size, options.fps)
    wants_reference = any(s.name == COMPARISON for s in options.segments)
    ctx = get_context()
    start = time.perf_counter()
    with StudyProgress(total + (options.reference_frames if wants_reference else 0),
                       enabled=options.progress) as progress:
        references = []
        if wants_reference:
            reference_start = time.perf_counter()
            references = prepare_references(
                scene, reference_times(scene, options.reference_frames), panel_size(size),
                options.cache_dir, progress.start, progress.finish)
            summary.references_rendered = sum(r.rendered for r in references)
            summary.references_reused = len(references) - summary.references_rendered
            summary.reference_s = time.perf_counter() - reference_start
        writer = VideoWriter(out, size, options.fps)
        views = LiveViews(ctx, scene, size)
        try:
            for segment, count in zip(options.segments, counts):
                frames = (comparison_frames(ctx, scene, segment, count, references, size)
                          if segment.name == COMPARISON else
                          walkthrough_frames(views, segment, count, summary.frames,
                                             options.fps))
                for frame in frames:
                    label = f"{segment.name} frame {summary.frames + 1}"
                    progress.start(label)
                    writer.write(frame)
                    summary.frames += 1
                    progress.finish(label)
                summary.segment_frames[segment.name] = count
            writer.close()
        except (KeyboardInterrupt, UserError):
            kept = writer.keep_partial()
            if kept is not None:
                print(f"waterbench: video: the {summary.frames} frames made are kept in {kept}",
                      file=sys.stderr)
            raise
        except BaseException:
            writer.keep_partial()
            raise
        finally:
            views.release()
    summary.wall_s = time.perf_counter() - start
    return summary
