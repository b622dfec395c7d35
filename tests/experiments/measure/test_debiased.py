"""Debiased squared errors: the reference's variance removed, so that a noisy and a converged
reference give the same expected score, where the raw score does not."""

import math

import numpy as np
import pytest

from experiments.measure.debiased import debiased_score, pair_product_mean, to_metric
from experiments.measure.effects import EFFECTS
from experiments.measure.seed_scores import floors_over_seeds, scores_over_seeds


def test_the_pair_product_is_the_squared_error_less_the_variance_of_the_mean():
    rng = np.random.default_rng(0)
    x = rng.random(50)
    refs = rng.random((4, 50))
    mean, variance = refs.mean(0), refs.var(0, ddof=1)
    assert pair_product_mean(x, refs) == pytest.approx(np.mean((x - mean) ** 2 - variance / 4))
    with pytest.raises(ValueError):
        pair_product_mean(x, refs[:1])


def _references(truth, sigma, count, rng):
    return [{"final": (truth + sigma * rng.standard_normal(truth.shape)).astype(np.float32)}
            for _ in range(count)]


@pytest.mark.parametrize("metric", ["psnr", "relmse"])
def test_references_of_1x_and_4x_the_samples_agree_debiased_and_not_raw(metric):
    """The same real-time image against K = 6 seeds of a reference with noise sigma (1x the
    samples) and sigma / 2 (4x): the debiased scores agree within their intervals; the raw
    scores, biased by the variance, differ beyond theirs."""
    rng = np.random.default_rng(11)
    truth = 0.4 + 0.2 * rng.random((48, 48, 3))
    test = {"final": (truth + 0.03 * np.sin(np.arange(48))[:, None, None]).astype(np.float32)}
    composite = EFFECTS["composite"]
    scores = {}
    for label, sigma in (("1x", 0.04), ("4x", 0.02)):
        references = _references(truth, sigma, 6, rng)
        scores[label] = scores_over_seeds(composite, test, references, [metric])[metric]
    one, four = scores["1x"], scores["4x"]
    assert one.debiased_low <= four.debiased <= one.debiased_high
    assert four.debiased_low <= one.debiased <= four.debiased_high
    assert one.high < four.low or four.high < one.low  # the raw ones do not agree
    exact = {"psnr": -10 * math.log10(float(np.mean(
        (np.asarray(test["final"], float) / (1 + np.asarray(test["final"], float))
         - truth / (1 + truth)) ** 2)))}
    if metric in exact:  # the tone map is nearly linear over the noise
        assert one.debiased == pytest.approx(exact[metric], abs=0.3)


def test_rmse_of_a_scalar_map_is_debiased_towards_the_truth():
    rng = np.random.default_rng(5)
    truth = rng.random((32, 32))
    mask = np.ones((32, 32), np.float32)
    test = {"fresnel": truth + 0.05, "water_mask": mask}
    refs = [{"fresnel": truth + 0.1 * rng.standard_normal(truth.shape), "water_mask": mask}
            for _ in range(5)]
    estimate, low, high = debiased_score(EFFECTS["fresnel"], "rmse", test, refs)
    assert low <= 0.05 <= high and estimate == pytest.approx(0.05, abs=0.01)
    raw = scores_over_seeds(EFFECTS["fresnel"], test, refs, ["rmse"])["rmse"]
    assert raw.score == pytest.approx(math.hypot(0.05, 0.1), rel=0.05)


def test_two_seeds_give_a_debiased_score_without_an_interval():
    rng = np.random.default_rng(2)
    truth = rng.random((16, 16, 3))
    refs = _references(truth, 0.01, 2, rng)
    estimate, low, high = debiased_score(EFFECTS["composite"], "psnr", {"final": truth}, refs)
    assert math.isfinite(estimate) and math.isnan(low) and math.isnan(high)
    with pytest.raises(ValueError):
        debiased_score(EFFECTS["composite"], "ssim", {"final": truth}, refs)


def test_to_metric_maps_a_negative_estimate_to_a_perfect_score():
    assert to_metric("rmse", -1e-6) == 0.0
    assert to_metric("psnr", -1e-6) == math.inf
    assert to_metric("relmse", 0.25) == 0.25


def test_an_analytic_term_has_an_exact_floor_and_a_noisy_one_does_not():
    rng = np.random.default_rng(4)
    mask = np.ones((24, 24), np.float32)
    analytic = [{"fresnel": np.full((24, 24), 0.02, np.float32), "water_mask": mask}] * 3
    floors = floors_over_seeds(EFFECTS["fresnel"], analytic)
    assert all(f.exact and f.pairs == 3 for f in floors.values())
    assert floors["ssim"].value == 1.0 and floors["mae"].value == 0.0
    noisy = [{"fresnel": (0.02 + 0.01 * rng.standard_normal((24, 24))).astype(np.float32),
              "water_mask": mask} for _ in range(3)]
    floors = floors_over_seeds(EFFECTS["fresnel"], noisy)
    assert not any(f.exact for f in floors.values())
    assert floors["mae"].low < floors["mae"].value < floors["mae"].high


def test_intervals_stay_within_the_values_a_metric_can_take():
    mask = np.ones((16, 16), np.float32)
    test = {"shadows": np.zeros((16, 16), np.float32), "solid_mask": mask}
    refs = [{"shadows": np.zeros((16, 16), np.float32), "solid_mask": mask} for _ in range(4)]
    refs[0]["shadows"][0, 0] = 1.0  # one lit pixel in one seed: false shadow 1, 0, 0, 0
    scores = scores_over_seeds(EFFECTS["shadows"], test, refs, ["false_shadow", "ssim"])
    assert scores["false_shadow"].score == 0.25
    assert scores["false_shadow"].low == 0.0 < scores["false_shadow"].high
    assert scores["ssim"].high <= 1.0
