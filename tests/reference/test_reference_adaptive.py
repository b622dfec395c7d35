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


def test_non_finite_halves_are_left_to_the_renders_own_check():
    a, b = _halves(0.2, np.random.default_rng(2))
    a[5, 5, 1] = np.nan
    assert noisiest_region(a, b) is None
    a[5, 5, 1] = np.inf
    assert noisiest_region(a, b) is None


@pytest.mark.mitsuba
def test_the_rectangle_comes_from_a_pilot_and_only_it_changes(tmp_path, preview_quality,
                                                              flat_render, monkeypatch):
    # the flat scene: the sunlit deck converges fast, the floor seen through the water does not
    import reference.adaptive as adaptive
    import reference.render as render
    from reference import render_reference

    scene, _, plain_meta = flat_render
    assert plain_meta["refined"] is None  # preview adds no samples
    first, judged = [], []
    view_halves, choose = render.view_halves, adaptive.noisiest_region
    def keep_first_pass(*args, **kwargs):
        halves = view_halves(*args, **kwargs)
        if not first:  # the first call is the first pass (then the pilot and the second)
            first.extend(np.copy(h) for h in halves)  # before the second pass re-weights them
        return halves

    monkeypatch.setattr(render, "view_halves", keep_first_pass)
    monkeypatch.setattr(adaptive, "noisiest_region",
                        lambda a, b: judged.append((a, b)) or choose(a, b))
    quality = dataclasses.replace(preview_quality, adaptive_spp=32)
    meta = render_reference(scene, tmp_path, size=(40, 32), quality=quality)
    half_0, half_1 = first
    # judged from two renders of their own: neither is a half, and they differ
    (pilot_a, pilot_b), = judged
    for pilot in (pilot_a, pilot_b):
        assert pilot.shape == half_0.shape
        assert not np.allclose(pilot, half_0) and not np.allclose(pilot, half_1)
    assert not np.array_equal(pilot_a, pilot_b)
    assert meta["refined"] is not None and meta["refined"]["spp"] == 32
    x, y, w, h = meta["refined"]["region"]
    assert 0 <= x < x + w <= 40 and 0 <= y < y + h <= 32 and w * h < 40 * 32
    inside = np.zeros((32, 40), bool)
    inside[y:y + h, x:x + w] = True
    # the first pass unchanged outside the rectangle, more samples inside
    final = read_exr(tmp_path / "final.exr")
    before = 0.5 * (half_0 + half_1)
    np.testing.assert_allclose(final[~inside], before[~inside], rtol=1e-5, atol=1e-6)
    assert np.max(np.abs(final[inside] - before[inside])) > 1e-3
    assert np.isfinite(read_exr(tmp_path / "final_sigma.exr")).all()
