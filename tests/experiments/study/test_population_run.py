"""A population study through the runner, on a cache of synthetic renders: its scenes are
ordinary study scenes (rows with ``scene = "p000"``), ``OUT/population`` holds each drawn scene
as a scene file and the design, both loading back to the study's scenes, and the population's
tables are written after the results; ``--dry-run`` says the population's size and redraws."""

from __future__ import annotations

import pandas as pd
import pytest
import tomli_w

from experiments.study import population_tables
from experiments.study.plan import make_plan
from experiments.study.population import population_line
from experiments.study.results import read_results
from experiments.study.runner import run_study
from experiments.study.study_file import study_from_dict
from scene.loading import load_scene
from tests.experiments.study_fixtures import STUDY, VARIANTS, fill_cache
from waterbench.cli import main

RANGES = {"sun.elevation_deg": [20.0, 70.0], "water.waves.0.amplitude": [0.0, 2.0],
          "pool.floor_material": ["tiles", "deck"]}  # amplitudes above 1.577 m are redrawn
POPULATION = {**STUDY, "name": "population", "scenes": [], "effects": ["fresnel"],
              "variants": {"fresnel": ["seed", "exact"]}, "sweeps": [],
              "population": {"count": 6, "seed": 3, "base": "pool", "ranges": RANGES}}


def _study(count=6, **changes):
    data = {**POPULATION, **changes,
            "population": {**POPULATION["population"], "count": count}}
    return study_from_dict(data, "population.toml", known_variants=VARIANTS)


@pytest.fixture
def tables_calls(monkeypatch):
    """The calls of ``write_population_tables``, with what the results held at each."""
    calls = []

    def record(out_dir):
        calls.append((out_dir, sorted(set(read_results(out_dir).scene))))
        return []

    monkeypatch.setattr(population_tables, "write_population_tables", record)
    return calls


def _run(study, out):
    fill_cache(make_plan(study, VARIANTS), out / "renders")
    return run_study(study, out, workers=0, show_progress=False, variants=VARIANTS)


def test_a_population_runs_and_writes_its_scenes_and_design(tmp_path, tables_calls):
    study = _study()
    assert study.population.redraws > 0  # the design has redrawn points to record
    out = tmp_path / "out"
    summary = _run(study, out)
    assert summary.renders_done == 0 and not summary.failures
    assert set(summary.table.scene) == {f"p00{i}" for i in range(6)}
    assert tables_calls == [(out, sorted(study.scenes))]  # after the results are written

    folder = out / "population"
    assert sorted(p.name for p in folder.iterdir()) == [
        "design.csv", *(f"p00{i}.toml" for i in range(6))]
    for label, scene in study.scenes.items():
        assert load_scene(folder / f"{label}.toml") == scene
    design = pd.read_csv(folder / "design.csv", dtype={"label": str})
    assert list(design.columns) == ["label", "index", "redraws", *RANGES]
    for row in design.itertuples(index=False):
        draw = study.population.draws[row.label]
        assert (row.index, row.redraws) == (draw.index, draw.redraws)
        assert list(row)[3:] == list(draw.values.values())  # exact: floats round-trip


def test_a_smaller_population_or_none_leaves_no_stale_files(tmp_path, tables_calls):
    out = tmp_path / "out"
    _run(_study(count=6), out)
    _run(_study(count=4), out)
    folder = out / "population"
    assert sorted(p.name for p in folder.glob("*.toml")) == [f"p00{i}.toml" for i in range(4)]
    assert len(pd.read_csv(folder / "design.csv")) == 4
    plain = study_from_dict({**STUDY, "effects": ["fresnel"], "variants": {}, "sweeps": []},
                            "plain.toml", known_variants=VARIANTS)
    _run(plain, out)
    assert not folder.exists()
    assert len(tables_calls) == 2  # a study without a population makes no population tables


def test_dry_run_says_the_populations_size_and_redraws(tmp_path, capsys):
    path = tmp_path / "population.toml"
    path.write_text(tomli_w.dumps(POPULATION))
    out = tmp_path / "out"
    assert main(["study", "run", str(path), "--out", str(out), "--dry-run"]) == 0
    stdout = capsys.readouterr().out
    line = ("population: 6 scenes drawn around pool (sobol, seed 3, 3 parameters); 1 redraw "
            "of invalid points")
    assert line in stdout.splitlines() and population_line(_study().population) == line
    assert not out.exists()
