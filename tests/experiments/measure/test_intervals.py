"""Bootstrap intervals, paired differences, the Wilcoxon p-value and better / worse / neither,
against closed forms and constructed data."""

import math

import numpy as np
import pytest

from experiments.measure.flags import worse_than_seed
from experiments.measure.intervals import (
    better_worse_neither,
    bootstrap_ci,
    paired_difference_ci,
    percentile_interval,
    resampled_statistics,
    wilcoxon_p,
)
from tests.experiments.results_fixtures import result_row, results_table


def test_interval_of_a_constant_sample_is_the_constant():
    values = np.full(40, 0.375)
    assert bootstrap_ci(values, np.median) == (0.375, 0.375)
    assert bootstrap_ci(values, np.mean) == pytest.approx((0.375, 0.375), abs=1e-15)
    assert paired_difference_ci(values + 0.25, values) == (0.25, 0.25, 0.25)


def test_median_interval_covers_the_true_median_at_about_the_nominal_rate():
    rng = np.random.default_rng(20)
    draws, covered = 200, 0
    for draw in range(draws):
        sample = rng.normal(3.0, 2.0, size=151)
        low, high = bootstrap_ci(sample, np.median, resamples=1000, seed=draw)
        covered += low <= 3.0 <= high
    # 95% nominal; 200 draws give a binomial standard deviation of about 0.015
    assert 0.90 <= covered / draws <= 0.99


def test_interval_narrows_with_the_sample_and_holds_the_estimate():
    rng = np.random.default_rng(1)
    small, large = rng.normal(size=20), rng.normal(size=2000)
    low_s, high_s = bootstrap_ci(small, np.mean)
    low_l, high_l = bootstrap_ci(large, np.mean)
    assert low_s <= np.mean(small) <= high_s and low_l <= np.mean(large) <= high_l
    assert high_l - low_l < (high_s - low_s) / 4  # width ~ 1/sqrt(n): a tenth


def test_bootstrap_is_deterministic_and_its_seed_matters():
    sample = np.random.default_rng(2).exponential(size=50)
    assert bootstrap_ci(sample) == bootstrap_ci(sample)
    assert bootstrap_ci(sample, seed=1) != bootstrap_ci(sample, seed=2)


def test_missing_values_are_left_out_and_no_values_give_nan():
    sample = np.random.default_rng(3).normal(size=30)
    assert bootstrap_ci(np.append(sample, [np.nan, np.nan])) == bootstrap_ci(sample)
    assert all(math.isnan(v) for v in bootstrap_ci([np.nan]))
    assert all(math.isnan(v) for v in paired_difference_ci([1.0, np.nan], [np.nan, 2.0]))
    assert all(math.isnan(v) for v in percentile_interval([np.nan, np.nan]))


def test_resamples_are_chunked_without_changing_their_count():
    values = np.arange(5.0)
    statistics = resampled_statistics(lambda x: x.mean(axis=1), values, resamples=7)
    assert statistics.shape == (7,) and np.all((0 <= statistics) & (statistics <= 4))
    with pytest.raises(ValueError, match="length"):
        resampled_statistics(lambda x, y: x[:, 0], values, values[:3])


def test_paired_interval_removes_what_the_scenes_share():
    rng = np.random.default_rng(4)
    seed = rng.normal(0.0, 1.0, size=64)  # scenes differ a lot
    variant = seed + 0.01 + rng.normal(0.0, 0.001, size=64)  # the variant's shift is small
    estimate, low, high = paired_difference_ci(variant, seed)
    assert low <= 0.01 <= high and high - low < 0.002
    assert estimate == pytest.approx(np.median(variant - seed))


def test_wilcoxon_matches_a_hand_computed_exact_case():
    # ranks of |d| = 1..5; W- = 4 (the -4); subsets of {1..5} summing to <= 4: {}, {1}, {2},
    # {3}, {4}, {1,2}, {1,3}: 7 of 32; two-sided p = 2 * 7 / 32
    assert wilcoxon_p([1.0, 2.0, 3.0, -4.0, 5.0]) == pytest.approx(14 / 32)
    assert wilcoxon_p([-1.0, -2.0, -3.0, -4.0, -5.0]) == pytest.approx(2 / 32)


def test_wilcoxon_drops_zeros_and_missing_and_defines_the_degenerate_cases():
    assert wilcoxon_p([0.0, 1.0, 2.0, 3.0, -4.0, 5.0, np.nan]) == pytest.approx(14 / 32)
    assert wilcoxon_p([0.0, 0.0, 0.0]) == 1.0  # no difference anywhere: no evidence
    assert wilcoxon_p([2.0]) == 1.0  # one scene cannot be significant
    assert math.isnan(wilcoxon_p([]))
    assert math.isnan(wilcoxon_p([np.nan]))


def test_better_worse_neither_on_a_lower_is_better_metric():
    score = np.array([0.05, 0.20, 0.105, np.nan, 0.05])
    seed = np.full(5, 0.10)
    floor = np.array([0.01, 0.01, 0.01, 0.01, np.nan])
    better, worse, neither = better_worse_neither("mae", score, seed, floor)
    assert better.tolist() == [True, False, False, False, False]
    assert worse.tolist() == [False, True, False, False, False]
    assert neither.tolist() == [False, False, True, True, True]


def test_better_worse_neither_on_ssim_and_psnr_error_scales():
    # SSIM: error 1 - SSIM; seed error 0.2, floor error 0.01
    better, worse, neither = better_worse_neither(
        "ssim", [0.9, 0.7, 0.805], [0.8, 0.8, 0.8], [0.99, 0.99, 0.99])
    assert (better.tolist(), worse.tolist(), neither.tolist()) == (
        [True, False, False], [False, True, False], [False, False, True])
    # PSNR: error 10^(-PSNR/10); seed 30 dB (1e-3), floor 40 dB (1e-4)
    better, worse, neither = better_worse_neither(
        "psnr", [35.0, 25.0, 29.9], [30.0] * 3, [40.0] * 3)
    assert (better.tolist(), worse.tolist(), neither.tolist()) == (
        [True, False, False], [False, True, False], [False, False, True])


def test_the_larger_of_the_two_floors_counts():
    _, worse, neither = better_worse_neither("mae", [0.15], [0.10], [0.01], [0.1])
    assert not worse[0] and neither[0]


def test_worse_is_the_results_tables_worse_than_seed_flag():
    rng = np.random.default_rng(5)
    rows = []
    for i in range(30):
        seed, variant, floor = rng.uniform(0.0, 0.2, size=3)
        rows += [result_row(scene=f"p{i:03d}", score=seed, noise_floor=floor / 4),
                 result_row(scene=f"p{i:03d}", variant="schlick", score=variant,
                            noise_floor=floor / 4)]
    table = results_table(rows)
    seeds, variants = table[table.variant == "seed"], table[table.variant == "schlick"]
    _, worse, _ = better_worse_neither("mae", variants.score, seeds.score,
                                       variants.noise_floor, seeds.noise_floor)
    assert worse.tolist() == worse_than_seed(table)[variants.index].tolist()
    assert 0 < worse.sum() < 30


def test_infinite_scores_stay_infinite_and_their_undefined_differences_are_left_out():
    psnr = np.array([30.0, 32.0, np.inf])  # the PSNR of two identical images is infinite
    assert bootstrap_ci(psnr, np.median)[1] == np.inf
    assert paired_difference_ci([31.0, np.inf], [30.0, np.inf]) == (1.0, 1.0, 1.0)
    assert wilcoxon_p([np.inf, -np.inf]) == 1.0
