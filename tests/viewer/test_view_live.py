"""``viewer.live.LiveView``: the same buffers as ``render_buffers`` for the same scene, size,
variants, time and camera, after the view has been moved, re-timed and switched between
variant sets (so stale uniforms, matrices or pipelines would show), and every view displays."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from realtime.presets import resolve_preset
from realtime.render import render_buffers
from scene.loading import load_scene
from viewer.live import VIEWS, LiveView

pytestmark = pytest.mark.gl
SIZE = (96, 72)


def moved(scene, seconds, position, target, fov_deg):
    camera = dataclasses.replace(scene.camera, position=position, target=target,
                                 fov_deg=fov_deg)
    water = dataclasses.replace(scene.water, time=seconds)
    return dataclasses.replace(scene, camera=camera, water=water)


def test_live_view_equals_render_buffers(gl):
    scene = load_scene("pool")
    live = LiveView(gl, scene, SIZE, "best", geometry="grid")
    try:
        live.draw()  # the start state, so that what follows must overwrite it
        live.set_variants({"fresnel": "schlick"})
        live.set_time(2.75)
        live.set_camera((3.0, 2.5, 4.0), (0.0, -0.5, 0.0), fov_deg=55.0)
        timings = live.draw()
        got = live.buffers()
        assert live.scene.water.time == 2.75
        assert live.scene.camera.position == (3.0, 2.5, 4.0)
        assert live.variants["fresnel"] == "schlick" and live.variants["caustics"] == "seed"
        live.set_variants("best")  # built before the move: its matrices must follow too
        live.draw()
        got_best = live.buffers()
    finally:
        live.release()
    assert timings["total"] > 0 and "final" in timings
    expected, _ = render_buffers(moved(scene, 2.75, (3.0, 2.5, 4.0), (0.0, -0.5, 0.0), 55.0),
                                 size=SIZE, variants={"fresnel": "schlick"}, geometry="grid",
                                 warm_frames=1)
    assert sorted(got) == sorted(expected)
    for name in expected:
        np.testing.assert_array_equal(got[name], expected[name], err_msg=name)
    best, _ = render_buffers(moved(scene, 2.75, (3.0, 2.5, 4.0), (0.0, -0.5, 0.0), 55.0),
                             size=SIZE, variants=resolve_preset("best"), geometry="grid",
                             warm_frames=1)
    for name in best:
        np.testing.assert_array_equal(got_best[name], best[name], err_msg=name)
    # The moved camera and time must matter, or the equality above proves nothing.
    start, _ = render_buffers(scene, size=SIZE, variants={"fresnel": "schlick"},
                              geometry="grid", warm_frames=1)
    assert np.abs(start["final"] - expected["final"]).mean() > 1e-3


def test_every_view_displays(gl):
    live = LiveView(gl, load_scene("pool"), SIZE, None, geometry="grid")
    try:
        live.draw()
        shown = {view: live.image(view) for view in VIEWS}
        final_png = live.image("final")
        buffers = live.buffers()
    finally:
        live.release()
    from scene.images import tonemap

    np.testing.assert_allclose(final_png, tonemap(buffers["final"]).astype(np.float32))
    for view, image in shown.items():
        assert image.shape == (SIZE[1], SIZE[0], 3) and image.dtype == np.float32, view
        assert np.isfinite(image).all() and image.min() >= 0.0 and image.max() <= 1.0, view
        assert image.std() > 0.0, view  # not a blank frame
    assert not np.array_equal(shown["wireframe"], shown["final"])
    for a, b in [("final", "reflection"), ("caustic_map", "shadow_map"),
                 ("fresnel", "absorption")]:
        assert not np.array_equal(shown[a], shown[b])
    with pytest.raises(ValueError, match="unknown view"):
        LiveView.image(live, "nope")
