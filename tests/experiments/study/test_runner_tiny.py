"""A tiny study for real, end to end through the command line: both renderers (one real-time
render and the two reference seeds of the noise floor, at 24x24 and preview quality), the
comparisons, the results and the figures.

The smoke study (``test_study_end_to_end.py``) checks the same path on every effect but is
marked ``slow``; this one keeps both real renderers and ``waterbench study`` in ``make test``.
"""

import math

import numpy as np
import pytest
import tomli_w

from experiments.measure.effects import EFFECTS
from experiments.study.results import read_results
from scene.files import read_json
from scene.images import read_exr
from waterbench.cli import main

pytestmark = [pytest.mark.gl, pytest.mark.mitsuba]

TINY = {"name": "tiny", "scenes": ["pool"], "effects": ["fresnel", "caustics"],
        "size": [24, 24], "quality": "preview"}


def test_a_tiny_study_renders_compares_and_draws_for_real(tmp_path, capsys):
    path = tmp_path / "tiny.toml"
    path.write_text(tomli_w.dumps(TINY))
    out = tmp_path / "out"
    run = ["study", "run", str(path), "--out", str(out), "--workers", "0", "--no-progress"]
    assert main(run) == 0
    assert "3 renders made, 0 reused; 2 comparisons made" in capsys.readouterr().out

    table = read_results(out)
    assert set(table.effect) == set(TINY["effects"])
    for name in TINY["effects"]:
        rows = table[table.effect == name]
        assert set(rows.metric) == set(EFFECTS[name].metrics), name
        assert all(math.isfinite(score) for score in rows.score), name
        assert not rows.noise_floor.isna().any(), name
    assert (table.realtime_ms > 0).all() and (table.reference_s > 0).all()

    renders = {read_json(meta)["renderer"]: meta.parent
               for meta in (out / "renders").glob("*/meta.json")}
    assert set(renders) == {"realtime", "reference"}
    for folder in renders.values():
        final = read_exr(folder / "final.exr")
        assert final.shape[:2] == (24, 24) and np.isfinite(final).all()
        assert final.std() > 0  # a picture, not a constant

    assert main(["study", "figures", str(out)]) == 0
    figures = out / "figures"
    assert (figures / "crops_caustics.png").read_bytes()[:4] == b"\x89PNG"
    assert "| pool | caustics | seed |" in (figures / "summary.md").read_text()
