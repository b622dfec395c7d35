"""Direct sunlight on receiver texels: rasterised texel positions and E = E_sun cos(theta) V."""

from __future__ import annotations

import numpy as np
import pytest

from reference.parts import TexelGrid, receiver_parts
from scene.loading import load_scene

pytestmark = pytest.mark.mitsuba


def test_texel_positions_follow_the_uv_mapping():
    from reference.backend import activate

    activate()
    from reference.direct_light import texel_surface

    scene = load_scene("flat")
    floor = receiver_parts(scene)[0]
    grid = TexelGrid.for_part(floor, 4.0)
    position, normal, geo, covered = texel_surface(floor, grid)
    assert covered.all()
    u, v = grid.centres()
    np.testing.assert_allclose(position[..., 0], u - 3.0, atol=1e-9)
    np.testing.assert_allclose(position[..., 2], v - 3.0, atol=1e-9)
    np.testing.assert_allclose(position[..., 1], scene.pool.floor)
    np.testing.assert_allclose(normal, np.broadcast_to([0.0, 1.0, 0.0], normal.shape))
    np.testing.assert_allclose(geo, normal)


def test_direct_light_is_cosine_on_open_deck_and_zero_under_water():
    from reference.backend import activate

    activate()
    from reference.direct_light import direct_irradiance
    from reference.mitsuba_scene import build_scene

    scene = load_scene("flat")
    parts = receiver_parts(scene)
    tracer = build_scene(scene, parts, "tracer", size=(8, 8), spp=1, max_depth=2,
                         water_resolution=16, albedo_textures={})
    by_name = {p.name: p for p in parts}
    deck = by_name["deck_north"]  # 6 m x 3 m at z < -3, the sun is towards +x +z
    grid = TexelGrid.for_part(deck, 4.0)
    e = direct_irradiance(scene, tracer, deck, grid, rays=2)
    # directions over the sun's 0.267-degree disk move the cosine by about 0.002
    assert np.allclose(e, scene.sun.direction[1], atol=3e-3)
    assert abs(e.mean() - scene.sun.direction[1]) < 5e-4
    floor = by_name["floor"]
    assert np.all(direct_irradiance(scene, tracer, floor, TexelGrid.for_part(floor, 2.0)) == 0)
    west = by_name["wall_west"]  # faces +x, towards the sun; lit above the water line only
    wgrid = TexelGrid.for_part(west, 8.0)
    e_west = direct_irradiance(scene, tracer, west, wgrid, rays=1)
    _, v = wgrid.centres()
    height = scene.pool.floor + v
    cos = scene.sun.direction[0]
    assert np.allclose(e_west[height > scene.water.level + 0.01], cos, atol=6e-3)
    assert np.all(e_west[height < scene.water.level - 0.01] == 0.0)
