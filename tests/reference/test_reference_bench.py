"""``bench reference`` prints the light tracer's rate, each seed's stage times and, with two
seeds, the reference's own seed-to-seed SSIM and mean radiance."""

from __future__ import annotations

import re

import pytest

from experiments.cli import main

pytestmark = pytest.mark.mitsuba


def test_bench_reference_prints_rate_times_and_noise(capsys):
    code = main(["bench", "reference", "--photons", str(1 << 18), "--size", "24x24",
                 "--quality", "preview", "--seeds", "2"])
    printed = capsys.readouterr().out
    assert code == 0, printed
    rate = re.search(r"= ([\d.]+) M paths/s", printed)
    assert rate and float(rate.group(1)) > 0
    assert printed.count("  total ") == 2
    noise = re.search(r"composite SSIM ([\d.]+), on the water ([\d.]+)", printed)
    assert noise, printed
    assert 0.0 < float(noise.group(1)) < 1.0  # two seeds differ, but not wholly
