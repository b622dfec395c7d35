"""The real-time caustics buffer is E / E_sun of direct sun on the receiver, exactly as the
diffuse shading applies it (caustic factor x max(n.s, 0) x sun visibility), for every caustics
variant."""

from __future__ import annotations

import numpy as np
import pytest

from realtime.variants import effect_variants
from scene import load_scene
from tests.calm_water import REALTIME_E_OVER_E_SUN, render_variants
from tests.realtime.straight_rays import receivers

pytestmark = pytest.mark.gl

SIZE = 48


@pytest.fixture(scope="module")
def calm(gl):
    return render_variants("caustics", effect_variants()["caustics"], SIZE)


def open_floor(buffers):
    return ((buffers["caustic_mask"] > 0.5) & (buffers["shadows"] == 1.0)
            & (buffers["water_mask"] > 0.5))


# The report's caustic map ignores Fresnel transmission: still water gives a factor of 1, so
# its shading implies cos(theta_i). (area_ratio's cos(theta_i) (1 - F) is checked in
# test_caustics_area_ratio.py.)
@pytest.mark.parametrize("variant", ["seed"])
def test_calm_clear_water_at_60_degrees_gives_cos_theta(calm, variant):
    _, rendered = calm
    buffers = rendered[variant]
    lit = open_floor(buffers)
    assert lit.mean() > 0.99  # the whole view is open floor under water
    assert REALTIME_E_OVER_E_SUN == pytest.approx(0.5)
    assert np.max(np.abs(buffers["caustics"][lit] - REALTIME_E_OVER_E_SUN)) <= 0.005


@pytest.mark.parametrize("variant", effect_variants()["caustics"])
def test_the_buffer_is_the_irradiance_the_shading_applies(calm, variant):
    # Still water: the refraction texture holds the floor's radiance at the pixel itself,
    # albedo (E_sun / pi * E/E_sun + L_sky). Dividing out the buffer must leave the tile
    # pattern's albedo averaged over the pixel: a mix of its two albedos, the same mix in
    # every channel, from pure tile to mostly grout.
    scene, rendered = calm
    buffers = rendered[variant]
    lit = open_floor(buffers)
    e_sun, l_sky = np.asarray(scene.sun.irradiance), np.asarray(scene.sky.radiance)
    lighting = e_sun / np.pi * buffers["caustics"][lit][:, None] + l_sky
    albedo = buffers["refraction"][lit] / lighting
    tiles = scene.materials["tiles"]
    tile, grout = np.asarray(tiles.albedo), np.asarray(tiles.pattern.second_albedo)
    mix = (albedo - tile) / (grout - tile)
    assert np.max(np.ptp(mix, axis=-1)) < 2e-3
    assert mix.min() > -2e-3 and mix.max() < 1.0 + 2e-3
    assert np.mean(np.abs(mix[:, 0]) < 2e-3) > 0.5  # most pixels see tile only
    assert mix[:, 0].max() > 0.3


CALM = {f"water.waves.{i}.amplitude": 0.0 for i in range(3)}


def test_still_pool_buffer_is_the_receivers_cosine_times_visibility(rendered):
    # Still water gives a caustic factor of 1, so on every receiver the buffer is
    # max(n.s, 0) x visibility: the sun's elevation sine on the floor, smaller on the wall
    # facing the sun, 0 on walls turned away and in the ball's and the pole's shadows.
    scene = load_scene("pool")
    buffers, _ = rendered("pool", 96, overrides=CALM)
    _, normal, _, clear = receivers(scene, buffers["position"])
    seen = clear & (buffers["water_mask"] > 0.5) & (buffers["caustic_mask"] > 0.5)
    cos = np.clip(normal @ np.asarray(scene.sun.direction), 0.0, None)
    want = cos * buffers["shadows"]
    assert np.max(np.abs(buffers["caustics"][seen] - want[seen])) < 0.01
    floor, wall = seen & (normal[..., 1] == 1.0), seen & (normal[..., 1] == 0.0)
    assert floor.sum() > 1000 and np.sum(wall & (cos > 0.1)) > 50
    assert np.sum(seen & (buffers["shadows"] == 0.0)) > 20
    assert np.all(buffers["caustics"][buffers["caustic_mask"] < 0.5] == 0.0)


def test_wavy_pool_focuses_light_above_the_still_irradiance(rendered):
    scene = load_scene("pool")
    buffers, _ = rendered("pool", 96)
    _, normal, _, clear = receivers(scene, buffers["position"])
    floor = (clear & (normal[..., 1] == 1.0) & (buffers["water_mask"] > 0.5)
             & (buffers["shadows"] == 1.0))
    assert floor.sum() > 1000
    factor = buffers["caustics"][floor] / scene.sun.direction[1]
    assert np.max(factor) > 1.3 and np.min(factor) < 0.5
