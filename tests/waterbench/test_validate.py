"""`waterbench validate reference` on stand-in renders: one line per region with its p-values,
validation.json with every p, exit 1 when a region differs and 0 when all agree, and a
one-line error for counts the test cannot use."""

import json

import numpy as np
import pytest

from reference import validation
from waterbench.cli import main

H, W = 6, 8


def stand_in(shift: float):
    """A ``render_validation`` that returns noisy batches, the plain's water shifted."""

    def render(scene, out_dir, *, size, plain_spp, seeds, batches, quality):
        rng = np.random.default_rng(seeds * 100 + batches)
        water = np.zeros((H, W), bool)
        water[H // 2:] = True
        hybrid = 0.5 + 0.01 * rng.standard_normal((seeds, H, W, 3))
        plain = 0.5 + 0.01 * rng.standard_normal((batches, H, W, 3))
        plain[:, water] += shift
        return validation.ValidationRenders(hybrid=hybrid, plain=plain, water=water,
                                            hybrid_spp=16, photons=1024,
                                            plain_spp=plain_spp)

    return render


def run(monkeypatch, tmp_path, shift: float, capsys):
    monkeypatch.setattr(validation, "render_validation", stand_in(shift))
    status = main(["validate", "reference", "--scene", "flat", "--spp", "64", "--seeds", "4",
                   "--batches", "8", "--out", str(tmp_path)])
    return status, capsys.readouterr().out, json.loads((tmp_path / "validation.json").read_text())


def test_agreeing_renderers_exit_0_with_a_line_per_region(monkeypatch, tmp_path, capsys):
    status, out, report = run(monkeypatch, tmp_path, 0.0, capsys)
    assert status == 0, out
    lines = {line.split()[0]: line for line in out.splitlines() if line.startswith("  ")
             and line.split()[0] in ("all", "water", "other")}
    assert set(lines) == {"all", "water", "other"}
    for name, line in lines.items():
        region = report["regions"][name]
        assert len(region["p"]) == 3 and region["agree"]
        assert " ".join(format(p, ".2g") for p in region["p"]) in line
        assert line.endswith("agree")
    assert report["agree"] and report["alpha"] == 0.01 and report["tests"] == 9
    assert report["hybrid_batches"] == 4 and report["plain_batches"] == 8


def test_a_differing_region_exits_1(monkeypatch, tmp_path, capsys):
    status, out, report = run(monkeypatch, tmp_path, 0.05, capsys)
    assert status == 1, out
    assert not report["regions"]["water"]["agree"] and report["regions"]["other"]["agree"]
    assert max(report["regions"]["water"]["p"]) < report["level"]
    assert "the renderers differ in: all, water" in out


@pytest.mark.parametrize(("option", "value", "error"), [
    ("--seeds", "1", "--seeds and --batches must be 2 or more"),
    ("--batches", "0", "--seeds and --batches must be 2 or more"),
    ("--alpha", "1.5", "--alpha must lie between 0 and 1"),
    ("--spp", "0", "--spp must be positive"),
])
def test_unusable_counts_are_one_error_line(option, value, error, capsys):
    assert main(["validate", "reference", "--scene", "flat", option, value]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and error in err and len(err.strip().splitlines()) == 1
