"""Squared-error scores with the reference's noise removed: RMSE, PSNR and relMSE, debiased.

A reference pixel R = mu + n carries zero-mean noise of variance s^2, so for a real-time value
x the expected squared error is E[(x - R)^2] = (x - mu)^2 + s^2: the reference's variance is
a bias of every squared-error score, and a noisier reference makes the same real-time image
look worse. With K independent reference seeds R_1..R_K the product of two different seeds'
errors is unbiased for the true squared error, E[(x - R_i)(x - R_j)] = (x - mu)^2 for i != j,
so the mean over ordered pairs,

    U = (K^2 ebar^2 - sum_k e_k^2) / (K (K - 1)),   e_k = x - R_k,

equals (x - Rbar)^2 - s_hat^2 / K (s_hat^2 the seeds' sample variance) and estimates the
squared error against the noise-free reference at any sample count. The score of each metric
is then made from the mean of U over the metric's elements (the masked pixels and channels),
on the metric's own scale:

- ``rmse``: sqrt(U) of the buffer's values (0 when the estimate falls below 0);
- ``psnr``: -10 log10(U) of the tone-mapped images (peak 1; infinite when U <= 0);
- ``relmse``: U weighted per element by 1 / (Rbar^2 + eps), Rbar the mean of the seeds.

The interval is the leave-one-seed-out jackknife of the mean U (``seed_statistics``), mapped
through the same monotone function; it needs K >= 3 (with two seeds, one seed left out leaves
no pair). The weights of relMSE come from all K seeds in every leave-one-out estimate.

Example::

    >>> estimate, low, high = debiased_score(EFFECTS["composite"], "psnr", test, references)
"""

from __future__ import annotations

import math

import numpy as np

from experiments.measure.effects import Effect, as_rgb, effect_mask
from experiments.measure.metrics import RELMSE_EPSILON
from experiments.measure.seed_statistics import jackknife_interval
from scene.images import tonemap

DEBIASED_METRICS = ("rmse", "psnr", "relmse")


def pair_product_mean(test_values: np.ndarray, reference_values: np.ndarray,
                      weights: np.ndarray | float = 1.0) -> float:
    """Mean over elements of ``weights`` x U, the unbiased squared error of ``test_values``
    (n,) against the K seeds ``reference_values`` (K, n), K >= 2."""
    errors = test_values[None, :] - reference_values
    count = errors.shape[0]
    if count < 2:
        raise ValueError("the debiased squared error needs two reference seeds or more")
    total = errors.sum(axis=0)
    per_element = (total**2 - np.sum(errors**2, axis=0)) / (count * (count - 1))
    return float(np.mean(weights * per_element)) if per_element.size else math.nan


def _elements(effect: Effect, metric: str, test: dict, references: list[dict]):
    """(test values (n,), reference values (K, n), weights) of ``metric`` under the mask."""
    buffer = effect.buffer_for(metric)
    mask = effect_mask(effect, test, references)

    def values(buffers):
        image = np.asarray(buffers[buffer], np.float64)
        if metric == "psnr":
            image = tonemap(as_rgb(image))
        elif metric == "relmse":
            image = as_rgb(image)
        return (image if mask is None else image[mask]).reshape(-1)

    test_values = values(test)
    reference_values = np.stack([values(r) for r in references])
    weights = 1.0
    if metric == "relmse":
        weights = 1.0 / (reference_values.mean(axis=0) ** 2 + RELMSE_EPSILON)
    return test_values, reference_values, weights


def to_metric(metric: str, squared_error: float) -> float:
    """The metric's value for a mean (weighted) squared error."""
    if math.isnan(squared_error):
        return math.nan
    if metric == "rmse":
        return math.sqrt(max(squared_error, 0.0))
    if metric == "psnr":
        return math.inf if squared_error <= 0.0 else -10.0 * math.log10(squared_error)
    return squared_error


def debiased_score(effect: Effect, metric: str, test: dict, references: list[dict]
                   ) -> tuple[float, float, float]:
    """(debiased score, low, high) of ``metric`` (one of ``DEBIASED_METRICS``) between the
    buffers of one real-time render and those of K >= 2 reference seeds."""
    if metric not in DEBIASED_METRICS:
        raise ValueError(f"{metric} has no debiased form (only {', '.join(DEBIASED_METRICS)})")
    x, refs, weights = _elements(effect, metric, test, references)
    if x.size == 0:
        return math.nan, math.nan, math.nan
    estimate = pair_product_mean(x, refs, weights)
    low = high = math.nan
    if len(refs) >= 3:
        leave_one_out = [pair_product_mean(x, np.delete(refs, k, axis=0), weights)
                         for k in range(len(refs))]
        low, high = jackknife_interval(estimate, leave_one_out)
    ends = sorted((to_metric(metric, low), to_metric(metric, high)),
                  key=lambda v: (math.isnan(v), v))
    if math.isnan(low):
        ends = [math.nan, math.nan]
    return to_metric(metric, estimate), ends[0], ends[1]
