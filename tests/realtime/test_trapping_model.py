"""The trapped-light enclosure (realtime/trapping.py) against closed forms: the interface's
diffuse reflectances, the sky and the sun through a still surface, and the endless floor's
gain 1 / (1 - a r_i) that a wide pool approaches."""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
import pytest

from realtime.trapping import (
    MAX_PATCHES,
    _patches,
    endless_floor_gain,
    internal_diffuse_reflectance,
    mean_albedo,
    patch_size_for,
    trapped_light,
)
from scene import load_scene
from scene.model import Material, Pattern
from scene.optics import fresnel_dielectric

IOR = 1.333


def _external_diffuse_reflectance(ior, samples=20000):
    mu = (np.arange(samples) + 0.5) / samples
    return float(np.sum(fresnel_dielectric(mu, ior) * 2.0 * mu) / samples)


def _returned(ior, sigma, depth, samples=20000):
    """r_i with absorption over the way down and back up, 2 depth / cos."""
    mu = (np.arange(samples) + 0.5) / samples
    return float(np.sum(fresnel_dielectric(mu, 1.0 / ior) * np.exp(-2.0 * sigma * depth / mu)
                        * 2.0 * mu) / samples)


def _cavity(size, sigma, *, albedo=0.5, sun=(0.0, 1.0, 0.0), sky=0.0, walls=0.0):
    base = load_scene("flat")
    materials = {"floor": Material(albedo=(albedo,) * 3), "walls": Material(albedo=(walls,) * 3),
                 "deck": base.materials["deck"]}
    return dc.replace(
        base, materials=materials,
        pool=dc.replace(base.pool, size=(size, size), floor=-1.0, rim=0.1,
                        floor_material="floor", wall_material="walls"),
        sky=dc.replace(base.sky, radiance=(sky,) * 3),
        sun=dc.replace(base.sun, direction=sun),
        water=dc.replace(base.water, ior=IOR, absorption=(sigma,) * 3, waves=()))


def _centre(values):
    rows, cols = values.shape[:2]
    return values[rows // 2 - 1:rows // 2 + 1, cols // 2 - 1:cols // 2 + 1].mean(axis=(0, 1))


def test_internal_reflectance_obeys_reciprocity():
    # what crosses from inside is what crosses from outside, squeezed by 1 / n^2
    r_e = _external_diffuse_reflectance(IOR)
    r_i = internal_diffuse_reflectance(IOR)
    assert r_i == pytest.approx(1.0 - (1.0 - r_e) / IOR**2, abs=2e-4)
    assert r_i > 1.0 - 1.0 / IOR**2  # total internal reflection alone returns 0.437
    assert endless_floor_gain(0.5, IOR) == pytest.approx(1.0 / (1.0 - 0.5 * r_i))
    assert endless_floor_gain(0.5, IOR) == pytest.approx(1.311, abs=1e-3)


def test_mean_albedo_weights_the_pattern_by_area():
    tiles = Material(albedo=(0.6, 0.6, 0.6), pattern=Pattern("tiles", 0.5, 0.05, (0.2,) * 3))
    grout = 1.0 - 0.9**2
    assert mean_albedo(tiles)[0] == pytest.approx(0.6 * (1 - grout) + 0.2 * grout)
    checker = Material(albedo=(0.8, 0.4, 0.2), pattern=Pattern("checker", 0.5, 0.0, (0.2,) * 3))
    assert np.allclose(mean_albedo(checker), [0.5, 0.3, 0.2])


def test_sun_and_sky_through_a_still_surface():
    incidence = math.radians(40.0)
    sun = (math.sin(incidence), math.cos(incidence), 0.0)
    light = trapped_light(_cavity(12.0, 0.0, albedo=0.0, sun=sun, sky=0.4))
    scene = _cavity(12.0, 0.0, albedo=0.0, sun=sun, sky=0.4)
    e_sun = scene.sun.irradiance[0]
    direct = _centre(light.floor_direct)[0]
    assert direct == pytest.approx(e_sun * math.cos(incidence)
                                   * (1.0 - float(fresnel_dielectric(math.cos(incidence), IOR))),
                                   rel=1e-6)
    # the sky inside the critical cone, n^2 (1 - F) L_sky: pi L_sky (1 - r_e) on the floor
    sky = _centre(light.floor_indirect)[0]
    assert sky == pytest.approx(math.pi * 0.4 * (1.0 - _external_diffuse_reflectance(IOR)),
                                rel=0.01)
    # the wall towards the sun shadows the floor along it: its refracted ray meets the wall
    assert light.floor_direct[:, -1, 0].max() == 0.0
    assert light.floor_direct[:, 0, 0].min() > 0.99 * direct


def test_absorbing_floor_gain_is_the_closed_form():
    # sigma = 0.3 / m: what the surface returns from far away is absorbed on the way, so a
    # 16 m pool 1 m deep is an endless floor for the closed form 1 / (1 - a r_i(sigma, d))
    light = trapped_light(_cavity(16.0, 0.3))
    gain = (_centre(light.floor_direct + light.floor_indirect)
            / _centre(light.floor_first_hit))[0]
    want = 1.0 / (1.0 - 0.5 * _returned(IOR, 0.3, 1.0))
    assert gain == pytest.approx(want, rel=0.005)
    assert gain < 1.1  # far from the clear-water gain: absorption really entered


def test_clear_floor_gain_approaches_the_endless_one_as_the_pool_widens():
    gains = []
    for size in (6.0, 16.0):
        light = trapped_light(_cavity(size, 0.0))
        gains.append((_centre(light.floor_direct + light.floor_indirect)
                      / _centre(light.floor_first_hit))[0])
    endless = endless_floor_gain(0.5, IOR)
    # black walls swallow what the surface returns beyond them
    assert gains[0] < gains[1] < endless
    assert gains[1] == pytest.approx(endless, rel=0.05)
    # walls as bright as the floor return it instead: more than black walls, on the same pool
    light = trapped_light(_cavity(6.0, 0.0, walls=0.5))
    lit_walls = (_centre(light.floor_direct + light.floor_indirect)
                 / _centre(light.floor_first_hit))[0]
    assert lit_walls > gains[0]


def test_no_water_is_refused():
    scene = _cavity(6.0, 0.0)
    dry = dc.replace(scene, water=dc.replace(scene.water, level=-2.0))
    with pytest.raises(ValueError, match="no water"):
        trapped_light(dry)


@pytest.mark.parametrize("size", [(0.3, 3000.0), (1.0, 1000.0), (60.0, 60.0), (6.0, 6.0)])
def test_the_patches_stay_within_the_cap(size):
    scene = _cavity(6.0, 0.0)
    scene = dc.replace(scene, pool=dc.replace(scene.pool, size=size))
    patches = _patches(scene, patch_size_for(scene))
    assert len(patches.area) <= MAX_PATCHES
    # and they tile the floor and the walls under the water exactly
    depth = scene.water.level - scene.pool.floor
    assert patches.area.sum() == pytest.approx(size[0] * size[1] + 2 * (size[0] + size[1]) * depth)
