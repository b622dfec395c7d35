"""`waterbench validate reference` on stand-in renders: one line per region with its p-values,
validation.json with every p, exit 1 when a region differs and 0 when all agree, and a
one-line error for counts the test cannot use."""

import json
from pathlib import Path

import numpy as np
import pytest

import reference
from reference import validation
from scene.images import write_exr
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


def striped_reference(scene, out_dir, *, size, quality, seed):
    """A stand-in reference render: water everywhere, its refraction vertical stripes of
    period 1.5 pixels of the 32-pixel-wide render, sampled at pixel centres."""
    w, h = size
    period = 1.5 * w / 32
    x = (np.arange(w) + 0.5) / period
    stripes = np.repeat(((x % 1.0) < 0.5)[None, :, None], h, 0).astype(np.float32)
    rng = np.random.default_rng(seed)
    out = Path(out_dir)
    out.mkdir(parents=True)
    ones = np.ones((h, w), np.float32)
    for stem in ("water_mask", "caustic_mask", "solid_mask", "fresnel", "absorption",
                 "caustics", "shadows"):
        write_exr(out / f"{stem}.exr", ones)
    for stem in ("reflection", "refraction", "final"):
        image = np.repeat(stripes, 3, 2) if stem == "refraction" else np.full((h, w, 3), 0.5)
        write_exr(out / f"{stem}.exr", (image + 0.001 * rng.standard_normal((h, w, 3))
                                        ).astype(np.float32))
    return {}


def test_footprint_scores_an_aliased_term_far_below_its_seed_floor(monkeypatch, tmp_path,
                                                                    capsys):
    monkeypatch.setattr(reference, "render_reference", striped_reference)
    status = main(["validate", "footprint", "--scene", "flat", "--size", "32x16", "--factor",
                   "4", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert status == 0
    report = json.loads((tmp_path / "footprint.json").read_text())
    assert report["factor"] == 4 and report["size"] == [32, 16]
    rows = {(r["effect"], r["metric"]): r for r in report["rows"]}
    assert rows["refraction", "ssim"]["seed_floor"] > 0.99
    assert rows["refraction", "ssim"]["centre_vs_footprint"] < 0.5
    assert rows["reflection", "ssim"]["centre_vs_footprint"] > 0.99  # nothing to alias
    lines = [line for line in out.splitlines() if "centre vs footprint" in line]
    assert len(lines) == len(report["rows"])
    assert {(tmp_path / n).is_dir() for n in ("seed-0", "seed-1", "footprint")} == {True}


@pytest.mark.parametrize(("options", "error"), [
    (["--factor", "1"], "--factor"),
    (["--size", "sixteen"], "--size"),
    (["--size", "12000x12000"], "24000x24000"),
])
def test_footprint_refuses_unusable_options_in_one_line(options, error, capsys):
    assert main(["validate", "footprint", "--scene", "flat", *options]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and error in err[0]


@pytest.mark.slow
def test_footprint_of_the_flat_scene_finds_its_tile_joints_aliased(tmp_path, capsys):
    """The flat scene's tiled floor seen through still water: the joints are thinner than a
    pixel at 32x32, so the refraction term's centre samples alias (far below the seed floor)
    while the final image, which the reference already averages over each pixel, does not."""
    assert main(["validate", "footprint", "--scene", "flat", "--size", "32x32",
                 "--out", str(tmp_path)]) == 0
    rows = {(r["effect"], r["metric"]): r
            for r in json.loads((tmp_path / "footprint.json").read_text())["rows"]}
    refraction, final = rows["refraction", "ssim"], rows["composite", "ssim"]
    assert refraction["centre_vs_footprint"] < refraction["seed_floor"] - 0.2
    assert final["centre_vs_footprint"] > final["seed_floor"] - 0.05
