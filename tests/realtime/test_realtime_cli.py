"""`waterbench render realtime` and `waterbench bench realtime`: outputs, and one-line errors
with exit status 2 for a bad scene, a bad variant, a bad size and a missing GL context."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from scene.files import read_json
from scene.images import read_exr
from waterbench.cli import main

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.gl
def test_render_writes_the_directory(gl, tmp_path, capsys):
    out = tmp_path / "render"
    code = main(["render", "realtime", "--scene", "pool", "--out", str(out), "--size", "40x30",
                 "--time", "2.5", "--variant", "fresnel=schlick", "--variant", "shadows=pcf",
                 "--geometry", "tessellation", "--warm-frames", "2"])
    assert code == 0
    meta = read_json(out / "meta.json")
    assert meta["geometry"] == "tessellation" and meta["size"] == [40, 30]
    assert meta["variants"]["fresnel"] == "schlick" and meta["variants"]["shadows"] == "pcf"
    assert read_exr(out / "final.exr").shape == (30, 40, 3)
    assert len(meta["warm_frames_ms"]) == 2 and meta["cold_ms"] > 0 and meta["warm_ms"] > 0
    printed = capsys.readouterr().out
    assert "pool: 40x30 tessellation" in printed
    assert f"warm {meta['warm_ms']:.1f} ms" in printed
    assert f"cold {meta['cold_ms']:.1f} ms" in printed


@pytest.mark.gl
@pytest.mark.parametrize("args, words", [
    (["--scene", "no_such_scene"], "no such scene"),
    (["--scene", "pool", "--variant", "fresnel=bogus"], "unknown variant"),
    (["--scene", "pool", "--variant", "nonsense"], "EFFECT=NAME"),
    (["--scene", "pool", "--size", "12by3"], "--size"),
    (["--scene", "pool", "--geometry", "voxels"], "unknown geometry"),
])
def test_bad_input_exits_2_with_one_line(gl, tmp_path, capsys, args, words):
    code = main(["render", "realtime", "--out", str(tmp_path / "x"), *args])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and words in err, err


def test_bad_scene_file_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('[camera]\nposition = [0, 1, 2]\ntarget = "up"\n')
    code = main(["render", "realtime", "--scene", str(bad), "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "camera.target" in err


def test_missing_gl_context_exits_2_with_the_fix(tmp_path):
    env = dict(os.environ, __EGL_VENDOR_LIBRARY_FILENAMES=str(tmp_path / "none.json"),
               EGL_PLATFORM="surfaceless")
    result = subprocess.run(
        [sys.executable, "-m", "waterbench.cli", "render", "realtime", "--scene", "flat",
         "--out", str(tmp_path / "x"), "--size", "16x16"],
        capture_output=True, text=True, cwd=ROOT, env=env, timeout=120)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "OpenGL 4.5" in lines[0] and "libegl-mesa0" in lines[0]
    assert not (tmp_path / "x").exists()


@pytest.mark.gl
def test_bench_prints_medians(gl, capsys):
    code = main(["bench", "realtime", "--sizes", "32,48", "--levels", "2", "--level-size", "32",
                 "--repeats", "2", "--warmup", "0"])
    out = capsys.readouterr().out
    assert code == 0
    lines = [line for line in out.splitlines() if "total" in line]
    assert len(lines) == 3
    assert "grid" in lines[0] and "32^2" in lines[0] and "tessellation level  2" in lines[2]
    assert "final" in lines[0] and "caustic_map" in lines[0]


@pytest.mark.gl
def test_bench_times_a_preset_beside_the_seed(gl, capsys):
    code = main(["bench", "realtime", "--sizes", "32", "--levels", "", "--repeats", "1",
                 "--warmup", "0", "--preset", "best"])
    out = capsys.readouterr().out.splitlines()
    lines = [line for line in out if "total" in line]
    assert code == 0
    assert [line.split()[0] for line in lines] == ["seed", "best"]
    assert all("32^2" in line and "final" in line for line in lines)
    # and the ratio from frames drawn in turn, one pipeline per preset
    interleaved, = [line for line in out if line.startswith("interleaved")]
    ratio = re.search(r"best [\d.]+ ms \(([\d.]+)x seed\)", interleaved)
    assert "32^2" in interleaved and ratio and float(ratio.group(1)) > 0.0


def test_bench_refuses_an_unknown_preset(capsys):
    assert main(["bench", "realtime", "--sizes", "16", "--preset", "fastest"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "fastest" in err[0]


@pytest.mark.gl
def test_bench_times_a_preset_with_a_variant_changed(gl, capsys):
    code = main(["bench", "realtime", "--sizes", "32", "--levels", "", "--repeats", "1",
                 "--warmup", "0", "--preset", "best", "--variant",
                 "reflection=raymarch_fallback"])
    out = capsys.readouterr().out.splitlines()
    assert code == 0
    label = "best+reflection=raymarch_fallback"
    assert [line.split()[0] for line in out if "total" in line] == ["seed", label]
    interleaved, = [line for line in out if line.startswith("interleaved")]
    assert re.search(rf"{re.escape(label)} [\d.]+ ms \(([\d.]+)x seed\)", interleaved)


@pytest.mark.parametrize("extra, named", [
    (["--variant", "reflection=raymarch_fallback"], "--preset"),
    (["--preset", "best", "--variant", "reflection=mirror"], "mirror"),
    (["--preset", "best", "--variant", "reflection"], "EFFECT=NAME"),
])
def test_bench_refuses_a_variant_it_cannot_time(capsys, extra, named):
    assert main(["bench", "realtime", "--sizes", "16", *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and named in err[0]
