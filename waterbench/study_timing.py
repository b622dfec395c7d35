"""How long a user waits for a study whose renders are all cached (``waterbench bench study``).

It runs ``waterbench study run STUDY --out DIR`` and ``waterbench study figures DIR`` as the user
does (``make study``), each in a fresh process, so that the times include the interpreter's start
and every import. A first pass fills the cache where renders are missing (it can take minutes;
the line before it says how many and about how long); then ``--repeats`` timed passes run with
every render, comparison and figure cached. Last, ``study run paper --dry-run`` prints the
paper study's estimate from the renders cached in ``--paper-cache`` (default: DIR's cache).

Example::

    waterbench bench study default --out results/default --repeats 3
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

from scene.errors import UserError


class BenchStudyError(UserError):
    """A study command the benchmark ran failed."""


def waterbench_seconds(*args: str, quiet: bool) -> float:
    """Run one ``waterbench`` command in a new process; its wall time in seconds."""
    command = [sys.executable, "-m", "waterbench.cli", *args]
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=quiet, text=True)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        detail = (done.stderr or "").strip().splitlines()[-1:] if quiet else []
        raise BenchStudyError(f"`waterbench {' '.join(args)}` exited {done.returncode}"
                              + (f": {detail[0]}" if detail else ""))
    return seconds


def cached_study_seconds(study: str, out: Path, repeats: int) -> list[float]:
    """Wall seconds of ``study run`` plus ``study figures`` per timed pass (cache full)."""
    totals = []
    for _ in range(repeats):
        run = waterbench_seconds("study", "run", study, "--out", str(out), "--no-progress",
                                 quiet=True)
        figures = waterbench_seconds("study", "figures", str(out), quiet=True)
        totals.append(run + figures)
    return totals
