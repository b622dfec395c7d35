"""The composite twin equals the real-time final pass on water pixels, for every absorption and
composite variant shipped (the variant folders are listed here, so a new variant is covered, and
fails with its name until its GLSL file names a twin that exists here)."""

import numpy as np
import pytest

from experiments.measure import composite_twin as twin
from scene.loading import load_scene

SIZE = (48, 40)


def shipped(effect: str) -> list[str]:
    from realtime.variants import effect_variants

    return effect_variants()[effect]


@pytest.mark.parametrize("effect", ["absorption", "composite"])
def test_every_shipped_variant_names_a_twin_that_exists(effect):
    for name in shipped(effect):
        assert callable(twin.twin_of(effect, name))  # NoTwinError says what is missing


def test_a_variant_without_a_twin_or_with_an_unknown_one_is_named(tmp_path, monkeypatch):
    from realtime.variants import read_variant

    path = tmp_path / "fog.glsl"
    monkeypatch.setattr(twin, "variant_declaration", lambda e, n: read_variant(e, path))
    path.write_text("vec3 apply_murk(vec3 r, vec3 t) { return r; }\n")
    with pytest.raises(twin.NoTwinError, match="absorption variant 'fog' declares no numpy twin"):
        twin.twin_of("absorption", "fog")
    path.write_text("//! twin: murk_to_haze\n")
    with pytest.raises(twin.NoTwinError, match="declares the twin 'murk_to_haze'"):
        twin.twin_of("absorption", "fog")


@pytest.mark.gl
@pytest.mark.parametrize("composite", shipped("composite"))
@pytest.mark.parametrize("absorption", shipped("absorption"))
def test_twin_equals_the_final_pass(gl, absorption, composite):
    from realtime.render import render_buffers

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
