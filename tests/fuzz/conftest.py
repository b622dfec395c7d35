"""Fixtures of the fuzz tests: pristine inputs that each example copies and damages.

- ``pristine_dirs``: a real-time and a reference render directory of synthetic buffers whose
  ``meta.json`` records the resolved pool scene (what ``compare --set`` checks);
- ``study_folder``: the output folder of a small synthetic study (two effects: results, rows,
  cached renders), what ``study check`` and ``study figures`` read;
- every fuzz module is marked ``generated`` (``pytestmark``): ``pytest -m generated tests/fuzz``
  (and ``make test-nightly``) runs 1,000 inputs per kind (``tests/conftest.py``), ``make test``
  and a plain ``pytest`` 25.
"""

from __future__ import annotations

import pytest

from tests.experiments.study_fixtures import (
    STUDY,
    VARIANTS,
    fill_cache,
    synthetic_buffers,
    write_render_dir,
)


@pytest.fixture(scope="session")
def pristine_dirs(tmp_path_factory):
    from scene.files import read_json, write_json
    from scene.loading import load_scene, to_dict

    root = tmp_path_factory.mktemp("dirs")
    write_render_dir(root / "rt", synthetic_buffers(offset=0.05, noise=0.01, seed=3))
    write_render_dir(root / "ref", synthetic_buffers(), "reference", 2000.0)
    for name in ("rt", "ref"):
        meta = read_json(root / name / "meta.json")
        meta["resolved_scene"] = to_dict(load_scene("pool"))
        write_json(root / name / "meta.json", meta)
    return root


@pytest.fixture(scope="session")
def study_folder(tmp_path_factory):
    from experiments.study.plan import make_plan
    from experiments.study.runner import run_study
    from experiments.study.study_file import study_from_dict

    out = tmp_path_factory.mktemp("study") / "out"
    small = {**STUDY, "effects": ["fresnel", "shadows"], "variants": {}, "sweeps": []}
    study = study_from_dict(small, "synthetic.toml", known_variants=VARIANTS)
    fill_cache(make_plan(study, VARIANTS), out / "renders")
    run_study(study, out, workers=0, show_progress=False, variants=VARIANTS)
    return out
