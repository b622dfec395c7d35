"""Damaged scene, study and threshold files through the command line (``waterbench.cli.main``
in this process): exit 0 (still valid) or exit 2 with one line naming the file and the key;
never a traceback, a hang or a NaN in what was accepted.

- scene TOML: ``waterbench scene check FILE``;
- study TOML: ``waterbench study run FILE --out DIR --dry-run`` (plans, renders nothing);
- thresholds TOML: ``waterbench study check DIR --thresholds FILE`` on a synthetic study's
  results (exit 1 is a valid file whose bounds the results cross).

``pytest -m generated tests/fuzz`` runs 1,000 inputs per kind, ``make test`` 25 (see
tests/conftest.py).
"""

from __future__ import annotations

import math
import re
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import given

from experiments.measure.thresholds import THRESHOLDS_PATH, load_thresholds
from scene.loading import load_scene, shipped_scenes, to_dict
from tests.fuzz.mutations import assert_clean_failure, mutated, run_cli
from tests.fuzz.tally import FUZZ_TALLY

pytestmark = pytest.mark.generated

POOL = shipped_scenes()["pool"].read_bytes()
SMOKE = (Path("experiments/study/studies/smoke.toml")).read_bytes()
THRESHOLDS = THRESHOLDS_PATH.read_bytes()
ESTIMATE = re.compile(r"^study \S+: \d+ of \d+ renders missing", re.M)


def _finite(tree) -> bool:
    if isinstance(tree, dict):
        return all(_finite(v) for v in tree.values())
    if isinstance(tree, list | tuple):
        return all(_finite(v) for v in tree)
    return not isinstance(tree, float) or math.isfinite(tree)


def _write(data: bytes, name: str) -> Path:
    folder = Path(tempfile.mkdtemp(prefix="fuzz-"))
    path = folder / name
    path.write_bytes(data)
    return path


def assert_names_key(err: str, path: Path) -> None:
    """The one line reads ``waterbench: error: FILE: KEY: message``."""
    assert re.search(re.escape(str(path)) + r": [^:\n]+: \S", err), err


@given(mutated(POOL))
def test_damaged_scene_files(data):
    path = _write(data, "scene.toml")
    try:
        code, _out, err = run_cli(["scene", "check", str(path)])
        FUZZ_TALLY["scene TOML (scene check)"][code] += 1
        if code == 0:
            assert _finite(to_dict(load_scene(path)))
        else:
            assert_clean_failure(code, err, [path])
            assert_names_key(err, path)
    finally:
        shutil.rmtree(path.parent, ignore_errors=True)


@given(mutated(SMOKE))
def test_damaged_study_files(data):
    path = _write(data, "study.toml")
    out = path.parent / "out"
    try:
        code, stdout, err = run_cli(["study", "run", str(path), "--out", str(out),
                                     "--dry-run", "--no-progress"])
        FUZZ_TALLY["study TOML (study run --dry-run)"][code] += 1
        if code == 0:
            assert ESTIMATE.search(stdout), stdout
            assert "nan" not in stdout.lower(), stdout
            assert not out.exists()  # a dry run writes nothing
        else:
            assert_clean_failure(code, err, [path])
            assert_names_key(err, path)
    finally:
        shutil.rmtree(path.parent, ignore_errors=True)


@given(mutated(THRESHOLDS))
def test_damaged_threshold_files(study_folder, data):
    path = _write(data, "thresholds.toml")
    try:
        code, stdout, err = run_cli(["study", "check", str(study_folder),
                                     "--thresholds", str(path)])
        FUZZ_TALLY["thresholds TOML (study check --thresholds)"][code] += 1
        if code in (0, 1):  # valid: the bounds hold (0) or some are crossed (1)
            assert re.search(r"^\d+ of \d+ bounds hold", stdout, re.M), stdout
            bounds = load_thresholds(path)
            assert all(math.isfinite(bound) for _kind, bound in bounds.bounds.values())
            assert math.isfinite(bounds.margin)
        else:
            assert_clean_failure(code, err, [path])
            assert_names_key(err, path)
    finally:
        shutil.rmtree(path.parent, ignore_errors=True)
