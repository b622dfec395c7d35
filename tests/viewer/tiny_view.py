"""A tiny session of the pool for the tests that press many keys.

``tiny_scene()`` is the pool with small light-space maps and a coarse water grid, so that a
frame and a new variant set cost little on software GL (the keys and the HUD do not depend on
those sizes); ``TINY_SIZE`` is the frame size. ``tiny_session(live, preset)`` opens a session
on a live view of it (the ``tiny_live`` fixture, ``conftest.py``) that starts from the preset's
variants and whose reference on demand (``t``) is the stand-in renderer of
``fake_reference``; ``end_session`` ends its reference job and leaves the live view to the
next session.
"""

from __future__ import annotations

TINY_SIZE = (48, 32)
TINY_OVERRIDES = {"realtime.shadow_map_size": 64, "realtime.caustic_map_size": 32,
                  "realtime.photon_grid": 16, "realtime.photon_map_size": 32,
                  "realtime.grid_resolution": 16}
FAKE_RENDERER = "tests.viewer.fake_reference:render"


def tiny_scene():
    from scene.loading import load_scene, with_overrides

    return with_overrides(load_scene("pool"), TINY_OVERRIDES, source="viewer tests")


def tiny_session(live, preset: str = "seed", echo=None):
    from viewer.session import ViewerSession

    live.set_variants(preset)
    return ViewerSession(live, tiny_scene(), reference_renderer=FAKE_RENDERER,
                         echo=echo or (lambda text: None))


def end_session(session) -> None:
    if session.job is not None:
        session.job.cleanup()
