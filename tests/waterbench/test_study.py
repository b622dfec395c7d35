"""``study figures`` makes nothing when the figures there were made from the same results,
budget, study.json and code, and makes them again when any of those or a figure changed."""

from __future__ import annotations

import json

from experiments.study.plan import make_plan
from experiments.study.runner import run_study
from experiments.study.study_file import study_from_dict
from tests.experiments.study_fixtures import STUDY, VARIANTS, fill_cache
from waterbench.cli import main


def _figures(out, capsys):
    assert main(["study", "figures", str(out)]) == 0
    return capsys.readouterr().out


def test_figures_are_made_once_per_set_of_inputs(tmp_path, capsys):
    small = {**STUDY, "effects": ["fresnel"], "variants": {}, "sweeps": []}  # one figure
    study = study_from_dict(small, "synthetic.toml", known_variants=VARIANTS)
    out = tmp_path / "out"
    fill_cache(make_plan(study, VARIANTS), out / "renders")
    run_study(study, out, workers=0, show_progress=False, variants=VARIANTS)
    assert "up to date" not in _figures(out, capsys)
    summary = out / "figures" / "summary.md"
    stamp = summary.stat().st_mtime_ns
    assert "up to date" in _figures(out, capsys)
    assert summary.stat().st_mtime_ns == stamp
    summary.unlink()  # a figure gone: made again
    assert "up to date" not in _figures(out, capsys) and summary.is_file()
    info = json.loads((out / "study.json").read_text())
    (out / "study.json").write_text(json.dumps({**info, "source": "elsewhere.toml"}))
    assert "up to date" not in _figures(out, capsys)  # other inputs: made again
    assert "up to date" in _figures(out, capsys)
