"""The reference's memory estimate (``reference.memory``): a request that cannot fit is refused
before any work with one line, a normal one is not."""

from __future__ import annotations

import pytest

from reference.memory import ReferenceMemoryError, budget_bytes, check_fits, estimate
from reference.mitsuba_scene import half_samples
from reference.quality import preset
from scene.loading import load_scene
from waterbench.cli import main


def test_the_estimate_grows_with_what_the_render_holds():
    pool = load_scene("pool")
    small = estimate(pool, (64, 64), preset("preview"))
    big = estimate(pool, (256, 256), preset("standard"))
    # lanes per pixel: what each half of the view draws, rounding included (64 draws 35)
    assert half_samples(64) == 35
    per_half = half_samples(preset("standard").spp), half_samples(preset("preview").spp)
    assert big["view"] == 256 * 256 * per_half[0] * small["view"] // (64 * 64 * per_half[1])
    assert big["water"] == 16 * small["water"]  # 1024^2 quads against 256^2
    assert big["textures"] > small["textures"] > 0
    # the model errs high of what was measured on this machine (peak RSS, MiB)
    assert sum(small.values()) / 2**20 > 758


def test_a_normal_request_fits_and_a_small_budget_refuses_it(monkeypatch):
    pool = load_scene("pool")
    total = check_fits(pool, (128, 128), "preview")
    assert 0 < total < budget_bytes()
    monkeypatch.setenv("WATERBENCH_REFERENCE_MEMORY_MB", "100")
    with pytest.raises(ReferenceMemoryError, match="100 MiB"):
        check_fits(pool, (128, 128), "preview")


def test_a_huge_request_is_refused_with_one_line(tmp_path, capsys):
    out = tmp_path / "ref"
    code = main(["render", "reference", "--scene", "pool", "--out", str(out),
                 "--size", "16384x16384", "--quality", "paper"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert "--size" in err[0] and "MiB" in err[0] and "16384x16384" in err[0], err
    assert not (out / "meta.json").exists()
