"""Calibrated lighting: an unoccluded diffuse surface under sun and sky comes out with
albedo / pi * E_sun * cos(theta) + albedo * L_sky, within 2 %."""

from __future__ import annotations

import numpy as np
import pytest

from scene import load_scene

pytestmark = pytest.mark.gl


def expected_radiance(scene, albedo, normals):
    cos = np.clip(normals @ np.asarray(scene.sun.direction), 0.0, None)[:, None]
    albedo = np.asarray(albedo)
    return (albedo / np.pi * np.asarray(scene.sun.irradiance) * cos
            + albedo * np.asarray(scene.sky.radiance))


def test_lit_deck_matches_the_closed_form(rendered):
    buffers, _ = rendered("flat", 96)
    scene = load_scene("flat")
    n, p = buffers["normal"], buffers["position"]
    deck = ((buffers["solid_mask"] > 0.5) & (buffers["water_mask"] < 0.5)
            & (buffers["shadows"] == 1.0) & (np.abs(p[..., 1] - scene.pool.rim) < 1e-4)
            & (n[..., 1] > 0.999))
    assert deck.sum() > 500
    want = expected_radiance(scene, scene.materials["deck"].albedo, n[deck].astype(np.float64))
    got = buffers["final"][deck]
    assert np.max(np.abs(got / want - 1.0)) < 0.02


def test_curved_diffuse_surface_matches_the_closed_form(rendered):
    # The pool's ball without its specular highlight; only the part above water and lit.
    buffers, _ = rendered("pool", 128, overrides={"materials.ball.specular": 0.0})
    scene = load_scene("pool")
    ball = scene.objects[0]
    n, p = buffers["normal"].astype(np.float64), buffers["position"].astype(np.float64)
    on_ball = np.abs(np.linalg.norm(p - np.asarray(ball.center), axis=-1) - ball.radius) < 0.01
    lit = (on_ball & (buffers["water_mask"] < 0.5) & (p[..., 1] > 0.05)
           & (buffers["shadows"] == 1.0) & (n @ np.asarray(scene.sun.direction) > 0.2))
    assert lit.sum() > 200
    want = expected_radiance(scene, scene.materials["ball"].albedo, n[lit])
    got = buffers["final"][lit]
    assert np.max(np.abs(got / want - 1.0)) < 0.02
    # The cosine law really varies across the ball: not a constant that happens to match.
    assert np.ptp(want[:, 0]) > 0.2 * want[:, 0].max()
