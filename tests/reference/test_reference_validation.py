"""The hybrid reference against Mitsuba's plain volpath (intersectable sun): Welch's test of the
batch means finds no region that differs; and the render noise falling at least as
1/sqrt(spp)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from experiments.measure.hypothesis import sidak
from experiments.measure.validation_tests import region_tests
from scene.images import read_exr
from tests.reference.reference_scenes import small_pool

pytestmark = [pytest.mark.mitsuba, pytest.mark.slow]


def test_hybrid_agrees_with_plain_volpath_within_its_noise(tmp_path):
    from reference.validation import render_validation

    # a 6-degree sun so that the plain render's paths find it through the water often enough
    # for its batches to pin the water's mean down
    scene = small_pool(waves=True, absorption=(0.3, 0.15, 0.1), sun_radius_deg=6.0)
    renders = render_validation(scene, tmp_path, size=(16, 16), plain_spp=8192, seeds=4,
                                batches=8, quality="preview")
    assert renders.hybrid.shape == (4, 16, 16, 3) and renders.plain.shape == (8, 16, 16, 3)
    assert renders.plain_spp >= 8192
    report = region_tests(renders.hybrid, renders.plain, renders.regions(), alpha=0.01)
    assert report["tests"] == 9 and report["level"] == sidak(0.01, 9)
    for name in ("all", "water", "other"):
        region = report["regions"][name]
        assert min(region["p"]) > report["level"], (name, region)
        assert region["agree"] and region["ratio"] < 1.3, (name, region)
    assert report["agree"]
    water = report["regions"]["water"]
    assert water["pixels"] > 80
    ratios = np.divide(water["mean_hybrid"], water["mean_plain"])
    assert np.all(np.abs(ratios - 1.0) < 0.04), ratios
    for name in ("hybrid", "plain"):
        mean = read_exr(tmp_path / f"{name}.exr")
        assert mean == pytest.approx(getattr(renders, name).mean(axis=0), rel=1e-5, abs=1e-7)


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
