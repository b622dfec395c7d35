"""The temporal (flicker) error of an animation: how the real-time buffer changes from frame to
frame against how the reference changes, with a noise floor from the reference's seeds.

Frames t_0 .. t_{n-1}: per frame i the real-time buffer A_i and K reference seeds B_i^(k), each
frame with seeds of its own (``experiments.study.animation``). Per pair of consecutive frames
and per element e (a pixel and channel under the effect's mask, set in both frames of the pair,
in both renderers and in every seed):

    dA_i = A_{i+1} - A_i,    dB_i^(k) = B_{i+1}^(k) - B_i^(k),    D_i^(k) = dA_i - dB_i^(k).

Every number is a function of the pooled sums over all pairs' elements (a pair weighs by its
masked elements), G_jk = mean over (i, e) of D^(j) D^(k) and P_jk = mean of (dB^(j) - dB^(k))^2:

- per seed F_k = sqrt(G_kk), the RMS error of the temporal difference against seed k; the
  score is the mean over seeds with Student's t interval (``seed_statistics.mean_interval``);
- the noise floor, per pair of seeds j < k, sqrt(P_jk) (= sqrt(G_jj + G_kk - 2 G_jk), since
  dB^(j) - dB^(k) = D^(k) - D^(j)); the floor is the mean over pairs with the jackknife interval
  over seeds (``seed_statistics.pair_mean_interval``), as the still floors; *exact* when every
  P_jk is 0 (an analytic reference term);
- debiased, U = sum_{j != k} G_jk / (K (K - 1)), reported as sqrt(max(U, 0)); its interval is
  the leave-one-seed-out jackknife of U (K >= 3) mapped through the same root
  (``experiments.measure.debiased`` does the same for still squared errors).

Since dA_i - dmu_i = e_{i+1} - e_i for the error map e_i = A_i - mu_i (mu the noise-free
reference), the score is the RMS frame-to-frame change of the error: a constant error (a fixed
bias, a static misplacement) gives 0, an error that changes wholly between frames gives about
sqrt(2) x the still RMSE, and a real-time term that alternates by +/- a gives 2 a.

Why the floor accounts for the reference's frame-to-frame noise. Write B_i^(k) = mu_i + n_i^(k),
the noise of zero mean and independent between seeds, and the true temporal error
T_i = dA_i - (mu_{i+1} - mu_i). With v = Var(n_{i+1} - n_i) per element (s_i^2 + s_{i+1}^2 when
each frame has its own seeds, so that consecutive frames' noise is independent; 2 sigma^2 for a
noise of variance sigma^2 in every frame):

    E[D^(k) D^(k)] = T^2 + v,    E[(dB^(j) - dB^(k))^2] = 2 v,    E[D^(j) D^(k)] = T^2 (j != k).

The reference's noise changes from frame to frame, so a comparison of temporal differences sees
it in both frames of every pair: on the squared scale a perfect real-time render (T = 0) scores
v, half of the floor's 2 v (the relation of a still score to its floor), and the score is
*resolved* (``experiments.measure.flags``, the one rule) only where its interval lies above the
floor's, roughly where T^2 > v. Without the floor every technique would seem to flicker by the
reference's noise. The debiased U has expectation mean(T^2) whatever v is; it uses only the
independence between seeds, so it stays unbiased where consecutive frames' noise correlates.

Values: image effects are compared on the tone-mapped images (``scene.images.tonemap``, as
PSNR), so that a sun glint does not outweigh the water; scalar maps in their own unit; geometry
on the surface position (m).

Example::

    >>> result = flicker_of_arrays(test_frames, reference_frames)   # (F, ...), (F, K, ...)
    >>> result.seeds.score, result.floor.value, result.seeds.debiased
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from experiments.measure.debiased import to_metric
from experiments.measure.effects import Effect, as_rgb, effect_mask
from experiments.measure.seed_scores import NoiseFloor, SeedScore, clipped
from experiments.measure.seed_statistics import (
    jackknife_interval,
    mean_interval,
    pair_mean_interval,
    seed_pairs,
)
from scene.images import tonemap

FLICKER = "flicker"  # the metric name of the temporal rows
NAN = math.nan


@dataclass(frozen=True)
class SequenceScore:
    """A score of a whole frame sequence against K reference seeds: the per-seed scores with
    their mean, interval and (where the metric has one) debiased value, and the noise floor
    over the pairs of seeds, as ``seed_scores`` gives them for a single frame. The flicker
    score also counts what it pooled: (pixel, channel) elements and frame pairs."""
    seeds: SeedScore
    floor: NoiseFloor
    elements: int = 0
    frame_pairs: int = 0


class TemporalSums:
    """The pooled sums of the module's formulas, added one frame pair at a time (so that a
    long animation never holds more than two frames)."""

    def __init__(self, seeds: int):
        if seeds < 2:
            raise ValueError("a temporal score needs two reference seeds or more")
        self.gram = np.zeros((seeds, seeds))  # sum of D^(j) D^(k)
        self.pair_squares = np.zeros((seeds, seeds))  # sum of (dB^(j) - dB^(k))^2
        self.count = 0
        self.frame_pairs = 0

    def add(self, test_difference, reference_differences) -> None:
        """One frame pair: dA (n,) and dB (K, n) on the same n elements."""
        d_a = np.asarray(test_difference, np.float64).reshape(-1)
        d_b = np.asarray(reference_differences, np.float64).reshape(len(self.gram), -1)
        if d_b.shape[1] != d_a.size:
            raise ValueError(f"{d_a.size} real-time elements but {d_b.shape[1]} reference ones")
        errors = d_a[None, :] - d_b
        for j in range(len(self.gram)):
            for k in range(j, len(self.gram)):
                self.gram[j, k] += float(np.dot(errors[j], errors[k]))
                self.gram[k, j] = self.gram[j, k]
                if k > j:
                    self.pair_squares[j, k] += float(np.sum((d_b[j] - d_b[k]) ** 2))
        self.count += d_a.size
        self.frame_pairs += 1

    def result(self) -> SequenceScore:
        return temporal_score(self.gram, self.pair_squares, self.count, self.frame_pairs)


def _pair_product_mean(gram: np.ndarray) -> float:
    """U: the mean of G_jk over ordered pairs j != k."""
    count = len(gram)
    return float((gram.sum() - np.trace(gram)) / (count * (count - 1)))


def temporal_score(gram, pair_squares, count: int, frame_pairs: int = 0) -> SequenceScore:
    """The score, floor and debiased score from the pooled sums (``TemporalSums``)."""
    seeds = len(gram)
    pairs = len(seed_pairs(seeds))
    if count == 0:
        return SequenceScore(SeedScore((NAN,) * seeds, NAN, NAN, NAN),
                             NoiseFloor(NAN, NAN, NAN, False, pairs), 0, frame_pairs)
    g = np.asarray(gram, np.float64) / count
    per_seed = tuple(math.sqrt(max(float(g[k, k]), 0.0)) for k in range(seeds))
    score, low, high = mean_interval(per_seed)
    squares = {(j, k): float(pair_squares[j][k]) / count for j, k in seed_pairs(seeds)}
    floor, floor_low, floor_high = pair_mean_interval(
        {pair: math.sqrt(max(value, 0.0)) for pair, value in squares.items()}, seeds)
    exact = all(value == 0.0 for value in squares.values())
    u = _pair_product_mean(g)
    u_low = u_high = NAN
    if seeds >= 3:
        leave_one_out = [_pair_product_mean(np.delete(np.delete(g, k, 0), k, 1))
                         for k in range(seeds)]
        u_low, u_high = jackknife_interval(u, leave_one_out)
    d_low, d_high = (to_metric("rmse", u_low), to_metric("rmse", u_high))
    return SequenceScore(
        SeedScore(per_seed, score, *clipped(FLICKER, low, high), to_metric("rmse", u),
                  d_low, d_high),
        NoiseFloor(floor, *clipped(FLICKER, floor_low, floor_high), exact, pairs),
        count, frame_pairs)


def flicker_of_arrays(test_frames, reference_frames, masks=None) -> SequenceScore:
    """The temporal score of plain arrays: ``test_frames`` (F, ...), ``reference_frames``
    (F, K, ...) and optionally ``masks`` (F, ...) of bool, broadcast over the trailing axes;
    a pair uses the elements set in both of its frames."""
    test = np.asarray(test_frames, np.float64)
    references = np.asarray(reference_frames, np.float64)
    if references.shape[0] != test.shape[0] or references.shape[2:] != test.shape[1:]:
        raise ValueError(f"frames {test.shape} and reference frames {references.shape} differ")
    sums = TemporalSums(references.shape[1])
    for i in range(len(test) - 1):
        keep = np.ones(test.shape[1:], bool)
        if masks is not None:
            keep = np.broadcast_to(np.asarray(masks[i], bool) & np.asarray(masks[i + 1], bool),
                                   test.shape[1:])
        sums.add((test[i + 1] - test[i])[keep],
                 np.stack([(references[i + 1, k] - references[i, k])[keep]
                           for k in range(references.shape[1])]))
    return sums.result()


def effect_values(effect: Effect, buffers: dict, mask) -> np.ndarray:
    """The values the temporal score compares for ``effect`` under ``mask`` (None: every
    pixel), flattened over pixels and channels."""
    image = np.asarray(buffers[effect.buffer], np.float64)
    if effect.kind == "image":
        image = tonemap(as_rgb(image))
    return (image if mask is None else image[mask]).reshape(-1)


class EffectFlicker:
    """The temporal score of one effect, fed frame by frame with each frame's buffers (buffer
    stem -> array, as ``effects.load_buffers`` reads them): the real-time render's and the K
    reference seeds' of that frame."""

    def __init__(self, effect: Effect, seeds: int):
        self.effect = effect
        self.sums = TemporalSums(seeds)
        self.previous: tuple[dict, list[dict]] | None = None

    def add_frame(self, test: dict, references: list[dict]) -> None:
        if self.previous is not None:
            last_test, last_references = self.previous
            mask = effect_mask(self.effect, test, [last_test, *last_references, *references])
            d_a = effect_values(self.effect, test, mask) - effect_values(self.effect, last_test,
                                                                         mask)
            d_b = np.stack([effect_values(self.effect, now, mask)
                            - effect_values(self.effect, before, mask)
                            for now, before in zip(references, last_references, strict=True)])
            self.sums.add(d_a, d_b)
        self.previous = (test, references)

    def result(self) -> SequenceScore:
        return self.sums.result()
