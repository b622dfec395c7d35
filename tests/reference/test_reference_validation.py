"""The hybrid reference against Mitsuba's plain volpath (intersectable sun), and the render
noise falling at least as 1/sqrt(spp)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from scene.images import read_exr
from tests.reference.reference_scenes import small_pool

pytestmark = [pytest.mark.mitsuba, pytest.mark.slow]


def test_hybrid_agrees_with_plain_volpath_within_its_noise(tmp_path):
    from reference.validation import validate

    # a 6-degree sun so that the plain render's paths find it through the water often enough;
    # with 8192 spp a 10 % error of the caustic emission reads about -5 sigma here
    scene = small_pool(waves=True, absorption=(0.3, 0.15, 0.1), sun_radius_deg=6.0)
    report = validate(scene, tmp_path, size=(16, 16), plain_spp=8192, quality="preview")
    for name in ("all", "water", "other"):
        region = report["regions"][name]
        assert region["ratio"] < 1.3, (name, region)
        assert abs(region["mean_difference_in_sigma"]) < 3.5, (name, region)
    water = report["regions"]["water"]
    assert water["pixels"] > 80
    assert abs(water["mean_hybrid"] / water["mean_plain"] - 1.0) < 0.04


def test_render_noise_falls_as_one_over_sqrt_spp(tmp_path, preview_quality):
    from reference import render_reference

    scene = small_pool(waves=True)
    rms = {}
    for spp in (8, 32):
        quality = dataclasses.replace(preview_quality, spp=spp, photons=1 << 21)
        out = tmp_path / f"spp{spp}"
        meta = render_reference(scene, out, size=(24, 24), quality=quality, seed=spp)
        sigma = read_exr(out / "final_sigma.exr")
        rms[spp] = np.sqrt(np.mean(sigma**2))
        assert meta["noise"]["final"] == pytest.approx(rms[spp], rel=1e-5)
    ratio = rms[8] / rms[32]
    # 2 for independent samples; the view's stratified samples may fall faster (up to 4^0.75)
    assert 1.6 < ratio < 2.9, ratio
