"""Fixtures of the viewer tests: ``tiny_live``, a ``LiveView`` of ``tiny_view.tiny_scene()``
at ``TINY_SIZE``, shared by a module's tests (its built variant sets are reused)."""

from __future__ import annotations

import pytest

from tests.viewer.tiny_view import TINY_SIZE, tiny_scene


@pytest.fixture(scope="module")
def tiny_live(gl):
    from viewer.live import LiveView

    live = LiveView(gl, tiny_scene(), TINY_SIZE, None, "grid")
    yield live
    live.release()
