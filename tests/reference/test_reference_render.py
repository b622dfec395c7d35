"""A preview reference render: the render-directory contract, pixel-exact camera, exact
Fresnel, analytic normals, Beer-Lambert absorption and the flat-water caustic level."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from scene.images import read_exr
from scene.optics import fresnel_dielectric, refract
from scene.waves import surface_normal

pytestmark = pytest.mark.mitsuba

CONTRACT = {"final": 3, "water_mask": 0, "reflection": 3, "refraction": 3, "fresnel": 0,
            "absorption": 3, "caustics": 0, "caustic_mask": 0, "shadows": 0, "solid_mask": 0,
            "position": 3, "normal": 3, "refraction_exiting": 3}


def camera_rays(scene, size):
    """The standard look-at camera: vertical fov, pixel centres, row 0 at the top."""
    cam = scene.camera
    w, h = size
    eye = np.asarray(cam.position)
    forward = np.asarray(cam.target) - eye
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, cam.up)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    t = math.tan(cam.fov / 2.0)
    x = (2.0 * (np.arange(w) + 0.5) / w - 1.0) * t * w / h
    y = (1.0 - 2.0 * (np.arange(h) + 0.5) / h) * t
    xx, yy = np.meshgrid(x, y)
    d = forward + xx[..., None] * right + yy[..., None] * up
    return eye, d / np.linalg.norm(d, axis=-1, keepdims=True)


def test_render_directory_contract(flat_render):
    scene, out, meta = flat_render
    w, h = 40, 32
    for name, channels in CONTRACT.items():
        image = read_exr(out / f"{name}.exr")
        assert image.shape == ((h, w, channels) if channels else (h, w)), name
        assert np.isfinite(image).all()
        noise = json.loads((out / f"{name}.noise.json").read_text())
        assert noise["rms"] >= 0.0
    assert (out / "final.png").stat().st_size > 0
    assert meta["renderer"] == "reference" and meta["size"] == [w, h]
    for key in ("backend", "quality", "seed", "spp", "photons", "timings", "total_ms",
                "versions", "noise", "settings", "scene"):
        assert key in meta
    assert json.loads((out / "meta.json").read_text())["photons"] == meta["photons"]
    assert meta["noise"]["final"] > 0.0 and meta["noise"]["fresnel"] == 0.0
    assert read_exr(out / "water_mask.exr").sum() > 0.3 * w * h


def test_positions_land_where_the_analytic_camera_looks(flat_render):
    scene, out, _ = flat_render
    eye, d = camera_rays(scene, (40, 32))
    position = read_exr(out / "position.exr")
    water = read_exr(out / "water_mask.exr") > 0.5
    t = (scene.water.level - eye[1]) / d[..., 1]
    expected = eye + t[..., None] * d
    texel = scene.pool.size[0] / 128  # the test's water mesh resolution
    err = np.linalg.norm(position - expected, axis=-1)
    assert water.sum() > 100 and err[water].max() < texel
    deck = (read_exr(out / "solid_mask.exr") > 0.5) & ~water & (np.abs(position[..., 1]
                                                                  - scene.pool.rim) < 1e-3)
    t_deck = (scene.pool.rim - eye[1]) / d[..., 1]
    err_deck = np.linalg.norm(position - (eye + t_deck[..., None] * d), axis=-1)
    assert deck.sum() > 20 and err_deck[deck].max() < 1e-3


def test_fresnel_term_is_exact(flat_render):
    scene, out, _ = flat_render
    position, normal = read_exr(out / "position.exr"), read_exr(out / "normal.exr")
    water = read_exr(out / "water_mask.exr") > 0.5
    view = np.asarray(scene.camera.position) - position
    view /= np.linalg.norm(view, axis=-1, keepdims=True)
    expected = fresnel_dielectric(np.sum(view * normal, -1), scene.water.ior)
    fresnel = read_exr(out / "fresnel.exr")
    np.testing.assert_allclose(fresnel[water], expected[water], atol=2e-4)
    assert np.all(fresnel[~water] == 0.0)


def test_flat_caustics_match_the_closed_form(flat_render):
    scene, out, _ = flat_render
    caustics = read_exr(out / "caustics.exr")
    mask = read_exr(out / "caustic_mask.exr") > 0.5
    position = read_exr(out / "position.exr")
    central = mask & (np.abs(position[..., 0]) < 1.5) & (np.abs(position[..., 2]) < 1.5)
    cos_i = scene.sun.direction[1]
    expected = cos_i * (1.0 - fresnel_dielectric(cos_i, scene.water.ior))
    assert central.sum() > 50
    assert abs(np.median(caustics[central]) / expected - 1.0) < 0.05
    assert np.all(caustics[~mask] == 0.0)


def test_water_normals_are_the_analytic_ones(wavy_render):
    scene, out, _ = wavy_render
    position, normal = read_exr(out / "position.exr"), read_exr(out / "normal.exr")
    water = read_exr(out / "water_mask.exr") > 0.5
    analytic = surface_normal(scene.water, position[..., 0], position[..., 2])
    angle = np.arccos(np.clip(np.sum(normal * analytic, -1), -1, 1))
    assert water.sum() > 200
    assert np.degrees(angle[water]).max() < 1.0
    tilt = np.degrees(np.arccos(np.clip(normal[water][:, 1], -1, 1)))
    assert tilt.max() > 5.0  # the wave really tilts them (not face normals of a flat quad)


def test_absorption_is_beer_lambert_along_the_refracted_ray(wavy_render):
    scene, out, _ = wavy_render
    position, normal = read_exr(out / "position.exr"), read_exr(out / "normal.exr")
    water = read_exr(out / "water_mask.exr") > 0.5
    incident = position - np.asarray(scene.camera.position)
    incident /= np.linalg.norm(incident, axis=-1, keepdims=True)
    direction, _ = refract(incident, normal, scene.water.ior)
    t = (scene.pool.floor - position[..., 1]) / direction[..., 1]
    hit = position + t[..., None] * direction
    half = np.asarray(scene.pool.size) / 2 - 0.05
    on_floor = water & (np.abs(hit[..., 0]) < half[0]) & (np.abs(hit[..., 2]) < half[1])
    expected = np.exp(-np.asarray(scene.water.absorption) * t[..., None])
    absorption = read_exr(out / "absorption.exr")
    assert on_floor.sum() > 100
    np.testing.assert_allclose(absorption[on_floor], expected[on_floor], rtol=5e-3)
    exiting = read_exr(out / "refraction_exiting.exr")
    refraction = read_exr(out / "refraction.exr")
    np.testing.assert_allclose(exiting[on_floor],
                               (refraction * absorption)[on_floor] / scene.water.ior**2,
                               rtol=2e-3, atol=1e-6)


def test_shadows_are_binary_for_a_small_sun_and_dark_behind_walls(flat_render):
    scene, out, _ = flat_render
    shadows = read_exr(out / "shadows.exr")
    solid = read_exr(out / "solid_mask.exr") > 0.5
    assert np.all((shadows >= 0.0) & (shadows <= 1.0))
    assert np.mean((shadows[solid] < 0.01) | (shadows[solid] > 0.99)) > 0.95
    assert shadows[solid].max() == 1.0 and shadows[solid].min() == 0.0


@pytest.mark.mitsuba
def test_each_half_asks_the_stratified_sampler_for_a_count_it_takes_whole():
    from reference.backend import activate

    mi = activate()
    from reference.mitsuba_scene import half_samples, multijitter_count

    for n in range(1, 130):
        sampler = mi.load_dict({"type": "multijitter", "sample_count": n})
        assert multijitter_count(n) == sampler.sample_count(), n
        assert multijitter_count(multijitter_count(n)) == multijitter_count(n)
    assert half_samples(64) == 35 and half_samples(72) == 36 and half_samples(16) == 8
    assert half_samples(3) == 2 and half_samples(1) == 1  # both halves draw at least spp
