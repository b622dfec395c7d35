"""``bench study`` times a fully cached study in fresh processes and prints the paper
study's estimate; a failing study command is one line and exit 2."""

from __future__ import annotations

import re

import tomli_w

from experiments.study.plan import make_plan
from experiments.study.study_file import study_from_dict
from tests.experiments.study_fixtures import STUDY, VARIANTS, fill_cache
from waterbench.cli import main


def test_bench_study_times_cached_passes(tmp_path, capfd):
    small = {**STUDY, "effects": ["fresnel"], "variants": {}, "sweeps": []}
    path = tmp_path / "synthetic.toml"
    path.write_bytes(tomli_w.dumps(small).encode())
    study = study_from_dict(small, str(path), known_variants=VARIANTS)
    out = tmp_path / "out"
    fill_cache(make_plan(study, VARIANTS), out / "renders")
    assert main(["bench", "study", str(path), "--out", str(out), "--repeats", "1"]) == 0
    printed = capfd.readouterr().out  # the study commands print from their own processes
    timed = re.search(r"fully cached: ([\d.]+) s median of 1 .*: ([\d.]+) s\)", printed)
    assert timed, printed
    assert 0.0 < float(timed.group(1)) == float(timed.group(2))
    assert "0 renders made" in printed  # the first pass found every render cached
    assert "paper" in printed and "renders missing" in printed


def test_bench_study_failure_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 3\n")
    assert main(["bench", "study", str(bad), "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and "bad.toml: name" in error[0]
