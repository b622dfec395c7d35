"""Welch's test per region and channel of two samples of render batches: the p-values are
scipy's, equal means agree, a shift of a few standard errors in one region differs there."""

import numpy as np
import pytest
import scipy.stats

from experiments.measure.hypothesis import sidak
from experiments.measure.validation_tests import region_tests

H, W = 6, 8


def regions():
    water = np.zeros((H, W), bool)
    water[H // 2:] = True
    return {"all": np.ones((H, W), bool), "water": water, "other": ~water}


def batches(rng, count: int, mean=(0.3, 0.5, 0.7), sigma: float = 0.1) -> np.ndarray:
    """``count`` noisy batches of one image of constant ``mean`` per channel."""
    return np.asarray(mean) + sigma * rng.standard_normal((count, H, W, 3))


def test_p_values_are_those_of_scipys_welch_test():
    rng = np.random.default_rng(3)
    hybrid, plain = batches(rng, 4), batches(rng, 8, sigma=0.05)
    report = region_tests(hybrid, plain, regions())
    for name, mask in regions().items():
        expected = scipy.stats.ttest_ind(hybrid[:, mask].mean(axis=1),
                                         plain[:, mask].mean(axis=1), equal_var=False)
        region = report["regions"][name]
        assert region["t"] == pytest.approx(expected.statistic, rel=1e-10)
        assert region["dof"] == pytest.approx(expected.df, rel=1e-10)
        assert region["p"] == pytest.approx(expected.pvalue, rel=1e-10)
        assert region["p_min"] == min(region["p"])
        assert region["mean_hybrid"] == pytest.approx(hybrid[:, mask].mean(axis=(0, 1)))
        assert region["mean_plain"] == pytest.approx(plain[:, mask].mean(axis=(0, 1)))


def test_equal_means_agree_at_the_sidak_level():
    rng = np.random.default_rng(11)
    report = region_tests(batches(rng, 4), batches(rng, 8), regions(), alpha=0.01)
    assert report["tests"] == 9
    assert report["level"] == sidak(0.01, 9)
    assert report["agree"]
    assert all(min(r["p"]) > report["level"] for r in report["regions"].values())
    # noise alone separates the mean images: the RMS difference is about the RMS noise
    assert 0.7 < report["regions"]["all"]["ratio"] < 1.3


def test_a_shift_of_a_few_standard_errors_in_one_region_differs_there():
    rng = np.random.default_rng(5)
    hybrid, plain = batches(rng, 16), batches(rng, 16)
    water = regions()["water"]
    before = region_tests(hybrid, plain, regions())
    assert before["agree"]
    # the standard error of the difference of the water's mean green, from these very batches
    green = [b[:, water, 1].mean(axis=1) for b in (hybrid, plain)]
    standard_error = np.sqrt(sum(g.var(ddof=1) / g.size for g in green))
    shifted = plain.copy()
    shifted[:, water, 1] += 6.0 * standard_error
    after = region_tests(hybrid, shifted, regions())
    assert not after["agree"]
    assert not after["regions"]["water"]["agree"]
    assert after["regions"]["other"]["agree"]
    assert after["regions"]["water"]["t"][1] == pytest.approx(
        before["regions"]["water"]["t"][1] - 6.0, rel=1e-9)
    assert after["regions"]["water"]["p"][1] < after["level"]
    assert after["regions"]["water"]["p"][0] == before["regions"]["water"]["p"][0]


def test_the_family_rejects_equal_renderers_at_most_at_about_alpha():
    rng = np.random.default_rng(2)
    draws = 300
    rejected = sum(not region_tests(batches(rng, 4), batches(rng, 8), regions(),
                                    alpha=0.2)["agree"] for _ in range(draws))
    # Sidak keeps the family-wise rate at alpha for independent tests and below it for the
    # overlapping regions here; three binomial standard deviations above 0.2 is 0.27
    assert 0.02 < rejected / draws < 0.27


def test_empty_regions_are_left_out_and_a_nan_differs():
    rng = np.random.default_rng(7)
    hybrid, plain = batches(rng, 4), batches(rng, 8)
    report = region_tests(hybrid, plain, {**regions(), "none": np.zeros((H, W), bool)})
    assert set(report["regions"]) == {"all", "water", "other"} and report["tests"] == 9
    hybrid[0, 0, 0, 2] = np.nan
    report = region_tests(hybrid, plain, regions())
    assert not report["agree"]
    assert not report["regions"]["other"]["agree"] and report["regions"]["water"]["agree"]


def test_batches_of_different_image_sizes_are_refused():
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="one image size"):
        region_tests(batches(rng, 4), batches(rng, 8)[:, :, 1:], regions())
