"""Reference on demand: the physically based render of the viewer's current frame in a
background process, and the side-by-side comparison once it is there.

``ReferenceJob(scene, size, quality)`` starts ``reference.render_reference`` (or another renderer
with the same signature, named ``"module:function"``, for tests) in a ``spawn`` process writing a
temporary render directory, so that the window keeps drawing. ``poll()`` never blocks:
``"running"``, ``"done"`` (``result_dir`` holds the buffers) or ``"failed"`` (``error`` is one
line). ``scores(realtime_buffers)`` gives, per effect of ``experiments.measure.effects``, its
primary metric between the real-time buffers of the frame the job was started on and the reference
(``experiments.measure.effects.compare``, the study's masks). ``side_by_side(realtime_rgb,
reference_final)`` is real-time | reference | error, the error being the mean |difference| of the
tone-mapped images in the magma colour map, scaled to its own maximum (as the study's crops figure
scales it).

Example::

    job = ReferenceJob(live.scene, live.size, "preview")
    while job.poll() == "running":
        ...  # keep drawing frames, show job.progress_line()
    scores = job.scores(frame_buffers)        # {"fresnel": ("mae", 0.04), ...}
    job.cleanup()
"""

from __future__ import annotations

import importlib
import multiprocessing
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from experiments.measure.effects import EFFECTS, buffers_needed, compare, load_buffers
from scene.images import tonemap

DEFAULT_RENDERER = "reference.render:render_reference"
ERROR_FILE = "error.txt"


def _render_in_child(renderer: str, scene, out_dir: str, size, quality, seed: int) -> None:
    """The background process: run the renderer; a failure leaves one line in error.txt."""
    module_name, _, function_name = renderer.partition(":")
    try:
        render = getattr(importlib.import_module(module_name), function_name)
        render(scene, out_dir, size=tuple(size), quality=quality, seed=seed)
    except KeyboardInterrupt:
        raise SystemExit(130) from None
    except BaseException as error:  # reported to the viewer as one line, never raised there
        message = " ".join(str(error).split()) or type(error).__name__
        Path(out_dir, ERROR_FILE).write_text(f"{type(error).__name__}: {message}")
        raise SystemExit(1) from None


class ReferenceJob:
    """One reference render of a fixed scene (camera and water time frozen at the start)."""

    def __init__(self, scene, size, quality="preview", *, seed: int = 0,
                 renderer: str = DEFAULT_RENDERER):
        self.scene, self.size, self.quality = scene, tuple(size), quality
        self.folder = Path(tempfile.mkdtemp(prefix="waterbench-view-reference-"))
        self.result_dir = self.folder / "render"
        self.error: str | None = None
        self.state = "running"
        self.started = time.perf_counter()
        self.finished: float | None = None
        context = multiprocessing.get_context("spawn")  # EGL and Dr.Jit do not survive fork
        self.process = context.Process(
            target=_render_in_child, daemon=True,
            args=(renderer, scene, str(self.result_dir), self.size, quality, seed))
        self.result_dir.mkdir()
        self.process.start()

    def poll(self) -> str:
        if self.state == "running" and not self.process.is_alive():
            self.process.join()
            self.finished = time.perf_counter()
            error_file = self.result_dir / ERROR_FILE
            if self.process.exitcode == 0 and not error_file.exists():
                self.state = "done"
            else:
                self.state = "failed"
                self.error = (error_file.read_text().strip() if error_file.exists()
                              else f"the reference process exited with {self.process.exitcode}")
        return self.state

    def seconds(self) -> float:
        return (self.finished or time.perf_counter()) - self.started

    def progress_line(self) -> str:
        name = getattr(self.quality, "name", self.quality)
        w, h = self.size
        if self.state == "running":
            spinner = "|/-\\"[int(self.seconds() * 4) % 4]
            return f"reference {name} {w}x{h}: rendering {spinner} {self.seconds():.0f} s"
        if self.state == "failed":
            return f"reference failed: {self.error}"
        return f"reference {name} {w}x{h}: done in {self.seconds():.1f} s"

    def reference_buffers(self, stems) -> dict[str, np.ndarray]:
        return load_buffers(self.result_dir, stems)

    def scores(self, realtime_buffers: dict[str, np.ndarray]) -> dict[str, tuple[str, float]]:
        """Effect -> (primary metric, score) of the real-time frame against the reference."""
        result = {}
        for name, effect in EFFECTS.items():
            metric = effect.primary_metric
            stems = buffers_needed(effect, [metric])
            reference = self.reference_buffers(stems)
            score = compare(effect, {s: realtime_buffers[s] for s in stems}, reference,
                            [metric])[metric]
            result[name] = (metric, float(score))
        return result

    def cancel(self) -> None:
        if self.process.is_alive():
            self.process.terminate()
            self.process.join(timeout=5)
        if self.state == "running":
            self.state, self.error = "failed", "cancelled"
            self.finished = time.perf_counter()

    def cleanup(self) -> None:
        """Stop the process if it still runs and delete the temporary render directory."""
        if self.process.is_alive():
            self.cancel()
        shutil.rmtree(self.folder, ignore_errors=True)


def error_map(realtime_linear: np.ndarray, reference_linear: np.ndarray) -> np.ndarray:
    """Mean |difference| of the tone-mapped images, as magma RGB in [0, 1], scaled to its max."""
    from matplotlib import colormaps

    difference = np.abs(tonemap(realtime_linear) - tonemap(reference_linear)).mean(-1)
    peak = max(float(difference.max()), 1e-6)
    return colormaps["magma"](difference / peak)[..., :3].astype(np.float32)


def side_by_side(realtime_linear: np.ndarray, reference_linear: np.ndarray) -> np.ndarray:
    """(h, 3w, 3) display RGB: real-time | reference | error map."""
    return np.concatenate([tonemap(realtime_linear).astype(np.float32),
                           tonemap(reference_linear).astype(np.float32),
                           error_map(realtime_linear, reference_linear)], axis=1)
