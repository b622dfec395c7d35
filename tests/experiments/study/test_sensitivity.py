"""Spearman with its interval and SALib's delta and S1 on arrays: what they rank, and that the
analyzer leaves numpy's global generator and the warnings settings as they were."""

import math
import warnings

import numpy as np
import pytest
from SALib.analyze import delta as salib_delta
from scipy.stats import qmc

from experiments.study import sensitivity
from experiments.study.sensitivity import _quiet_salib, delta_indices, spearman_ci


def sample(count=32, seed=0):
    x = qmc.Sobol(3, scramble=True, seed=seed).random_base2(6)[:count]
    y = np.exp(2.0 * x[:, 1]) + 0.05 * x[:, 0]  # the second parameter drives it
    return x, y


def test_spearman_of_a_monotone_relation_is_one_and_of_its_reverse_minus_one():
    x = np.linspace(0.0, 1.0, 30)
    assert spearman_ci(x, np.exp(x)) == (1.0, 1.0, 1.0)
    assert spearman_ci(x, -(x ** 3)) == (-1.0, -1.0, -1.0)


def test_spearman_interval_holds_the_estimate_and_covers_zero_without_a_relation():
    rng = np.random.default_rng(0)
    x, y = rng.random(60), rng.random(60)
    estimate, low, high = spearman_ci(x, y)
    assert low <= estimate <= high and low < 0.0 < high


def test_spearman_of_a_constant_is_nan():
    assert all(math.isnan(v) for v in spearman_ci(np.ones(10), np.arange(10.0)))
    assert all(math.isnan(v) for v in spearman_ci([1.0], [2.0]))


def test_delta_and_s1_rank_the_driving_parameter_first(monkeypatch):
    monkeypatch.setattr(sensitivity, "DELTA_RESAMPLES", 10)
    x, y = sample()
    indices = delta_indices(x, y)
    for name in ("delta", "S1"):
        estimates = indices[name][:, 0]
        assert np.argmax(estimates) == 1, name
        assert np.all(indices[name][:, 1] <= estimates) and np.all(estimates <= indices[name][:, 2])


def test_salib_leaves_the_global_generator_and_warnings_settings_alone(monkeypatch):
    monkeypatch.setattr(sensitivity, "DELTA_RESAMPLES", 10)
    x, y = sample()
    np.random.seed(5)  # noqa: NPY002  the legacy generator SALib draws from
    expected = np.random.random()  # noqa: NPY002
    np.random.seed(5)  # noqa: NPY002
    filters, formatwarning = list(warnings.filters), warnings.formatwarning
    delta_indices(x, y)
    assert np.random.random() == expected  # noqa: NPY002
    assert warnings.filters == filters and warnings.formatwarning is formatwarning


def test_constant_columns_and_small_samples_are_nan(monkeypatch):
    monkeypatch.setattr(sensitivity, "DELTA_RESAMPLES", 10)
    x, y = sample()
    x = np.column_stack([x, np.full(len(y), 2.0)])
    assert np.isnan(delta_indices(x, np.ones(len(y)))["delta"]).all()
    assert np.isnan(delta_indices(x[:10], y[:10])["S1"]).all()
    assert np.isnan(delta_indices(x, y)["delta"][3]).all()


def test_salib_notices_are_kept_out_and_other_warnings_pass():
    def salib_notice():  # a SALib function that warns about a bin specification
        return salib_delta.check_specified_bininfo("three", 0.0, 1.0, "x0")

    assert _quiet_salib(salib_notice) is not None
    with pytest.warns(RuntimeWarning, match="elsewhere"):
        _quiet_salib(lambda: warnings.warn("elsewhere", RuntimeWarning, stacklevel=1))
