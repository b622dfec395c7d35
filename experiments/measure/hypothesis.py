"""Hypothesis tests between two noisy renders: the per-pixel t-test and Welch's t-test.

Every function takes plain numpy arrays whose first axis holds independent samples (renders
of different seeds, or independent batches of one render) and tests, element by element over
the remaining axes, that the two samples have the same mean. Two-sided p-values throughout.

- ``welch``: Welch's unequal-variance t-test (Jung, Hanika and Dachsbacher, JCGT 2020, use it
  per pixel or tile to find bias between two Monte Carlo renderers). Both samples need two
  values or more.
- ``pooled``: Student's t-test with one pooled variance, for the null "the same code made both",
  under which the two share their noise; it also takes a single new render against a blessed
  sample (Mitsuba's render tests take a z-test against the reference's variance image; with
  the variance estimated from K renders the statistic is t-distributed with K - 1 degrees of
  freedom, which the test uses instead of the normal).
- ``pooled_moments``: the same test from each sample's count, mean and variance.
- ``sidak``: the per-test level that keeps the family-wise level over ``tests`` tests,
  ``1 - (1 - alpha)^(1 / tests)``.

Where both samples have zero variance (an analytic term: every seed gives the same value) the
test is exact: p = 1 where the means agree within ``EXACT_TOLERANCE`` (relative, plus the
same absolute) and 0 where they do not.

Example::

    >>> t, dof, p = welch(new_tiles, blessed_tiles)        # (Ka, ...) and (Kb, ...)
    >>> failed = p < sidak(0.01, p.size)
"""

from __future__ import annotations

import numpy as np
import scipy.stats

EXACT_TOLERANCE = 1e-5


def sidak(alpha: float, tests: int) -> float:
    """Per-test level that keeps the probability of any false rejection among ``tests``
    independent tests at ``alpha``."""
    if not 0.0 < alpha < 1.0:
        raise ValueError(f"alpha must lie in (0, 1), not {alpha}")
    return float(-np.expm1(np.log1p(-alpha) / max(int(tests), 1)))


def _moments(samples):
    samples = np.asarray(samples, np.float64)
    count = samples.shape[0]
    mean = samples.mean(axis=0)
    variance = samples.var(axis=0, ddof=1) if count > 1 else np.zeros_like(mean)
    return count, mean, variance


def _exact(mean_a, mean_b, p, undefined):
    """Where the variance is zero, p from equality within the tolerance."""
    scale = EXACT_TOLERANCE * (1.0 + np.maximum(np.abs(mean_a), np.abs(mean_b)))
    agree = np.abs(mean_a - mean_b) <= scale
    return np.where(undefined, np.where(agree, 1.0, 0.0), p)


def _two_sided(t, dof):
    with np.errstate(invalid="ignore", divide="ignore"):
        return 2.0 * scipy.stats.t.sf(np.abs(t), dof)


def welch(a, b) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, degrees of freedom, p) of Welch's t-test along axis 0 of ``a`` and ``b``."""
    na, mean_a, var_a = _moments(a)
    nb, mean_b, var_b = _moments(b)
    if na < 2 or nb < 2:
        raise ValueError(f"Welch's test needs two samples or more on each side, not {na} "
                         f"and {nb}")
    se2_a, se2_b = var_a / na, var_b / nb
    se2 = se2_a + se2_b
    undefined = ~(se2 > 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(undefined, 0.0, (mean_a - mean_b) / np.sqrt(se2))
        dof = np.where(undefined, 1.0,
                       se2**2 / (se2_a**2 / (na - 1) + se2_b**2 / (nb - 1)))
    p = _exact(mean_a, mean_b, _two_sided(t, np.maximum(dof, 1.0)), undefined)
    return t, dof, p


def pooled(a, b) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, degrees of freedom, p) of Student's pooled-variance t-test along axis 0; ``a`` may
    hold one sample (a new render against a blessed set ``b`` of two or more)."""
    return pooled_moments(*_moments(a), *_moments(b))


def pooled_moments(na: int, mean_a, var_a, nb: int, mean_b, var_b
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``pooled`` from each sample's count, mean and variance (ddof = 1; 0 for one sample)
    instead of the samples: a blessed set kept as its moments."""
    mean_a, var_a, mean_b, var_b = (np.asarray(v, np.float64)
                                    for v in (mean_a, var_a, mean_b, var_b))
    dof = na + nb - 2
    if dof < 1:
        raise ValueError(f"the pooled test needs three samples or more in all, not {na + nb}")
    pooled_variance = ((na - 1) * var_a + (nb - 1) * var_b) / dof
    se2 = pooled_variance * (1.0 / na + 1.0 / nb)
    undefined = ~(se2 > 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(undefined, 0.0, (mean_a - mean_b) / np.sqrt(se2))
    p = _exact(mean_a, mean_b, _two_sided(t, float(dof)), undefined)
    return t, np.full(np.shape(t), float(dof)), p


def two_sample(a, b) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """Welch's test when both sides have two samples or more, else the pooled test; the last
    value names the test used (``"welch"`` or ``"pooled"``)."""
    if np.shape(a)[0] >= 2 and np.shape(b)[0] >= 2:
        return (*welch(a, b), "welch")
    return (*pooled(a, b), "pooled")
