"""The second view pass of the reference: the noisiest region is found from the halves'
disagreement, refined with more samples, and merged by sample count; nothing else changes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from reference.adaptive import merge, noisiest_region, window
from scene.images import read_exr


def _halves(noise_in_block: float, rng, shape=(64, 80)):
    base = np.full(shape + (3,), 0.5)
    noise = np.full(shape, 0.005)
    noise[20:40, 10:30] = noise_in_block
    a = base + noise[..., None] * rng.standard_normal(shape + (3,))
    b = base + noise[..., None] * rng.standard_normal(shape + (3,))
    return a, b


def test_the_region_holds_the_noisy_block_and_little_else():
    a, b = _halves(0.2, np.random.default_rng(0))
    x, y, w, h = noisiest_region(a, b)
    assert x <= 10 and y <= 20 and x + w >= 30 and y + h >= 40  # the block is inside
    # the smoothing spreads the block by half a window, the region grows by half a window more
    grown = 20 + 2 * (window(a.shape) - 1)
    assert w <= grown and h <= grown


def test_uniform_or_no_noise_refines_nothing():
    a, b = _halves(0.005, np.random.default_rng(1))
    assert noisiest_region(a, b) is None
    still = np.full((16, 16, 3), 0.3)
    assert noisiest_region(still, still) is None


def test_merge_weights_each_pass_by_its_samples():
    first, second = np.zeros((8, 8, 3)), np.ones((3, 4, 3))
    merged = merge(first, 64, second, 32, (2, 1, 4, 3))
    np.testing.assert_allclose(merged[1:4, 2:6], 1.0 / 3.0)
    assert merged.sum() == pytest.approx(12 * 3 / 3.0)
    assert first.sum() == 0.0  # the first pass is not modified in place


@pytest.mark.mitsuba
def test_a_refined_render_changes_only_its_region(tmp_path, preview_quality, flat_render):
    # the flat scene: the sunlit deck converges fast, the floor seen through the water does not
    from reference import render_reference

    scene, plain_dir, plain_meta = flat_render
    assert plain_meta["refined"] is None  # preview adds no samples
    quality = dataclasses.replace(preview_quality, adaptive_spp=32)
    meta = render_reference(scene, tmp_path, size=(40, 32), quality=quality)
    assert meta["refined"] is not None and meta["refined"]["spp"] == 32
    x, y, w, h = meta["refined"]["region"]
    assert 0 <= x < x + w <= 40 and 0 <= y < y + h <= 32 and w * h < 40 * 32
    plain, refined = read_exr(plain_dir / "final.exr"), read_exr(tmp_path / "final.exr")
    inside = np.zeros((32, 40), bool)
    inside[y:y + h, x:x + w] = True
    # the same first pass outside (up to the photon tallies' summation order), more samples
    # inside; the sigma map there comes from the merged halves too
    assert np.max(np.abs(refined[~inside] - plain[~inside])) < 1e-3
    assert np.max(np.abs(refined[inside] - plain[inside])) > 1e-2
    assert np.isfinite(read_exr(tmp_path / "final_sigma.exr")).all()
