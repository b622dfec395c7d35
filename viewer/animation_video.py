"""``waterbench video --compare``: a study's animation as real-time | reference | error map, one
video frame per animation frame, from the cached renders, with the scores written on it.

Each frame shows one effect's buffer from the real-time render, from the frame's first
reference seed and the error map between them (``viewer.comparison``'s: magma, from 0 to
``ERROR_SCALE``): image effects tone-mapped (``scene.images.tonemap``, the values the LDR
metrics see), scalar maps as grey from 0 to their range (``Effect.value_range``, shown
sRGB-encoded; the error is of the linear grey), the geometry as its normals (n / 2 + 1/2).
Outside the effect's mask (where either side lacks it) the panels are dimmed and the error is
0. Small renders are enlarged by a whole factor (nearest pixel) until a panel is at least
``MIN_PANEL_HEIGHT`` tall. Below the panels: the scene, effect, variant, time and frame; the
frame's score in the effect's primary metric with its noise floor and the running mean over
the frames so far; the animation's temporal scores (flicker, and JOD where the study has it)
with their floors.

Example::

    summary = write_animation_video(frames, "pool.mp4", fps=12.0, effect="composite",
                                    title="pool composite seed", metric="ssim",
                                    temporal={"flicker": (0.012, 0.004)})
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from experiments.measure.effects import EFFECTS, Effect, effect_mask, load_buffers
from experiments.runs.progress import StudyProgress
from scene.images import srgb_encode, tonemap
from viewer.comparison import ERROR_SCALE
from viewer.encode import VideoWriter
from viewer.text import MARGIN, draw_lines, font_size_for

MIN_PANEL_HEIGHT = 180  # px: smaller renders are enlarged to at least this
DIM = 0.3  # outside the mask, the panels keep this much of their brightness
LINE_HEIGHT = 1.5  # of the font size, the band's room per line of text
TEXT_LINES = 3


@dataclass(frozen=True)
class ComparedFrame:
    time: float  # water time t (s)
    realtime_dir: Path
    reference_dir: Path
    score: float  # the effect's primary metric at this frame
    floor: float  # its noise floor


@dataclass
class AnimationVideoSummary:
    path: Path
    size: tuple[int, int]
    frames: int
    fps: float
    wall_s: float


def shown_stem(effect: Effect) -> str:
    """The buffer a panel shows: the effect's own, the normals for the geometry."""
    return "normal" if effect.kind == "geometry" else effect.buffer


def stems(effect: Effect) -> set[str]:
    return {shown_stem(effect)} | ({effect.mask} if effect.mask else set())


def compared_values(effect: Effect, buffers: dict) -> np.ndarray:
    """The values the error map compares, in [0, 1], (H, W, 3): tone-mapped images, scalar
    maps over their range, normals as n / 2 + 1/2."""
    if effect.kind == "geometry":
        return np.clip(np.asarray(buffers["normal"], np.float64) * 0.5 + 0.5, 0.0, 1.0)
    image = np.asarray(buffers[effect.buffer], np.float64)
    if image.ndim == 2:
        image = np.repeat(image[..., None], 3, -1)
    if effect.kind == "image":
        return tonemap(image)
    return np.clip(np.nan_to_num(image) / effect.value_range, 0.0, 1.0)


def shown(effect: Effect, values: np.ndarray) -> np.ndarray:
    """Compared values as display values: a scalar map's grey sRGB-encoded, as a PNG of a
    linear map would be (E / E_sun = 1 of a range of 4 shows as mid-grey, not near black)."""
    return srgb_encode(values) if effect.kind == "scalar" else values


def panels(effect: Effect, test: dict, reference: dict) -> list[np.ndarray]:
    """Real-time, reference and error map of one frame, display RGB (H, W, 3) each."""
    from matplotlib import colormaps  # heavy: only when a video is made

    a, b = compared_values(effect, test), compared_values(effect, reference)
    mask = effect_mask(effect, test, [reference])
    error = np.abs(a - b).mean(-1)
    a, b = shown(effect, a), shown(effect, b)
    if mask is not None:
        error = np.where(mask, error, 0.0)
        keep = np.where(mask[..., None], 1.0, DIM)
        a, b = a * keep, b * keep
    return [a, b, colormaps["magma"](np.clip(error / ERROR_SCALE, 0.0, 1.0))[..., :3]]


def error_label(effect: Effect) -> str:
    """The error map's caption, its brightest colour in the effect's own units: tone-mapped
    values for images, the map's unit for scalars, the normal's components for geometry."""
    unit = {"image": 1.0, "scalar": effect.value_range, "geometry": 2.0}[effect.kind]
    return f"error |difference|, 0-{ERROR_SCALE * unit:g}"


def scale_for(height: int) -> int:
    return max(1, math.ceil(MIN_PANEL_HEIGHT / max(height, 1)))


def _even(value: int) -> int:
    return value + value % 2


def frame_size(render_size, lines: int = TEXT_LINES) -> tuple[int, int]:
    """(width, height) of the video for renders of ``render_size`` (width, height)."""
    width, height = render_size
    scale = scale_for(height)
    band = math.ceil(lines * LINE_HEIGHT * font_size_for(height * scale)) + 2 * MARGIN
    return _even(3 * width * scale), _even(height * scale + band)


def compose(images: list[np.ndarray], labels: list[str], lines: list[str],
            size: tuple[int, int]) -> np.ndarray:
    """The three panels side by side (enlarged), labelled, the text band below them."""
    width, height = size
    scale = scale_for(images[0].shape[0])
    frame = np.zeros((height, width, 3), np.float32)
    small = max(8, font_size_for(images[0].shape[0] * scale) - 2)
    for k, (image, label) in enumerate(zip(images, labels)):
        big = np.repeat(np.repeat(np.asarray(image, np.float32), scale, 0), scale, 1)
        big = draw_lines(big, [label], corner="top-left", size=small)
        h, w = big.shape[:2]
        frame[:h, k * w:(k + 1) * w] = big
    top = images[0].shape[0] * scale
    frame[top:] = draw_lines(frame[top:], lines, corner="top-left", size=font_size_for(top))
    return frame


def _number(value: float) -> str:
    return "n/a" if not math.isfinite(value) else f"{value:.4g}"


def text_lines(title: str, index: int, frames, metric: str, temporal: dict) -> list[str]:
    frame = frames[index]
    seen = [f.score for f in frames[:index + 1] if math.isfinite(f.score)]
    mean = _number(float(np.mean(seen))) if seen else "n/a"
    timing = f"t = {frame.time:.3f} s, frame {index + 1} of {len(frames)}"
    score = (f"{metric} {_number(frame.score)} (floor {_number(frame.floor)}), running mean "
             f"of {index + 1}: {mean}")
    whole = " | ".join(f"{'JOD' if name == 'jod' else name} {_number(value)} (floor "
                       f"{_number(floor)})" for name, (value, floor) in temporal.items())
    return [f"{title}: {timing}", score, whole or "no temporal score in the results"]


def write_animation_video(frames, out, fps: float, effect: str, title: str, metric: str,
                          temporal: dict, variant: str = "seed",
                          progress: bool = True) -> AnimationVideoSummary:
    """The MP4 ``out`` of ``frames`` (``ComparedFrame``, in time order) of ``effect``;
    ``temporal`` maps a temporal metric to its (score, noise floor)."""
    chosen = EFFECTS[effect]
    needed = stems(chosen)
    first = load_buffers(frames[0].realtime_dir, {shown_stem(chosen)})
    height, width = np.asarray(first[shown_stem(chosen)]).shape[:2]
    size = frame_size((width, height))
    labels = [f"real-time ({variant})", "reference (first seed)", error_label(chosen)]
    start = time.perf_counter()
    with StudyProgress(len(frames), enabled=progress) as bar, \
            VideoWriter(out, size, fps) as writer:
        for index, frame in enumerate(frames):
            label = f"frame t={frame.time:g} s"
            bar.start(label)
            test = load_buffers(frame.realtime_dir, needed)
            reference = load_buffers(frame.reference_dir, needed)
            lines = text_lines(title, index, frames, metric, temporal)
            writer.write(compose(panels(chosen, test, reference), labels, lines, size))
            bar.finish(label)
    return AnimationVideoSummary(Path(out), size, len(frames), fps,
                                 time.perf_counter() - start)
