"""``bench reference --seeds K`` with K >= 3: the seed-to-seed composite SSIM is the mean over
all K(K-1)/2 pairs, with the jackknife interval over seeds."""

from __future__ import annotations

import re

import numpy as np
import pytest

from experiments.measure.metrics import ssim_image
from experiments.measure.seed_statistics import pair_mean_interval
from scene.images import read_exr, write_exr
from waterbench.bench import pair_mean_line


def test_the_pair_mean_is_over_every_pair_with_its_interval(tmp_path):
    rng = np.random.default_rng(5)
    base = rng.uniform(0.2, 0.8, (24, 32, 3))
    dirs = []
    for seed in range(4):
        (tmp_path / f"seed{seed}").mkdir()
        write_exr(tmp_path / f"seed{seed}" / "final.exr",
                  base + 0.05 * rng.standard_normal(base.shape))
        dirs.append(tmp_path / f"seed{seed}")
    line = pair_mean_line(dirs)
    found = re.fullmatch(r"seed to seed over 6 pairs of 4 seeds: composite SSIM ([\d.]+) "
                         r"\(95% interval ([\d.]+) \.\. ([\d.]+)\)", line)
    assert found, line
    images = [read_exr(d / "final.exr") for d in dirs]
    pairs = {(i, j): ssim_image(images[i], images[j]) for i in range(4) for j in range(i + 1, 4)}
    mean, low, high = pair_mean_interval(pairs, 4)
    assert [float(v) for v in found.groups()] == pytest.approx([mean, low, high], abs=6e-5)
    assert low < mean < high
