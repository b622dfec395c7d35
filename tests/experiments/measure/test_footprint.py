"""The pixel-footprint check: block averages in closed form, and a centre-sampled term that
aliases a pattern finer than a pixel, which the seed floor cannot see."""

import numpy as np
import pytest

from experiments.measure.footprint import box_average, footprint_buffers, footprint_rows


def test_a_block_average_of_a_checker_finer_than_the_block_is_its_mean():
    fine = (np.indices((8, 12)).sum(0) % 2).astype(float)  # period 2 sub-pixels
    mean, share = box_average(fine, np.ones(fine.shape), 2)
    assert mean.shape == (4, 6) and np.all(mean == 0.5) and np.all(share == 1.0)
    mean, _ = box_average(np.dstack([fine, 1 - fine, 2 * fine]), np.ones(fine.shape), 2)
    assert mean.shape == (4, 6, 3) and np.allclose(mean, [0.5, 0.5, 1.0])


def test_a_block_average_counts_only_the_weighted_sub_pixels():
    image = np.arange(16, dtype=float).reshape(4, 4)
    weights = np.zeros((4, 4))
    weights[0, 0] = weights[1, 1] = 1.0  # two of the first block's four
    weights[2:, 2:] = 1.0  # all of the last
    mean, share = box_average(image, weights, 2)
    assert mean[0, 0] == pytest.approx((0 + 5) / 2) and share[0, 0] == 0.5
    assert mean[1, 1] == pytest.approx((10 + 11 + 14 + 15) / 4) and share[1, 1] == 1.0
    assert mean[0, 1] == 0.0 and share[0, 1] == 0.0  # no weight: 0, never a NaN


@pytest.mark.parametrize("shape, weights, factor, message", [
    ((6, 6), (6, 6), 4, "whole number"),
    ((6, 6), (6, 4), 2, "do not match"),
    ((6, 6), (6, 6), 0, "1 or more"),
])
def test_a_block_average_refuses_what_it_cannot_split(shape, weights, factor, message):
    with pytest.raises(ValueError, match=message):
        box_average(np.zeros(shape), np.ones(weights), factor)


def stripes(width: int, height: int, period: float, phase: float = 0.0) -> np.ndarray:
    """Vertical stripes of radiance, 1 for the first half of each period, 0 for the second,
    sampled at pixel centres."""
    x = (np.arange(width) + 0.5 + phase) / period
    row = ((x % 1.0) < 0.5).astype(np.float32)
    return np.repeat(np.repeat(row[None, :, None], height, 0), 3, 2)


def render(width, height, refraction, seed_noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    water = np.ones((height, width), np.float32)
    noise = rng.normal(0.0, seed_noise, refraction.shape).astype(np.float32)
    return {"refraction": np.clip(refraction + noise, 0, None), "water_mask": water}


def test_a_pattern_finer_than_a_pixel_aliases_in_the_centre_samples_but_not_the_floor():
    """Stripes of period 1.5 pixels: every pixel's footprint holds 2/3 of a period, so its
    average is smooth, but the centre samples alias to a pattern of period 3 pixels that
    both seeds share. The floor (the seeds' noise only) stays near 1 while the centre
    samples score far below it; a render whose terms are the footprint averages scores 1."""
    w, h, factor = 48, 16, 4
    centre = stripes(w, h, 1.5)
    fine = stripes(w * factor, h * factor, 1.5 * factor)
    big = render(w * factor, h * factor, fine)
    small = [render(w, h, centre, 0.002, 0), render(w, h, centre, 0.002, 1)]
    rows = {(r["effect"], r["metric"]): r for r in footprint_rows(small, big, factor)}
    ssim = rows["refraction", "ssim"]
    assert ssim["seed_floor"] > 0.99
    assert ssim["centre_vs_footprint"] < 0.5
    assert rows["refraction", "flip"]["centre_vs_footprint"] > 5 * rows["refraction",
                                                                          "flip"]["seed_floor"]
    # the footprint average itself, as a small render's terms: nothing to alias
    averaged = footprint_buffers(big, factor)
    exact = [{**small[0], "refraction": averaged["refraction"]},
             {**small[1], "refraction": averaged["refraction"]}]
    exact_rows = {(r["effect"], r["metric"]): r for r in footprint_rows(exact, big, factor)}
    assert exact_rows["refraction", "ssim"]["centre_vs_footprint"] == pytest.approx(1.0)
    # each pixel's average of its footprint's 4 sub-pixel stripes, in closed form: the
    # fraction of its four sub-pixel centres inside a bright half-period
    sub = ((np.arange(w * factor) + 0.5) / (1.5 * factor)) % 1.0 < 0.5
    assert np.allclose(averaged["refraction"][0, :, 0], sub.reshape(w, factor).mean(1))


def test_the_masks_are_set_where_they_cover_half_of_the_footprint():
    mask = np.zeros((4, 4), np.float32)
    mask[0, :2] = 1.0  # half of the first block
    mask[2, 2] = 1.0  # a quarter of the last
    averaged = footprint_buffers({"water_mask": mask,
                                  "refraction": np.ones((4, 4, 3), np.float32)}, 2)
    assert averaged["water_mask"].tolist() == [[1.0, 0.0], [0.0, 0.0]]


def test_an_effect_is_averaged_over_the_sub_pixels_its_mask_covers():
    """A footprint half water: the refraction average is the water half's, not the block's."""
    mask = np.zeros((4, 4), np.float32)
    mask[:, :1] = 1.0  # the first column: half of each left block's sub-pixels
    mask[:, 2:] = 1.0  # the right blocks wholly
    refraction = np.zeros((4, 4, 3), np.float32)
    refraction[:, :1] = 2.0  # the water's radiance
    refraction[:, 1] = 10.0  # the solid's beside it, which the water term never sees
    refraction[:, 2:] = 1.0
    averaged = footprint_buffers({"water_mask": mask, "refraction": refraction}, 2)
    assert np.allclose(averaged["refraction"][:, 0], 2.0)
    assert np.allclose(averaged["refraction"][:, 1], 1.0)
    assert averaged["water_mask"].tolist() == [[1.0, 1.0], [1.0, 1.0]]
