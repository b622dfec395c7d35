"""The viewer's ``caustic_map`` view shows the map the chosen variants need: the caustic map
(refracted direction and coverage) when one reads it, the photon map's irradiance when the
variants light receivers from the photon map instead."""

from __future__ import annotations

import numpy as np
import pytest

from realtime.pipeline import read_texture
from tests.viewer.tiny_view import TINY_SIZE, tiny_scene
from viewer.live import PHOTON_MAP_RANGE, LiveView, resample_nearest

pytestmark = pytest.mark.gl


def shown_at_view_size(live, texels):
    return resample_nearest(texels, (live.size[1], live.size[0]))


def test_the_caustic_map_view_follows_the_variants_needs(gl):
    live = LiveView(gl, tiny_scene(), TINY_SIZE, {"caustics": "area_ratio"}, geometry="grid")
    try:
        live.draw()
        irradiance = read_texture(live.pipeline.frame.textures["photon_irradiance"])[..., :1]
        expected = np.clip(irradiance / PHOTON_MAP_RANGE, 0.0, 1.0).repeat(3, axis=-1)
        image = live.image("caustic_map")
        np.testing.assert_array_equal(image, shown_at_view_size(live, expected)
                                      .astype(np.float32))
        assert image.max() > 0.0

        live.set_variants("seed")
        live.draw()
        coverage = read_texture(live.pipeline.frame.textures["caustic_map"])[..., 3:]
        image = live.image("caustic_map")
        np.testing.assert_array_equal(image[..., 2:], shown_at_view_size(live, coverage))
        assert image[..., 2].max() == 1.0
    finally:
        live.release()
