"""Intervals over reference seeds: Student's t for means, the jackknife for pair statistics,
their coverage on simulated seeds, and the per-seed scores' text form."""

import math

import numpy as np
import pytest
import scipy.stats

from experiments.measure.seed_statistics import (
    format_values,
    jackknife_interval,
    mean_interval,
    pair_mean_interval,
    paired_difference_interval,
    parse_values,
    seed_pairs,
)


def test_the_mean_interval_is_students_t():
    values = np.array([0.91, 0.92, 0.90, 0.93])
    mean, low, high = mean_interval(values)
    expected = scipy.stats.t.interval(0.95, 3, loc=values.mean(),
                                      scale=scipy.stats.sem(values))
    assert mean == pytest.approx(values.mean())
    assert (low, high) == pytest.approx(expected)


def test_the_jackknife_of_a_mean_is_students_t():
    values = np.array([1.0, 3.0, 2.0, 6.0, 4.0])
    leave_one_out = [np.delete(values, k).mean() for k in range(values.size)]
    assert jackknife_interval(values.mean(), leave_one_out) == pytest.approx(
        mean_interval(values)[1:])


def test_identical_values_give_a_point_and_undefined_ones_nan():
    assert mean_interval([0.5, 0.5, 0.5]) == (0.5, 0.5, 0.5)
    assert mean_interval([math.inf, math.inf]) == (math.inf, math.inf, math.inf)
    mean, low, high = mean_interval([30.0, math.inf])
    assert mean == math.inf and math.isnan(low) and math.isnan(high)
    assert all(math.isnan(v) for v in mean_interval([1.0, math.nan]))
    assert math.isnan(mean_interval([2.0])[1])


def test_a_floor_of_two_seeds_has_no_interval_and_of_three_the_jackknife():
    value, low, high = pair_mean_interval({(0, 1): 0.9}, 2)
    assert value == 0.9 and math.isnan(low) and math.isnan(high)
    pairs = {(0, 1): 0.90, (0, 2): 0.92, (1, 2): 0.94}
    value, low, high = pair_mean_interval(pairs, 3)
    leave_one_out = [0.94, 0.92, 0.90]  # without seed 0, 1, 2: the one pair left
    assert value == pytest.approx(0.92)
    assert (low, high) == pytest.approx(jackknife_interval(0.92, leave_one_out))
    assert seed_pairs(4) == [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]


def test_intervals_cover_the_true_value_about_95_percent_of_the_time():
    """Simulated seeds: a score that is the mean of noisy per-seed values, and a floor that is
    the mean squared difference of pairs of noisy seeds (a U-statistic)."""
    rng = np.random.default_rng(3)
    trials, count, sigma = 2000, 5, 0.1
    covered_mean = covered_floor = 0
    for _ in range(trials):
        seeds = 1.0 + sigma * rng.standard_normal((count, 64))
        _, low, high = mean_interval(seeds[:, 0])
        covered_mean += low <= 1.0 <= high
        pairs = {(i, j): float(np.mean((seeds[i] - seeds[j]) ** 2))
                 for i, j in seed_pairs(count)}
        _, low, high = pair_mean_interval(pairs, count)
        covered_floor += low <= 2 * sigma**2 <= high
    assert 0.93 < covered_mean / trials < 0.97
    assert 0.88 < covered_floor / trials < 0.99  # the jackknife is approximate


def test_a_paired_difference_cancels_the_noise_both_share():
    rng = np.random.default_rng(1)
    shared = rng.standard_normal(4)
    variant, seed = 0.5 + shared + 1e-3 * rng.standard_normal(4), 0.4 + shared
    mean, low, high = paired_difference_interval(variant, seed)
    assert low > 0.0 and mean == pytest.approx(0.1, abs=2e-3)
    assert all(math.isnan(v) for v in paired_difference_interval([1.0, 2.0], [1.0]))


def test_per_seed_values_round_trip_through_their_text():
    values = [0.1, 1 / 3, math.inf, -2.5e-17]
    assert list(parse_values(format_values(values))) == values
    assert parse_values("").size == 0 and parse_values(None).size == 0
