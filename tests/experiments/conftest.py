"""Fixtures of the harness tests (helpers in ``study_fixtures``)."""

from __future__ import annotations

import pytest

from experiments.study.plan import make_plan
from experiments.study.study_file import study_from_dict
from tests.experiments.study_fixtures import (
    STUDY,
    VARIANTS,
    fill_cache,
    synthetic_buffers,
    write_render_dir,
)


@pytest.fixture
def render_dirs(tmp_path):
    """Three render directories: real-time (offset 0.05), reference seeds 0 and 1."""
    dirs = {"rt": tmp_path / "rt", "ref0": tmp_path / "ref0", "ref1": tmp_path / "ref1"}
    write_render_dir(dirs["rt"], synthetic_buffers(offset=0.05, noise=0.01, seed=3))
    write_render_dir(dirs["ref0"], synthetic_buffers(), "reference", 2000.0)
    write_render_dir(dirs["ref1"], synthetic_buffers(noise=0.002, seed=1), "reference", 2000.0)
    return dirs


@pytest.fixture
def study_out(tmp_path):
    study = study_from_dict(dict(STUDY), "synthetic.toml", known_variants=VARIANTS)
    plan = make_plan(study, VARIANTS)
    fill_cache(plan, tmp_path / "out" / "renders")
    return study, plan, tmp_path / "out"
