"""Mitsuba backend selection, libLLVM detection and the one-line exit-2 errors of the
reference CLI."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from realtime.errors import VariantError
from reference.backend import ENV_BACKEND, choose_backend, choose_libllvm, llvm_major
from reference.errors import BackendError, LLVMError

ROOT = Path(__file__).resolve().parents[2]
WATERBENCH = [sys.executable, "-m", "waterbench.cli"]


def touch(tmp_path, name):
    path = tmp_path / name
    path.write_bytes(b"")
    return str(path)


def test_llvm_major_reads_debian_names():
    assert llvm_major("/usr/lib/x86_64-linux-gnu/libLLVM-19.so") == 19
    assert llvm_major("/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1") == 19
    assert llvm_major("/usr/lib/x86_64-linux-gnu/libLLVM-14.0.6.so.1") == 14
    assert llvm_major("/usr/lib/libfoo.so") is None


def test_newest_usable_llvm_is_chosen(tmp_path):
    old = touch(tmp_path, "libLLVM-15.so")
    new = touch(tmp_path, "libLLVM-19.so")
    assert choose_libllvm([old, new]) == new
    assert choose_libllvm([new, old]) == new


def test_only_old_llvm_names_libllvm19(tmp_path):
    old = [touch(tmp_path, "libLLVM-14.so"), touch(tmp_path, "libLLVM-15.so")]
    with pytest.raises(LLVMError, match="libllvm19") as info:
        choose_libllvm(old)
    assert "14, 15" in str(info.value) and "\n" not in str(info.value)


def test_missing_llvm_names_libllvm19(tmp_path):
    with pytest.raises(LLVMError, match="libllvm19"):
        choose_libllvm([])
    with pytest.raises(LLVMError, match="does not exist"):
        choose_libllvm([], preset=str(tmp_path / "libLLVM-19.so"))
    with pytest.raises(LLVMError, match="LLVM 15, too old"):
        choose_libllvm([], preset=touch(tmp_path, "libLLVM-15.so"))


@pytest.mark.parametrize("name", ENV_BACKEND)
def test_unknown_backend_is_a_user_error(monkeypatch, name):
    for other in ENV_BACKEND:
        monkeypatch.delenv(other, raising=False)
    monkeypatch.setenv(name, "llvm_ad_spectral_fancy")
    with pytest.raises(BackendError, match="Mitsuba backend 'llvm_ad_spectral_fancy' is not "
                                           "supported") as info:
        choose_backend()
    assert not isinstance(info.value, VariantError)  # not the real-time technique's error
    with pytest.raises(BackendError, match="'nope'"):
        choose_backend("nope")


def test_backend_variable_wins_over_the_variant_spelling(monkeypatch):
    monkeypatch.setenv("WATERBENCH_MITSUBA_BACKEND", "scalar_rgb")
    monkeypatch.setenv("WATERBENCH_MITSUBA_VARIANT", "nope")
    assert choose_backend() == "scalar_rgb"


def run_cli(args, env_extra=None):
    env = {k: v for k, v in os.environ.items() if k not in ENV_BACKEND}
    env.update(env_extra or {})
    return subprocess.run(WATERBENCH + args, cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=120)


def test_too_old_llvm_exits_2_with_one_line(tmp_path):
    old = touch(tmp_path, "libLLVM-15.so")
    done = run_cli(["render", "reference", "--scene", "flat", "--out", str(tmp_path / "o"),
                    "--size", "8x8", "--quality", "preview"], {"DRJIT_LIBLLVM_PATH": old})
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "libllvm19" in lines[0] and "LLVM 15" in lines[0]
    missing = str(tmp_path / "gone" / "libLLVM-19.so")
    done = run_cli(["render", "reference", "--scene", "flat", "--out", str(tmp_path / "o")],
                   {"DRJIT_LIBLLVM_PATH": missing})
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2
    assert len(lines) == 1 and "does not exist" in lines[0] and "libllvm19" in lines[0]


def test_unknown_backend_exits_2_with_one_line(tmp_path):
    done = run_cli(["render", "reference", "--scene", "flat", "--out", str(tmp_path / "o"),
                    "--size", "8x8", "--quality", "preview"],
                   {"WATERBENCH_MITSUBA_BACKEND": "cuda_spectral"})
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Mitsuba backend 'cuda_spectral'" in lines[0]


def test_bad_scene_exits_2_with_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[camera]\nposition = [0, 1, 2]\ntarget = [0, 0, 0]\n[sun]\n"
                   "direction = [0, 1, 0]\n[water]\nior = -3.0\n")
    done = run_cli(["render", "reference", "--scene", str(bad), "--out", str(tmp_path / "o")])
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "water.ior" in lines[0]
    done = run_cli(["render", "reference", "--scene", "flat", "--out", str(tmp_path / "o"),
                    "--size", "12by12"])
    assert done.returncode == 2 and "--size" in done.stderr


@pytest.mark.mitsuba
def test_nan_in_an_output_exits_2_with_one_line(tmp_path, monkeypatch, capsys):
    from reference import render
    from waterbench.cli import main

    real_view = render.view_halves

    def poisoned(*args, **kwargs):
        halves = real_view(*args, **kwargs)
        halves[1][3, 2, 1] = np.nan
        return halves

    monkeypatch.setattr(render, "view_halves", poisoned)
    code = main(["render", "reference", "--scene", "flat", "--out", str(tmp_path / "o"),
                 "--size", "8x8", "--quality", "preview"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(err) == 1 and "final" in err[0] and "NaN" in err[0]
    assert not (tmp_path / "o" / "final.exr").exists()
