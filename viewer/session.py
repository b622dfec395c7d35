"""The viewer's state and its key handler, shared by the window and the headless player.

A ``ViewerSession`` holds one ``viewer.live.LiveView``, the camera rig (``viewer.orbit``), the
water clock (time in seconds, paused or not, a speed factor), the view shown, the HUD switches
and at most one reference job (``viewer.reference_job``). ``press(name)`` carries out the key
map's action (``viewer.keys.KEYS``); ``advance(seconds)`` moves the water clock by wall or
scripted time; ``frame()`` draws the pipeline once and returns the displayed frame, float32
(h, w, 3) display RGB in [0, 1] with the HUD drawn in (``viewer.hud``). While a comparison is
open the frame is real-time | reference | error, three times as wide, and the pipeline is not
drawn.

Example::

    session = ViewerSession(LiveView(ctx, scene, (256, 256)), scene)
    session.press("1")            # next geometry variant
    session.advance(1 / 30)
    rgb = session.frame()
"""

from __future__ import annotations

import dataclasses
import math
import sys

import numpy as np

from realtime.presets import PRESETS
from realtime.variants import effect_variants
from viewer import hud
from viewer.keys import BY_NAME, MOVE_STEP_SECONDS, help_text
from viewer.live import VIEWS
from viewer.orbit import OrbitCamera, camera_toml
from viewer.reference_job import DEFAULT_RENDERER, ReferenceJob, side_by_side

PRESET_ORDER = ("seed", "best")


class ViewerSession:
    def __init__(self, live, scene, *, start_time: float | None = None, show_hud: bool = True,
                 reference_quality="preview", reference_renderer: str | None = None,
                 echo=None):
        self.live = live
        self.base_scene = scene
        self.rig = OrbitCamera.from_camera(scene.camera)
        self.time = float(scene.water.time if start_time is None else start_time)
        self.paused, self.speed = False, 1.0
        self.view = "final"
        self.show_hud, self.show_help = show_hud, False
        self.reference_quality = reference_quality
        self.reference_renderer = reference_renderer
        self.echo = echo or (lambda text: print(text, flush=True, file=sys.stdout))
        self.job = None
        self.job_frame: dict | None = None  # the real-time side of the job's frame
        self.comparison: dict | None = None  # image and scores, while shown
        self.last_timings: dict[str, float] = {}
        self.quit_requested = False

    # -- key handling -----------------------------------------------------------------------
    def press(self, name: str) -> None:
        """Carry out the key map's action of the key ``name`` (a name of ``viewer.keys``)."""
        key = BY_NAME[name]
        getattr(self, f"_do_{key.action}")(key.argument)

    def _do_move(self, axes, seconds: float = MOVE_STEP_SECONDS) -> None:
        forward, right, up = axes
        self.rig.move(forward, right, up, seconds)

    def hold(self, name: str, seconds: float) -> None:
        """A movement key held down for ``seconds`` (the window calls this every frame)."""
        self._do_move(BY_NAME[name].argument, seconds)

    def _do_orbit(self, degrees) -> None:
        self.rig.orbit(math.radians(degrees[0]), math.radians(degrees[1]))

    def drag(self, dx_pixels: float, dy_pixels: float) -> None:
        """Mouse drag: a drag across the frame's width turns the camera half a turn."""
        per_pixel = math.pi / max(self.live.size[0], 1)
        self.rig.orbit(dx_pixels * per_pixel, -dy_pixels * per_pixel)

    def _do_zoom(self, factor: float) -> None:
        self.rig.zoom(factor)

    def _do_toggle_mode(self, _) -> None:
        self.rig.toggle_mode()

    def _do_reset_camera(self, _) -> None:
        self.rig = OrbitCamera.from_camera(self.base_scene.camera)

    def camera(self):
        """The current camera as a ``scene.model.Camera`` (the scene's up and resolution)."""
        fov = self.live.scene.camera.fov_deg
        return dataclasses.replace(self.base_scene.camera,
                                   position=tuple(float(v) for v in self.rig.eye()),
                                   target=tuple(float(v) for v in self.rig.look_at()),
                                   fov_deg=fov)

    def _do_print_camera(self, _) -> None:
        self.echo(camera_toml(self.camera()))

    def _do_pause(self, _) -> None:
        self.paused = not self.paused

    def _do_step(self, seconds: float) -> None:
        self.paused = True
        self.time += seconds

    def _do_speed(self, factor: float) -> None:
        self.speed = min(64.0, max(1.0 / 64.0, self.speed * factor))

    def advance(self, seconds: float) -> None:
        """Let ``seconds`` of wall (or scripted) time pass for the water clock."""
        if not self.paused:
            self.time += seconds * self.speed

    def _do_cycle_variant(self, effect: str) -> None:
        names = effect_variants()[effect]
        current = self.live.variants[effect]
        chosen = {**self.live.variants, effect: names[(names.index(current) + 1) % len(names)]}
        self.live.set_variants(chosen)

    def preset(self) -> str | None:
        """The preset whose variants are active, None for another mix."""
        return next((name for name in PRESET_ORDER if PRESETS[name] == self.live.variants),
                    None)

    def _do_toggle_preset(self, _) -> None:
        self.live.set_variants("best" if self.preset() == "seed" else "seed")

    def _do_next_view(self, step: int) -> None:
        self.view = VIEWS[(VIEWS.index(self.view) + step) % len(VIEWS)]

    def _do_show_view(self, view: str) -> None:
        self.view = view

    def _do_toggle_wireframe(self, _) -> None:
        self.view = "final" if self.view == "wireframe" else "wireframe"

    def _do_toggle_help(self, _) -> None:
        self.show_help = not self.show_help
        if self.show_help:
            self.echo(help_text())

    def _do_toggle_hud(self, _) -> None:
        self.show_hud = not self.show_hud

    def _do_quit(self, _) -> None:
        self.quit_requested = True

    # -- reference on demand ----------------------------------------------------------------
    def _do_reference(self, _) -> None:
        """Start the reference of the frame on screen (camera and time frozen now)."""
        if self.job is not None and self.job.poll() == "running":
            return  # one at a time; the HUD shows its progress
        self._close_job()
        self._sync_live()
        self.last_timings = self.live.draw()
        self.job_frame = {"buffers": self.live.buffers(), "variants": dict(self.live.variants)}
        self.job = ReferenceJob(self.live.scene, self.live.size, self.reference_quality,
                                renderer=self.reference_renderer or DEFAULT_RENDERER)

    def _do_close_comparison(self, _) -> None:
        self.comparison = None

    def _check_job(self) -> None:
        if self.job is None or self.job_frame is None:
            return
        if self.job.poll() == "done" and "scores" not in self.job_frame:
            buffers = self.job_frame["buffers"]
            reference = self.job.reference_buffers({"final"})["final"]
            self.job_frame["scores"] = self.job.scores(buffers)
            self.comparison = {"image": side_by_side(buffers["final"], reference),
                               "scores": self.job_frame["scores"]}

    def _close_job(self) -> None:
        if self.job is not None:
            self.job.cleanup()
        self.job, self.job_frame, self.comparison = None, None, None

    # -- frames -----------------------------------------------------------------------------
    def _sync_live(self) -> None:
        self.live.set_time(self.time)
        self.live.set_camera(self.rig.eye(), self.rig.look_at())

    def frame(self) -> np.ndarray:
        """Draw once (unless a comparison is shown) and return the displayed frame."""
        self._check_job()
        if self.comparison is not None:
            image = self.comparison["image"]
        else:
            self._sync_live()
            self.last_timings = self.live.draw()
            image = self.live.image(self.view)
        return hud.draw(image, self)

    def close(self) -> None:
        self._close_job()
        self.live.release()
