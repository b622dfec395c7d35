"""The composite twin equals the real-time final pass on water pixels, for every absorption and
composite variant shipped (the variant folders are listed here, so a new variant is covered, and
fails with its name until it has a twin)."""

import numpy as np
import pytest

from experiments.measure import composite_twin as twin
from scene.loading import load_scene

pytestmark = pytest.mark.gl
SIZE = (48, 40)


def shipped(effect: str) -> list[str]:
    from realtime.variants import effect_variants

    return effect_variants()[effect]


@pytest.mark.parametrize("composite", shipped("composite"))
@pytest.mark.parametrize("absorption", shipped("absorption"))
def test_twin_equals_the_final_pass(gl, absorption, composite):
    from realtime.render import render_buffers

    assert absorption in twin.APPLY_MURK, (
        f"absorption variant {absorption!r} has no numpy twin: add its apply_murk to "
        "APPLY_MURK in experiments/measure/composite_twin.py")
    assert composite in twin.COMPOSE_WATER, (
        f"composite variant {composite!r} has no numpy twin: add its compose_water to "
        "COMPOSE_WATER in experiments/measure/composite_twin.py")
    scene = load_scene("pool")
    buffers, _ = render_buffers(scene, size=SIZE, geometry="grid",
                                variants={"absorption": absorption, "composite": composite})
    water = buffers["water_mask"] > 0.5
    assert water.sum() > 200
    image = twin.composite(buffers["reflection"], buffers["refraction"], buffers["fresnel"],
                           buffers["absorption"], buffers["water_mask"], buffers["final"],
                           scene.realtime.water_colour, composite, absorption,
                           ior=scene.water.ior)
    np.testing.assert_allclose(image[water], buffers["final"][water], rtol=1e-4, atol=1e-6)
    np.testing.assert_array_equal(image[~water], buffers["final"][~water])
