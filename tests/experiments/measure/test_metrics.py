"""Metrics on inputs whose scores are known."""

import math

import numpy as np
import pandas as pd
import pytest
from skimage.metrics import structural_similarity

from experiments.measure import flags
from experiments.measure import metrics as m
from scene.images import tonemap

RNG = np.random.default_rng(7)


def untonemap(display):
    """Linear radiance whose tone-mapped value is ``display`` (the inverse of the tone map)."""
    display = np.asarray(display, np.float64)
    linear01 = np.where(display <= 0.04045, display / 12.92, ((display + 0.055) / 1.055) ** 2.4)
    return -np.log(1.0 - linear01)


def test_identical_images_are_perfect():
    a = RNG.random((32, 32, 3))
    assert m.ssim_image(a, a) == pytest.approx(1.0)
    assert m.psnr(a, a) == math.inf
    assert m.flip(a, a) == pytest.approx(0.0, abs=1e-6)
    assert m.flip_hdr(a, a) == pytest.approx(0.0, abs=1e-6)
    assert m.ciede2000(a, a) == pytest.approx(0.0, abs=1e-9)
    assert m.relmse(a, a) == 0.0
    assert m.mae(a, a) == 0.0 and m.rmse(a, a) == 0.0


def test_known_display_offset_gives_20_db():
    display = 0.2 + 0.6 * RNG.random((24, 24, 3))
    reference, test = untonemap(display), untonemap(display + 0.1)
    assert np.allclose(tonemap(test) - tonemap(reference), 0.1)
    assert m.psnr(test, reference) == pytest.approx(20.0, abs=1e-6)


def test_ssim_matches_scikit_image_without_mask_and_drops_with_noise():
    a = 0.2 + 0.5 * RNG.random((40, 40))
    b = np.clip(a + 0.05 * RNG.standard_normal(a.shape), 0, 1)
    expected = structural_similarity(a, b, data_range=1.0, gaussian_weights=True, sigma=1.5,
                                     use_sample_covariance=False)
    assert m.ssim_scalar(b, a) == pytest.approx(expected, rel=1e-9)
    c = np.clip(a + 0.2 * RNG.standard_normal(a.shape), 0, 1)
    assert m.ssim_scalar(c, a) < m.ssim_scalar(b, a) < 1.0


def test_masked_metrics_ignore_pixels_outside_the_mask():
    a = RNG.random((32, 32, 3))
    b = a.copy()
    b[:, :8] += 5.0  # differs only in the left columns
    mask = np.zeros((32, 32), bool)
    mask[:, 20:] = True
    assert m.ssim_image(b, a, mask) == pytest.approx(1.0)
    assert m.mae(b, a, mask) == 0.0
    assert m.relmse(b, a, mask) == 0.0
    assert m.psnr(b, a, mask) == math.inf
    assert m.flip(b, a, mask) < 1e-3
    assert m.mae(b, a) == pytest.approx(5.0 * 8 / 32)


def test_mae_rmse_and_relmse_known_values():
    reference = np.full((8, 8), 0.4)
    test = reference + 0.05
    assert m.mae(test, reference) == pytest.approx(0.05)
    assert m.rmse(test, reference) == pytest.approx(0.05)
    ones = np.ones((4, 4, 3))
    assert m.relmse(2 * ones, ones) == pytest.approx(1.0 / 1.01)


def test_geometry_errors_known_values():
    reference = np.zeros((6, 6, 3))
    test = reference + np.array([0.3, 0.4, 0.0])
    assert m.position_error(test, reference) == pytest.approx(0.5)
    angle = math.radians(10.0)
    up = np.tile([0.0, 1.0, 0.0], (6, 6, 1))
    tilted = np.tile([math.sin(angle), math.cos(angle), 0.0], (6, 6, 1)) * 3.0  # not unit
    assert m.normal_error(tilted, up) == pytest.approx(10.0, abs=1e-6)


def test_shadow_acne_and_peter_panning_fractions():
    reference = np.ones((10, 10))
    reference[:, 5:] = 0.0  # right half truly shadowed
    test = reference.copy()
    test[:2, :5] = 0.0  # 10 of 50 lit pixels falsely shadowed
    test[:, 9] = 1.0  # 10 of 50 shadowed pixels falsely lit
    assert m.false_shadow(test, reference) == pytest.approx(0.2)
    assert m.false_light(test, reference) == pytest.approx(0.2)
    assert m.false_shadow(reference, reference) == 0.0


def test_ciede2000_of_a_pure_lightness_step():
    # L* 50 -> 60 on neutral grey: dE00 = 10 / S_L with S_L = 1 + 0.015 * 25 / sqrt(20 + 25).
    y50, y60 = ((50 + 16) / 116) ** 3, ((60 + 16) / 116) ** 3
    expected = 10.0 / (1 + 0.015 * 25 / math.sqrt(45.0))
    score = m.ciede2000(np.full((4, 4, 3), y60), np.full((4, 4, 3), y50), exposure=1.0)
    assert score == pytest.approx(expected, abs=0.05)


def test_flip_grows_with_the_difference():
    a = 0.3 + 0.4 * RNG.random((32, 32, 3))
    small, large = a * 1.05, a * 1.6
    assert 0.0 < m.flip(small, a) < m.flip(large, a)
    assert 0.0 < m.flip_hdr(small, a) < m.flip_hdr(large, a)


def test_flip_hdr_survives_a_black_reference():
    black = np.zeros((16, 16, 3))
    lit = black.copy()
    lit[4:8, 4:8] = 1.0
    assert m.flip_hdr(lit, black) > 0.0


def test_bad_inputs_raise():
    a = np.zeros((8, 8))
    with pytest.raises(m.MetricInputError):
        m.mae(a, np.zeros((8, 9)))
    with pytest.raises(m.MetricInputError):
        m.mae(np.full((8, 8), np.nan), a)
    assert math.isnan(m.mae(a, a, np.zeros((8, 8), bool)))


def test_resolved_uses_the_direction_of_each_metric():
    assert flags.resolved("mae", 0.1, 0.01)
    assert not flags.resolved("mae", 0.005, 0.01)
    assert flags.resolved("ssim", 0.8, 0.99)
    assert not flags.resolved("ssim", 0.995, 0.99)
    assert flags.resolved("psnr", 30.0, math.inf)
    assert not flags.resolved("mae", math.nan, 0.01)


def test_scoring_ciede2000_leaves_csv_numbers_at_full_precision(tmp_path):
    # colour-science turns on numpy's 1.13 legacy printing when imported (12 digits in str)
    image = np.full((4, 4, 3), 0.25)
    m.ciede2000(image, image * 1.1)
    assert np.get_printoptions()["legacy"] is False
    value = 56.21943450158030
    pd.DataFrame({"x": [value]}).to_csv(tmp_path / "x.csv", index=False)
    assert float((tmp_path / "x.csv").read_text().split()[1]) == value
