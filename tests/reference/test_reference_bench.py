"""``bench reference`` prints the light tracer's rate, each seed's stage times and, with two
seeds, the reference's own seed-to-seed SSIM and mean radiance."""

from __future__ import annotations

import functools
import re

import pytest

from waterbench.cli import main

pytestmark = pytest.mark.mitsuba


def test_bench_reference_prints_rate_times_and_noise(capsys, monkeypatch):
    from reference import bench
    from reference.quality import preset

    # the light tracer timed on the preview water mesh: the standard one takes seconds to build
    monkeypatch.setattr(bench, "photon_throughput",
                        functools.partial(bench.photon_throughput, quality="preview"))
    triangles = 2 * preset("preview").water_resolution ** 2
    code = main(["bench", "reference", "--photons", str(1 << 18), "--size", "24x24",
                 "--quality", "preview", "--seeds", "2"])
    printed = capsys.readouterr().out
    assert code == 0, printed
    rate = re.search(rf"= ([\d.]+) M paths/s \(water mesh {triangles} triangles\)", printed)
    assert rate and float(rate.group(1)) > 0
    assert printed.count("  total ") == 2
    noise = re.search(r"composite SSIM ([\d.]+), on the water ([\d.]+)", printed)
    assert noise, printed
    assert 0.0 < float(noise.group(1)) < 1.0  # two seeds differ, but not wholly


def test_the_mean_radiance_is_summed_in_double_precision(tmp_path):
    # 512^2 pixels near 0.49 with little noise, where a float32 mean drifts by nearly 1e-3
    import numpy as np

    from scene.images import write_exr
    from waterbench.bench import seed_to_seed_line

    rng = np.random.default_rng(3)
    images = []
    for name in ("a", "b"):
        image = (0.49 + 0.001 * rng.standard_normal((512, 512, 3))).astype(np.float32)
        (tmp_path / name).mkdir()
        write_exr(tmp_path / name / "final.exr", image)
        write_exr(tmp_path / name / "water_mask.exr", np.ones((512, 512), np.float32))
        images.append(image)
    line = seed_to_seed_line(tmp_path / "a", tmp_path / "b")
    printed = re.search(r"mean radiance \(r, g, b\) ([\d., ]+) vs ([\d., ]+)$", line)
    for image, text in zip(images, printed.groups()):
        exact = image.reshape(-1, 3).astype(np.float64).mean(0)
        np.testing.assert_allclose([float(v) for v in text.split(", ")], exact, atol=6e-6)
