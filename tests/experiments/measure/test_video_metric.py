"""``experiments.measure.video_metric``: ColorVideoVDP's JOD on synthetic sequences (identical
sequences score 10; a flicker lowers the score below the floor between reference seeds; an
analytic reference gives an exact floor), the display values it is shown, and the one-line
reason where cvvdp or torch is missing. The JOD tests run where the ``[video]`` extra is
installed and are skipped with that reason elsewhere."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from experiments.measure import flags, video_metric
from experiments.measure.effects import EFFECTS
from experiments.measure.metrics import METRICS
from experiments.measure.video_metric import (
    IDENTICAL,
    JOD,
    VIDEO_EFFECTS,
    effect_sequences,
    jod,
    jod_of_sequences,
    video_metric_unusable,
)
from tests.experiments.study_fixtures import synthetic_buffers

UNUSABLE = video_metric_unusable()
needs_cvvdp = pytest.mark.skipif(UNUSABLE is not None, reason=UNUSABLE or "")
FPS = 12.0
FRAMES, H, W = 12, 32, 40
FLICKER = 20 / 255  # added to every other frame


def _moving(noise: float = 0.0, seed: int = 0) -> np.ndarray:
    """(F, H, W, 3) display values: a pattern drifting to the right, plus seeded noise."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:H, 0:W] / np.array([H, W])[:, None, None]
    frames = [0.45 + 0.25 * np.sin(9 * (x - 0.02 * i)) * np.cos(7 * y) for i in range(FRAMES)]
    video = np.repeat(np.stack(frames)[..., None], 3, -1) * np.array([1.0, 0.9, 0.7])
    return np.clip(video + noise * rng.standard_normal(video.shape), 0, 1).astype(np.float32)


@needs_cvvdp
def test_identical_sequences_score_ten_and_a_flicker_lowers_the_score():
    video = _moving()
    assert jod(video, video, FPS) == IDENTICAL
    flickering = video.copy()
    flickering[1::2] = np.clip(flickering[1::2] + FLICKER, 0, 1)
    steady = np.clip(video + FLICKER / 2, 0, 1)  # the same mean offset, without the flicker
    flicker_jod, steady_jod = jod(flickering, video, FPS), jod(steady, video, FPS)
    assert flicker_jod < 7.0 < steady_jod < IDENTICAL  # the metric sees the flicker


@needs_cvvdp
def test_the_floor_is_the_jod_between_reference_seeds():
    references = np.stack([_moving(noise=0.01, seed=k) for k in range(3)])
    clean = _moving()
    flickering = clean.copy()
    flickering[1::2] = np.clip(flickering[1::2] + FLICKER, 0, 1)
    score = jod_of_sequences(flickering, references, FPS)
    seeds, floor = score.seeds, score.floor
    assert len(seeds.per_seed) == 3 and seeds.low <= seeds.score <= seeds.high <= IDENTICAL
    assert score.floor.low <= score.floor.value <= score.floor.high
    assert 8.0 < score.floor.value < IDENTICAL and not score.floor.exact  # the seeds' own noise
    assert score.seeds.high < score.floor.low  # the flicker lies beyond the noise
    assert flags.is_resolved(JOD, seeds.score, seeds.low, seeds.high, floor.value, floor.low,
                             floor.high)
    # the noise-free sequence itself is within the noise: not resolved
    perfect = jod_of_sequences(clean, references, FPS)
    assert perfect.seeds.score > score.seeds.score
    assert not flags.is_resolved(JOD, perfect.seeds.score, perfect.seeds.low,
                                 perfect.seeds.high, perfect.floor.value, perfect.floor.low,
                                 perfect.floor.high)


@needs_cvvdp
def test_an_analytic_reference_has_an_exact_floor_of_ten():
    clean = _moving()
    score = jod_of_sequences(clean, np.stack([clean, clean]), FPS)
    assert score.seeds.per_seed == (IDENTICAL, IDENTICAL) and score.floor.value == IDENTICAL
    assert score.floor.exact


def test_jod_is_registered_higher_is_better_with_an_error_scale():
    info = METRICS[JOD]
    assert info.higher_is_better and info.valid[1] == IDENTICAL
    assert flags.error_scale(JOD, [10.0, 7.5]).tolist() == [0.0, 2.5]
    # a variant whose JOD is lower than the seed's beyond the seeds' spread is worse
    assert flags.is_worse_by_seeds(JOD, [6.0, 6.1, 5.9], [8.0, 8.1, 7.9])
    assert not flags.is_worse_by_seeds(JOD, [8.0, 8.1, 7.9], [6.0, 6.1, 5.9])


def test_the_video_metric_compares_the_image_effects_only():
    assert set(VIDEO_EFFECTS) == {n for n, e in EFFECTS.items() if e.kind == "image"}
    assert "composite" in VIDEO_EFFECTS and "caustics" not in VIDEO_EFFECTS
    with pytest.raises(ValueError, match="scalar effect"):
        effect_sequences(EFFECTS["caustics"], [])


def test_sequences_are_tone_mapped_and_black_outside_the_mask():
    effect = EFFECTS["reflection"]
    frames = [(synthetic_buffers(offset=0.05 * i),
               [synthetic_buffers(noise=0.01, seed=k) for k in range(2)]) for i in range(3)]
    test, references = effect_sequences(effect, frames)
    assert test.shape == (3, *synthetic_buffers()["final"].shape)
    assert references.shape == (2, *test.shape) and test.dtype == np.float32
    water = synthetic_buffers()["water_mask"] > 0.5
    assert (test[:, ~water] == 0).all() and (test[:, water] > 0).all() and test.max() <= 1
    composite, _ = effect_sequences(EFFECTS["composite"], frames)  # no mask: every pixel
    assert (composite > 0).all()


def test_a_missing_cvvdp_is_one_line_naming_the_extra(monkeypatch):
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "pycvvdp" else real(name, *a))
    video_metric.video_metric_unusable.cache_clear()
    try:
        reason = video_metric.video_metric_unusable()
    finally:
        video_metric.video_metric_unusable.cache_clear()
    assert reason is not None and "\n" not in reason
    assert "cvvdp" in reason and 'pip install -e ".[video]"' in reason
    if importlib.util.find_spec("torch") is None:
        assert "torch is not installed" in video_metric_unusable()
