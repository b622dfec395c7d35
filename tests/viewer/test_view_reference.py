"""Reference on demand (key ``t``): the render runs in a background process while frames keep
coming, then real-time | reference | error is shown with that frame's per-effect scores.
The plumbing runs with a stand-in renderer (``fake_reference``, the real-time buffers with a
known Fresnel offset) that the test holds until it has drawn frames; one real Mitsuba run at a
tiny size and sample count checks the rest."""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import pytest

from scene.loading import load_scene
from tests.viewer.fake_reference import FRESNEL_OFFSET, RELEASE_FILE
from viewer.live import LiveView
from viewer.session import ViewerSession

FAKE = "tests.viewer.fake_reference:render"
HELD = "tests.viewer.fake_reference:render_when_released"
FRAMES_WHILE_HELD = 3
TIMEOUT_SECONDS = 120


def session_for(gl, size, quality, renderer=None):
    scene = load_scene("pool")
    return ViewerSession(LiveView(gl, scene, size, None, "grid"), scene, show_hud=True,
                         reference_quality=quality, reference_renderer=renderer)


def run_until_done(session) -> int:
    """Draw frames while the job runs (the window's loop); returns how many were drawn."""
    drawn, deadline = 0, time.monotonic() + TIMEOUT_SECONDS
    while session.job.poll() == "running":
        assert time.monotonic() < deadline, "the reference job did not finish"
        session.frame()
        session.advance(1 / 30)
        drawn += 1
        time.sleep(0.2)  # leave the cores to the reference process
    return drawn


@pytest.mark.gl
def test_reference_job_plumbing_with_a_stand_in_renderer(gl):
    session = session_for(gl, (64, 48), "preview", HELD)
    try:
        session.press("t")
        job = session.job
        for _ in range(FRAMES_WHILE_HELD):  # the viewer keeps drawing while the job runs
            assert session.frame().shape == (48, 64, 3)
            session.advance(1 / 30)
            assert job.poll() == "running"
            assert "rendering" in job.progress_line()
        (job.folder / RELEASE_FILE).touch()
        run_until_done(session)
        assert job.state == "done", job.error
        shown = session.frame()
        assert shown.shape == (48, 3 * 64, 3)  # real-time | reference | error
        scores = session.comparison["scores"]
        assert scores["fresnel"][0] == "mae"
        assert scores["fresnel"][1] == pytest.approx(FRESNEL_OFFSET, rel=1e-4)
        assert scores["composite"] == ("ssim", pytest.approx(1.0))
        assert scores["geometry"] == ("position_error", pytest.approx(0.0, abs=1e-7))
        # identical finals: the error third of the frame is magma's zero colour everywhere
        error_third = session.comparison["image"][:, 2 * 64:]
        assert np.ptp(error_third.reshape(-1, 3), axis=0).max() < 1e-6
        session.press("x")
        assert session.frame().shape == (48, 64, 3)
        folder = job.folder
    finally:
        session.close()
    assert not folder.exists()  # the temporary render directory is gone


@pytest.mark.gl
def test_failed_reference_is_one_line_and_the_viewer_goes_on(gl):
    session = session_for(gl, (32, 32), "fail", FAKE)
    try:
        session.press("t")
        run_until_done(session)
        assert session.job.state == "failed"
        assert session.job.error == "ValueError: a renderer that was asked to fail"
        assert "reference failed" in session.job.progress_line()
        assert session.frame().shape == (32, 32, 3)
    finally:
        session.close()


@pytest.mark.gl
@pytest.mark.mitsuba
@pytest.mark.slow  # Mitsuba start-up and kernel compilation, in the job's own process
def test_real_reference_on_demand_at_a_tiny_size(gl):
    from reference.quality import preset

    tiny = dataclasses.replace(preset("preview"), spp=2, term_spp=2, photons=1 << 16,
                               water_resolution=32, caustic_texels_per_metre=8.0,
                               albedo_texels_per_metre=16.0, shadow_rays=1, max_depth=4)
    session = session_for(gl, (32, 32), tiny)
    try:
        session.press("t")
        run_until_done(session)
        assert session.job.state == "done", session.job.error
        shown = session.frame()
        scores = session.comparison["scores"]
    finally:
        session.close()
    assert shown.shape == (32, 96, 3)
    assert sorted(scores) == sorted(["geometry", "reflection", "refraction", "fresnel",
                                     "absorption", "caustics", "shadows", "trapping",
                                     "composite"])
    assert 0.0 < scores["composite"][1] < 1.0  # a real, different image
    assert 0.0 < scores["fresnel"][1] < 1.0
