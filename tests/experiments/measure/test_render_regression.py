"""The per-pixel and tile tests of a new render against blessed moments: a sample of the same
distribution passes (at most the expected number of false alarms over fixed trials), a mean
shifted by a few percent fails, analytic buffers compare exactly, the levels are Sidak's."""

import numpy as np
import pytest

from experiments.measure.hypothesis import pooled, pooled_moments, sidak
from experiments.measure.render_regression import (
    PASS_FRACTION,
    as_channels,
    pixel_test,
    tile_means,
    tile_test,
)

H, W, TILE, BLESSED = 24, 32, 8, 16
TRIALS = 20


def renders(rng, count, mean=0.5, sigma=0.05):
    """``count`` noisy renders (count, H, W, 3) of a smooth image scaled by ``mean``."""
    ramp = np.linspace(0.5, 1.5, W)[None, :, None] * np.array([1.0, 0.8, 0.6])
    return mean * ramp * (1.0 + sigma * rng.standard_normal((count, H, W, 3)))


def both_tests(new, blessed, alpha=0.01):
    blessed = np.asarray(blessed, np.float64)  # as experiments.runs.blessed computes them
    pixel = pixel_test(new, blessed.mean(0), blessed.var(0, ddof=1), len(blessed), alpha)
    tiles = tile_test(tile_means(new, TILE), tile_means(blessed, TILE), alpha)
    return pixel, tiles


@pytest.mark.parametrize("new_count", [1, 4])
def test_renders_of_the_same_distribution_pass(new_count):
    rng = np.random.default_rng(20)
    failures = {"pixel": 0, "tile": 0}
    for _ in range(TRIALS):
        pixel, tiles = both_tests(renders(rng, new_count), renders(rng, BLESSED))
        failures["pixel"] += not pixel.passed
        failures["tile"] += not tiles.passed
        assert pixel.pass_fraction > PASS_FRACTION
    # each test is at family-wise level 0.01: 0.2 false alarms expected in 20 trials
    assert failures["pixel"] == 0
    assert failures["tile"] <= 1


@pytest.mark.parametrize("new_count", [1, 4])
def test_a_mean_shifted_by_a_few_percent_fails_the_tile_test(new_count):
    rng = np.random.default_rng(21)
    for _ in range(TRIALS):
        pixel, tiles = both_tests(renders(rng, new_count, mean=0.5 * 1.04),
                                  renders(rng, BLESSED))
        assert not tiles.passed
        assert tiles.method == ("welch" if new_count > 1 else "pooled")
        assert pixel.method == "pooled"


def test_a_large_shift_fails_the_pixel_test():
    rng = np.random.default_rng(22)
    pixel, _ = both_tests(renders(rng, 1, mean=0.5 * 1.5), renders(rng, BLESSED))
    assert not pixel.passed and pixel.pass_fraction < PASS_FRACTION


def test_a_few_outlying_pixels_pass_as_mitsubas_rule_allows():
    rng = np.random.default_rng(23)
    blessed = renders(rng, BLESSED)
    new = renders(rng, 1)
    allowed = int((1.0 - PASS_FRACTION) * H * W * 3)  # 5 of 2304 pixel-channels
    flat = new.reshape(-1)
    flat[:allowed] *= 10.0
    assert pixel_test(new, blessed.mean(0), blessed.var(0, ddof=1), BLESSED).passed
    flat[allowed:allowed + 2] *= 10.0
    assert not pixel_test(new, blessed.mean(0), blessed.var(0, ddof=1), BLESSED).passed


def test_analytic_buffers_compare_exactly():
    # float32 values, as a render's EXR holds: their mean over seeds is exact
    image = np.linspace(0.0, 1.0, H * W, dtype=np.float32).reshape(1, H, W, 1)
    blessed = np.repeat(image, BLESSED, axis=0)
    same = image * (1.0 + 1e-7)  # within hypothesis.EXACT_TOLERANCE
    pixel, tiles = both_tests(same, blessed)
    assert pixel.method == tiles.method == "exact"
    assert pixel.passed and tiles.passed and pixel.worst_p == tiles.worst_p == 1.0
    one_pixel = image.copy()
    one_pixel[0, 5, 7, 0] += 1e-3
    pixel, tiles = both_tests(one_pixel, blessed)
    assert pixel.passed  # one pixel of 768 is within the pass fraction
    assert not tiles.passed and int(tiles.failed.sum()) == 1 and tiles.failed[0, 0, 0]
    assert pixel.p_values[5, 7, 0] == 0.0


def test_the_levels_are_sidak_over_pixels_and_channels_and_over_tiles():
    rng = np.random.default_rng(24)
    pixel, tiles = both_tests(renders(rng, 1), renders(rng, BLESSED), alpha=0.05)
    assert pixel.level == pytest.approx(1.0 - 0.95 ** (1.0 / (H * W * 3)), rel=1e-12)
    assert tiles.level == sidak(0.05, (H // TILE) * (W // TILE) * 3)
    assert tiles.p_values.shape == (H // TILE, W // TILE, 3)


def test_the_pixel_test_is_the_pooled_t_test_with_kb_minus_one_degrees_of_freedom():
    rng = np.random.default_rng(25)
    new, blessed = renders(rng, 1), renders(rng, BLESSED)
    t, dof, p = pooled_moments(1, new[0], 0.0, BLESSED, blessed.mean(0), blessed.var(0, ddof=1))
    assert np.all(dof == BLESSED - 1)
    np.testing.assert_allclose(p, pooled(new, blessed)[2], rtol=1e-12)
    result = pixel_test(new, blessed.mean(0), blessed.var(0, ddof=1), BLESSED)
    np.testing.assert_allclose(result.p_values, p, rtol=1e-12)


def test_tile_means_average_each_block_and_the_partial_edges():
    image = np.arange(5 * 7, dtype=np.float64).reshape(1, 5, 7, 1)
    means = tile_means(image, 4)
    assert means.shape == (1, 2, 2, 1)
    assert means[0, 0, 0, 0] == image[0, :4, :4].mean()
    assert means[0, 1, 1, 0] == image[0, 4:, 4:].mean()
    assert as_channels(np.zeros((5, 7))).shape == (5, 7, 1)
