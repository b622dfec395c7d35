"""Debiased scores on real renders: the same real-time image against references of 1x and 4x
the samples (view, term samples and photons), four seeds each. The raw squared-error scores
carry the reference's variance and disagree beyond their intervals; the debiased ones agree
within them (their intervals overlap)."""

from __future__ import annotations

import dataclasses

import pytest

import realtime
import reference
from experiments.measure.effects import EFFECTS, buffers_needed, load_buffers
from experiments.measure.seed_scores import scores_over_seeds
from realtime.presets import PRESETS
from reference.quality import preset
from scene.loading import load_scene

pytestmark = [pytest.mark.gl, pytest.mark.mitsuba, pytest.mark.slow]

SIZE, SEEDS = (64, 48), 4
CHECKS = (("caustics", "rmse"), ("composite", "psnr"), ("composite", "relmse"))


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    out = tmp_path_factory.mktemp("debiased")
    scene = load_scene("flat")
    realtime.render_realtime(scene, out / "rt", size=SIZE, variants=dict(PRESETS["best"]))
    base = preset("preview")
    qualities = {"1x": base, "4x": dataclasses.replace(
        base, spp=4 * base.spp, term_spp=4 * base.term_spp, photons=4 * base.photons)}
    for label, quality in qualities.items():
        for seed in range(SEEDS):
            reference.render_reference(scene, out / f"{label}-{seed}", size=SIZE,
                                       quality=quality, seed=seed)
    return out


@pytest.mark.parametrize(("effect", "metric"), CHECKS)
def test_debiased_scores_agree_across_sample_counts_and_raw_ones_do_not(renders, effect,
                                                                        metric):
    definition = EFFECTS[effect]
    stems = buffers_needed(definition, [metric])
    test = load_buffers(renders / "rt", stems)
    scores = {label: scores_over_seeds(definition, test, [
        load_buffers(renders / f"{label}-{seed}", stems) for seed in range(SEEDS)],
        [metric])[metric] for label in ("1x", "4x")}
    one, four = scores["1x"], scores["4x"]
    assert one.high < four.low or four.high < one.low, (one, four)  # raw: biased apart
    # debiased: the two intervals overlap, and the 1x interval holds the 4x estimate
    assert one.debiased_low <= four.debiased_high and four.debiased_low <= one.debiased_high
    assert one.debiased_low <= four.debiased <= one.debiased_high, (one, four)
