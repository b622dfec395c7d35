"""The pool with a square pier post through its wavy water (``tests/pier_post.py``, the scene
that once made the reference's view non-finite): every buffer of the real-time render is
finite, with both presets and both geometry paths, and the post is in the picture."""

from __future__ import annotations

import numpy as np
import pytest

from tests.pier_post import PIER_POST, pier_post_scene

pytestmark = pytest.mark.gl


@pytest.mark.parametrize(("preset", "geometry"), [("seed", "grid"), ("seed", "tessellation"),
                                                  ("best", "grid")])
def test_every_buffer_of_the_pier_post_scene_is_finite(gl, preset, geometry):
    from realtime.presets import resolve_preset
    from realtime.render import effect_buffers, timed_run

    scene = pier_post_scene()
    run = timed_run(gl, scene, (48, 48), resolve_preset(preset), geometry, frames=1,
                    read=lambda pipeline: effect_buffers(pipeline.frame.textures))
    buffers = run["read"]
    for name, image in buffers.items():
        assert np.isfinite(image).all(), name
    # the post's faces above the water are seen straight (solid pixels inside its footprint)
    centre, size = np.asarray(PIER_POST["center"]), np.asarray(PIER_POST["size"])
    p = buffers["position"]
    on_post = (np.all(np.abs(p - centre) <= size / 2 + 1e-3, axis=-1)
               & (buffers["water_mask"] < 0.5) & (p[..., 1] > 0.1))
    assert on_post.sum() >= 4
