"""The temporal (flicker) score on synthetic sequences whose temporal error is known."""

import math

import numpy as np
import pytest

from experiments.measure.effects import EFFECTS
from experiments.measure.flags import is_resolved
from experiments.measure.temporal import (
    FLICKER,
    EffectFlicker,
    TemporalSums,
    flicker_of_arrays,
)

FRAMES, SEEDS, PIXELS = 12, 5, 6000


def _moving(frames=FRAMES, pixels=PIXELS) -> np.ndarray:
    """The noise-free reference: a pattern travelling across the pixels, (F, n)."""
    x = np.linspace(0.0, 1.0, pixels)
    return np.stack([0.5 + 0.3 * np.sin(8.0 * x + 0.4 * i) for i in range(frames)])


def _noisy(truth: np.ndarray, sigma: float, seed: int = 0) -> np.ndarray:
    """K reference seeds of ``truth`` (F, n), independent noise in every frame: (F, K, n)."""
    rng = np.random.default_rng(seed)
    return truth[:, None, :] + sigma * rng.standard_normal((truth.shape[0], SEEDS,
                                                            truth.shape[1]))


def _resolved(result) -> bool:
    seeds, floor = result.seeds, result.floor
    return bool(is_resolved(FLICKER, seeds.score, seeds.low, seeds.high, floor.value, floor.low,
                            floor.high))


def test_a_known_flicker_is_recovered_within_its_interval():
    truth = _moving()
    amplitude = 0.02  # the real-time pattern's amplitude alternates by +/- 2 %
    test = truth * (1.0 + amplitude * (-1.0) ** np.arange(FRAMES))[:, None]
    result = flicker_of_arrays(test, _noisy(truth, 0.01))
    true_error = math.sqrt(np.mean((np.diff(test, axis=0) - np.diff(truth, axis=0)) ** 2))
    assert result.seeds.debiased_low <= true_error <= result.seeds.debiased_high
    assert result.seeds.debiased == pytest.approx(true_error, rel=0.02)
    assert _resolved(result)  # 0.027 against a floor of 0.02
    assert result.frame_pairs == FRAMES - 1 and result.elements == (FRAMES - 1) * PIXELS


def test_a_static_scene_scores_zero_debiased_and_below_its_floor():
    truth = np.repeat(_moving(1), FRAMES, axis=0)
    result = flicker_of_arrays(truth, _noisy(truth, 0.01, seed=1))
    assert result.seeds.debiased_low == 0.0 <= result.seeds.debiased <= result.seeds.debiased_high
    assert result.seeds.score < result.floor.value
    # v against 2 v
    assert result.seeds.score == pytest.approx(result.floor.value / math.sqrt(2.0), rel=0.02)
    assert not _resolved(result)


def test_noise_only_in_the_reference_is_not_resolved():
    truth = _moving()  # a perfect real-time render of moving water, a very noisy reference
    result = flicker_of_arrays(truth, _noisy(truth, 0.2, seed=2))
    assert not _resolved(result)
    assert result.seeds.debiased_low == 0.0
    assert result.seeds.score > 0.25  # large, yet all of it the reference's noise


def test_the_expected_squared_scores_follow_the_closed_forms():
    """E[F_k^2] = T^2 + 2 sigma^2 and E[floor^2] = 4 sigma^2 for independent per-frame noise
    of variance sigma^2; E[U] = T^2."""
    truth, sigma, offset = _moving(6, 20000), 0.03, 0.015
    test = truth + offset * (-1.0) ** np.arange(6)[:, None]  # T = 2 x offset everywhere
    true_squared = (2.0 * offset) ** 2
    raw, floors, debiased = [], [], []
    for seed in range(20):
        result = flicker_of_arrays(test, _noisy(truth, sigma, seed=seed))
        raw.append(np.mean(np.square(result.seeds.per_seed)))
        floors.append(result.floor.value ** 2)
        debiased.append(result.seeds.debiased ** 2)
    assert np.mean(raw) == pytest.approx(true_squared + 2.0 * sigma**2, rel=0.01)
    assert np.mean(floors) == pytest.approx(4.0 * sigma**2, rel=0.01)
    assert np.mean(debiased) == pytest.approx(true_squared, rel=0.02)


def test_correlated_noise_between_frames_leaves_the_debiased_score_unbiased():
    """Seeds reused in every frame: the floor shrinks, the debiased score does not move."""
    truth, offset = _moving(6, 20000), 0.01
    test = truth + offset * (-1.0) ** np.arange(6)[:, None]
    rng = np.random.default_rng(7)
    same_noise = 0.03 * rng.standard_normal((1, SEEDS, 20000))
    fresh = 0.005 * rng.standard_normal((6, SEEDS, 20000))
    result = flicker_of_arrays(test, truth[:, None, :] + same_noise + fresh)
    assert result.seeds.debiased == pytest.approx(2.0 * offset, rel=0.03)
    assert result.floor.value == pytest.approx(2.0 * 0.005, rel=0.03)  # only the fresh part


def test_an_analytic_reference_has_an_exact_floor():
    truth = _moving(4, 100)
    same = np.repeat(truth[:, None, :], 3, axis=1)
    result = flicker_of_arrays(truth + 0.01 * np.arange(4)[:, None], same)
    assert result.floor.value == 0.0 and result.floor.exact
    seeds = result.seeds
    assert seeds.score == pytest.approx(0.01) and seeds.low == seeds.high == seeds.score
    assert _resolved(result)


def test_masks_pool_only_the_elements_both_frames_cover():
    truth = _moving(3, 10)
    test = truth.copy()
    test[:, 5:] += 1.0 * (-1.0) ** np.arange(3)[:, None]  # flicker outside the mask only
    masks = np.zeros((3, 10), bool)
    masks[:, :5] = True
    masks[1, 0] = False  # left out of both pairs that frame 1 belongs to
    result = flicker_of_arrays(test, np.repeat(truth[:, None, :], 2, axis=1), masks)
    assert result.seeds.score == 0.0 and result.elements == 8


def test_streamed_pairs_equal_one_pass_and_reject_mismatches():
    truth = _moving(5, 300)
    references = _noisy(truth, 0.01, seed=3)
    test = truth + 0.02
    whole = flicker_of_arrays(test, references)
    sums = TemporalSums(SEEDS)
    for i in range(4):
        sums.add(test[i + 1] - test[i], references[i + 1] - references[i])
    streamed = sums.result()
    assert streamed.seeds.per_seed == pytest.approx(whole.seeds.per_seed)
    assert streamed.seeds.debiased == pytest.approx(whole.seeds.debiased)
    with pytest.raises(ValueError, match="two reference seeds"):
        TemporalSums(1)
    with pytest.raises(ValueError, match="elements"):
        sums.add(np.zeros(3), np.zeros((SEEDS, 4)))
    with pytest.raises(ValueError, match="differ"):
        flicker_of_arrays(test, references[:, :, :10])


def test_an_effect_is_fed_frame_by_frame_under_its_mask():
    effect = EFFECTS["fresnel"]
    shape = (8, 10)
    water = np.zeros(shape, np.float32)
    water[4:] = 1.0

    def buffers(value):
        return {"fresnel": np.full(shape, value, np.float32), "water_mask": water}

    flicker = EffectFlicker(effect, 2)
    for i in range(4):  # the real-time term alternates by 0.1, the reference stays still
        flicker.add_frame(buffers(0.2 + 0.05 * (-1) ** i), [buffers(0.2), buffers(0.2)])
    result = flicker.result()
    assert result.seeds.score == pytest.approx(0.1) and result.floor.exact
    assert result.elements == 3 * 40
    image = EffectFlicker(EFFECTS["composite"], 2)  # images: tone-mapped, no mask
    for value in (0.1, 0.1, 0.1):
        frame = {"final": np.full(shape + (3,), value, np.float32)}
        image.add_frame(frame, [frame, frame])
    assert image.result().seeds.score == 0.0 and image.result().elements == 2 * 80 * 3
