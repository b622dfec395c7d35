"""The view's glint (camera -> water mirror -> sun disk, the mirror branch of the split in
``reference.water_path``) equals the independent estimate of ``reference.terms.glint_image``."""

from __future__ import annotations

import numpy as np
import pytest

from scene.loading import scene_from_dict, to_dict
from tests.reference.reference_scenes import small_pool

pytestmark = pytest.mark.mitsuba


def glinting_pool():
    """The small wavy pool with a 3-degree sun behind it, where the camera's mirror rays go."""
    data = to_dict(small_pool(waves=True, sun_radius_deg=3.0))
    data["sun"]["direction"] = [0.0, 0.67, -0.74]
    return scene_from_dict(data, "glinting_pool")


def test_the_views_glint_is_the_mirrored_sun_disk_weighted_by_fresnel():
    from reference.backend import activate

    mi = activate()
    import drjit as dr

    from reference.mitsuba_scene import build_scene
    from reference.parts import receiver_parts
    from reference.terms import glint_image
    from reference.water_path import WaterPathIntegrator

    scene = glinting_pool()
    size, spp = (24, 24), 256
    hybrid = build_scene(scene, receiver_parts(scene), "hybrid", size=size, spp=spp,
                         max_depth=4, water_resolution=64, albedo_textures={})
    images = {}
    for name, sun in (("with_sun", scene.sun), ("without", None)):
        view = WaterPathIntegrator(hybrid.water, scene.water, max_depth=4, sun=sun)
        image = mi.render(hybrid.scene, integrator=view, spp=spp, seed=dr.opaque(mi.UInt32, 3))
        images[name] = np.array(image, np.float64)[..., :3]
    # the same samples with and without the sun: the difference is the glint alone
    glint = images["with_sun"] - images["without"]
    expected = glint_image(scene, hybrid, size, spp=spp, seed=11)
    lit = expected.mean(-1) > 0.0
    assert 10 < lit.sum() < 0.8 * lit.size  # a glint of some pixels, not the whole water
    assert np.all(glint[~lit & (glint.mean(-1) > 0)].mean(-1) < 0.2 * expected.max())
    # the same total within the two estimates' sampling error (3 % between two seeds of
    # glint_image), the same colour
    np.testing.assert_allclose(glint.sum((0, 1)), expected.sum((0, 1)), rtol=0.08)
    # and the same place, pixel by pixel (two seeds of glint_image differ by 9 % in L1)
    assert glint[lit].sum() > 0.9 * glint.sum()
    assert np.abs(glint - expected).sum() < 0.2 * expected.sum()
