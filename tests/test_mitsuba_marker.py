"""A test marked ``mitsuba`` is skipped, with the one-line reason, where Mitsuba cannot run the
reference (``tests/conftest.py``), instead of failing."""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MARKED = ("tests/reference/test_reference_render.py::"
          "test_each_half_asks_the_stratified_sampler_for_a_count_it_takes_whole")


def run_marked(env_extra: dict) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items()
           if k not in ("WATERBENCH_MITSUBA_BACKEND", "WATERBENCH_MITSUBA_VARIANT")}
    env.update(env_extra)
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider",
                           MARKED], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=120)


def test_a_mitsuba_test_skips_with_the_reason_where_no_backend_runs(tmp_path):
    old_llvm = tmp_path / "libLLVM-15.so"
    old_llvm.write_bytes(b"")
    for env, reason in [({"WATERBENCH_MITSUBA_BACKEND": "scalar_rgb"}, "vectorised"),
                        ({"DRJIT_LIBLLVM_PATH": str(old_llvm)}, "LLVM 15, too old")]:
        done = run_marked(env)
        assert done.returncode == 0, done.stdout + done.stderr
        skips = [line for line in done.stdout.splitlines() if line.startswith("SKIPPED")]
        assert len(skips) == 1 and "Mitsuba cannot run here" in skips[0], done.stdout
        assert reason in skips[0] and "1 skipped" in done.stdout, done.stdout
