"""Run ``waterbench study run`` (and ``study figures``) with synthetic renderers that write
their buffers one file at a time, so that a SIGKILL lands mid-render, mid-rows or
mid-figures. Each render started is appended to LOG. Used by test_kill_resume.py.

The driver imports the harness once, then serves runs: for each line read on stdin, a JSON
list ``[STUDY, OUT, LOG, FIGURES]`` (FIGURES: also run ``study figures``), it forks a child
process that runs the study commands (a real process, which the test kills with SIGKILL),
prints the child's pid, waits for it and prints ``exit N`` (N negative: the signal that ended
it). The child's output goes to /dev/null, its tracebacks to the driver's stderr::

    echo '["study.toml", "out", "renders.log", true]' | python kill_driver.py
"""

from __future__ import annotations

import json
import os
import sys
import time
import traceback
import zlib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the repository root
LOG = ""  # set in each child before its run
# imported lazily by the study commands: loaded here once so that each run starts at once
PRELOADED = ("pandas", "pyarrow.parquet", "scipy.stats", "skimage.metrics", "colour",
             "flip_evaluator", "matplotlib.pyplot")


def _fake(renderer):
    from scene.files import write_json
    from scene.images import write_exr
    from tests.experiments.study_fixtures import synthetic_buffers

    def render(scene, work, size=None, **options):
        work = Path(work)
        key = work.name.split(".")[0]
        with open(LOG, "a") as log:
            log.write(key + "\n")
        seed = options.get("seed", 0) if renderer == "reference" else zlib.crc32(key.encode())
        buffers = (synthetic_buffers(noise=0.002 * seed, seed=seed) if renderer == "reference"
                   else synthetic_buffers(offset=0.05, noise=0.01, seed=seed % 1000))
        for stem, image in buffers.items():
            write_exr(work / f"{stem}.exr", image)
            time.sleep(0.01)
        meta = {"renderer": renderer, "scene": scene.name, "size": list(size),
                "total_ms": 10.0, "warm_ms": 10.0, "cold_ms": 100.0}
        write_json(work / "meta.json", meta)
        return meta

    return render


def _prepare():
    import importlib

    import matplotlib

    matplotlib.use("Agg")
    for name in PRELOADED:
        importlib.import_module(name)
    import realtime
    import reference
    from experiments.runs import cache

    realtime.render_realtime = _fake("realtime")
    reference.render_reference = _fake("reference")
    cache.code_version = lambda renderer: "fixed"  # the keys must not follow source edits


def _study(study: str, out: str, figures: bool) -> int:
    from waterbench.cli import main

    code = main(["study", "run", study, "--out", out, "--workers", "0", "--no-progress"])
    if code == 0 and figures:
        code = main(["study", "figures", out])
    return code


def _child(study: str, out: str, figures: bool) -> None:
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        code = _study(study, out, figures)
    except BaseException:  # shown on the driver's stderr; the test sees the exit status
        traceback.print_exc()
        code = 1
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    _prepare()
    from waterbench.cli import main  # noqa: F401  (imported before the first fork)

    for line in sys.stdin:
        study, out, LOG, figures = json.loads(line)
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            _child(study, out, figures)
        print(pid, flush=True)
        _, status = os.waitpid(pid, 0)
        print(f"exit {os.waitstatus_to_exitcode(status)}", flush=True)
