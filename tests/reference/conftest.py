"""Shared fixtures of the reference tests: small scenes, one cached preview render each, and
one small hybrid scene."""

from __future__ import annotations

import dataclasses

import pytest

from scene.loading import load_scene
from tests.reference.reference_scenes import hybrid_scene, small_pool


@pytest.fixture(scope="session")
def preview_quality():
    from reference.quality import preset

    return dataclasses.replace(preset("preview"), photons=1 << 21, water_resolution=128)


@pytest.fixture(scope="session")
def flat_render(tmp_path_factory, preview_quality):
    from reference import render_reference

    out = tmp_path_factory.mktemp("flat_ref")
    scene = load_scene("flat")
    meta = render_reference(scene, out, size=(40, 32), quality=preview_quality)
    return scene, out, meta


@pytest.fixture(scope="session")
def wavy_render(tmp_path_factory, preview_quality):
    from reference import render_reference

    out = tmp_path_factory.mktemp("wavy_ref")
    scene = small_pool(waves=True, absorption=(0.4, 0.2, 0.1))
    meta = render_reference(scene, out, size=(32, 32), quality=preview_quality)
    return scene, out, meta


@pytest.fixture(scope="session")
def wavy_hybrid(preview_quality):
    """The small wavy absorbing pool's hybrid scene at 16 x 16, and its water pixels."""
    from reference.backend import activate

    activate()
    from reference.terms import pixel_rays, shape_index

    scene = small_pool(waves=True, absorption=(0.3, 0.15, 0.1))
    size = (16, 16)
    hybrid = hybrid_scene(scene, size, preview_quality)
    si = hybrid.scene.ray_intersect(pixel_rays(hybrid.scene.sensors()[0], size))
    water = (shape_index(hybrid, list(hybrid.parts), si) == len(hybrid.parts)).reshape(size)
    return scene, hybrid, water
