"""Damaged render directories given to ``compare``, and damaged study folders given to
``study check`` and ``study figures``, through the command line (``waterbench.cli.main`` in
this process): exit 2 and one line naming the file (and the channel or key where one is
wrong); never a traceback or a NaN score.

Damages: truncated, garbage, bit-flipped or empty EXRs, a header without pixels, a 1x1 image
among 48x40 ones, missing, extra and foreign channels, NaN and infinite pixels; a
``meta.json`` that is truncated, not JSON, not an object, or whose recorded scene has a wrong
type, an unknown key, a NaN or a value other than the ``--set`` asked for; a results table or
``study.json`` truncated, garbage or empty; a buffer of a cached render the figures read.

``pytest -m generated tests/fuzz`` runs 1,000 inputs per kind, ``make test`` 25 (see
tests/conftest.py).
"""

from __future__ import annotations

import json
import shutil
import tempfile
from pathlib import Path

import numpy as np
import OpenEXR
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from experiments.measure.effects import EFFECTS
from tests.experiments.study_fixtures import synthetic_buffers
from tests.fuzz.mutations import assert_clean_failure, run_cli
from tests.fuzz.tally import FUZZ_TALLY

pytestmark = pytest.mark.generated

STEMS = sorted(synthetic_buffers())
HEADER = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
SET = "water.level=0.0"  # the pool's own value: a pristine meta.json passes the check


def _exr(path, channels):
    with OpenEXR.File(dict(HEADER), channels) as exr:  # File() fills in the header it gets
        exr.write(str(path))


def damage(path: Path, kind: str, n: int) -> str:
    """Damage one EXR; returns what the error must name besides the file."""
    data = path.read_bytes()
    image = np.ones((6, 7), np.float32)
    if kind == "truncate":
        path.write_bytes(data[:n % len(data)])
    elif kind == "garbage":
        path.write_bytes(np.random.default_rng(n).bytes(n % 3000))
    elif kind == "flip_bytes":
        raw = bytearray(data)
        for i in range(1 + n % 8):
            raw[(n * 7919 + i * 104729) % len(raw)] ^= 0xFF
        path.write_bytes(bytes(raw))
        return ""
    elif kind == "extra_channel":
        _exr(path, {"RGB": np.ones((6, 7, 3), np.float32), "Z": image})
        return "channel"
    elif kind == "missing_channel":
        _exr(path, {"R": image, "G": image})
        return "channel"
    elif kind == "foreign_channel":
        _exr(path, {"depth": image})
        return "channel"
    elif kind == "nan":
        values = np.full((6, 7), [np.nan, np.inf, -np.inf][n % 3], np.float32)
        _exr(path, {"Y": values})
        return "channel"
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "zero_sized":
        path.write_bytes(data[:8])  # magic and version, no header: no pixels at all
    elif kind == "one_pixel":  # a readable buffer of another size than the others
        _exr(path, {"Y": np.ones((1, 1), np.float32)})
    return ""


def damage_meta(path: Path, kind: str, n: int) -> str:
    """Damage a render's ``meta.json``; returns the key the error must name ("" for any)."""
    data = path.read_bytes()
    meta = json.loads(data)
    scene = meta["resolved_scene"]
    if kind == "truncate":
        path.write_bytes(data[:n % len(data)])
        return ""
    if kind == "garbage":
        path.write_bytes(np.random.default_rng(n).bytes(1 + n % 2000))
        return ""
    if kind == "not_an_object":
        path.write_text("[1, 2, 3]")
        return ""
    if kind == "no_scene":
        del meta["resolved_scene"]
        key = "resolved_scene"
    elif kind == "wrong_type":
        scene["camera"]["fov_deg"] = ["wide", "text", None, {}][n % 4]
        key = "camera.fov_deg"
    elif kind == "unknown_key":
        scene["water"]["bogus"] = n
        key = "water.bogus"
    elif kind == "nan":  # json writes the token NaN, which Python's reader accepts
        scene["sun"]["irradiance"] = [float("nan"), float("inf"), -float("inf")][n % 3:] + \
            [1.0] * (n % 3)
        key = "sun.irradiance"
    else:  # other_value: a valid scene, but not rendered with the --set asked for
        scene["water"]["level"] = 0.01 + (n % 10) * 0.01
        key = "water.level"
    path.write_text(json.dumps(meta))
    return key


KINDS = ["truncate", "garbage", "flip_bytes", "extra_channel", "missing_channel",
         "foreign_channel", "nan", "empty", "zero_sized", "one_pixel"]
META_KINDS = ["truncate", "garbage", "not_an_object", "no_scene", "wrong_type", "unknown_key",
              "nan", "other_value"]


@given(kind=st.sampled_from(KINDS + [f"meta:{k}" for k in META_KINDS]),
       stem=st.sampled_from(STEMS), side=st.sampled_from(["rt", "ref"]),
       n=st.integers(0, 100_000))
def test_damaged_render_dirs_given_to_compare(pristine_dirs, kind, stem, side, n):
    work = Path(tempfile.mkdtemp(prefix="fuzz-dirs-"))
    try:
        for name in ("rt", "ref"):
            shutil.copytree(pristine_dirs / name, work / name)
        if kind.startswith("meta:"):
            target = work / side / "meta.json"
            must_name = damage_meta(target, kind[5:], n)
        else:
            target = work / side / f"{stem}.exr"
            must_name = damage(target, kind, n)
        code, out, err = run_cli(["compare", str(work / "rt"), str(work / "ref"), "--json",
                                  "--set", SET])
        FUZZ_TALLY["render dirs (compare)"][code] += 1
        if code == 0:  # flipped bytes inside compressed data can still decode
            assert kind == "flip_bytes", (kind, out)
            scores = json.loads(out)["scores"]
            assert scores and all(r["score"] is not None for r in scores), out  # null: a NaN
            return
        names = [target, work / side] + ([work / "rt", work / "ref"] if kind == "one_pixel"
                                         else [])
        assert_clean_failure(code, err, names)
        if must_name:
            assert must_name in err, err
        elif not kind.startswith("meta:") and kind in ("extra_channel", "missing_channel",
                                                        "foreign_channel", "nan"):
            assert "channel" in err, err
    finally:
        shutil.rmtree(work, ignore_errors=True)


FOLDER_FILES = ["results.parquet", "study.json", "a render buffer"]


def _first_crop_buffer(out: Path) -> Path:
    """A buffer the figures read first: the first effect's buffer in the seed baseline's
    real-time render (``experiments.report.figures.crops_figure``)."""
    table = pd.read_parquet(out / "results.parquet")
    effect = next(e for e in EFFECTS if e in set(table.effect))
    row = table[(table.effect == effect) & (table.variant == "seed")
                & (table.parameter == "")].iloc[0]
    return out / "renders" / f"realtime-{row.realtime_hash}" / f"{EFFECTS[effect].buffer}.exr"


@pytest.mark.parametrize("command", ["check", "figures"])
@given(name=st.sampled_from(FOLDER_FILES), kind=st.sampled_from(["truncate", "garbage",
                                                                 "empty", "json_list"]),
       n=st.integers(0, 100_000))
def test_damaged_study_folders(study_folder, command, name, kind, n):
    if command == "check" and name != "results.parquet":
        name = "results.parquet"  # `study check` reads only the results
    work = Path(tempfile.mkdtemp(prefix="fuzz-study-")) / "out"
    try:
        shutil.copytree(study_folder, work)
        info = json.loads((work / "study.json").read_text())
        info["cache_dir"] = str(work / "renders")  # the copy's own cached renders
        (work / "study.json").write_text(json.dumps(info))
        target = _first_crop_buffer(work) if name == "a render buffer" else work / name
        data = target.read_bytes()
        if kind == "truncate":
            target.write_bytes(data[:n % len(data)])
        elif kind == "garbage":
            target.write_bytes(np.random.default_rng(n).bytes(1 + n % 2000))
        elif kind == "empty":
            target.write_bytes(b"")
        else:
            target.write_bytes(b"[1, 2, 3]")
        code, _out, err = run_cli(["study", command, str(work)])
        FUZZ_TALLY[f"study folder (study {command})"][code] += 1
        assert_clean_failure(code, err, [target])
    finally:
        shutil.rmtree(work.parent, ignore_errors=True)
