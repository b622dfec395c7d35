"""`waterbench bench study [STUDY] --out DIR`: how long a user waits for a study whose renders
are all cached, and the estimate for the paper study.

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

import statistics
import subprocess
import sys
import time
from pathlib import Path

import typer

from scene.errors import UserError


class BenchStudyError(UserError):
    """A study command the benchmark ran failed."""


def _waterbench(*args: str, quiet: bool) -> float:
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
        run = _waterbench("study", "run", study, "--out", str(out), "--no-progress", quiet=True)
        figures = _waterbench("study", "figures", str(out), quiet=True)
        totals.append(run + figures)
    return totals


def register(bench: typer.Typer) -> None:
    @bench.command("study")
    def bench_study(
        study: str = typer.Argument("default", help="a shipped study's name or a study file"),
        out: Path = typer.Option(Path("results/default"), "--out", help="the study's folder"),
        repeats: int = typer.Option(3, "--repeats", min=1, help="timed fully cached passes"),
        paper_cache: Path = typer.Option(None, "--paper-cache",
                                         help="render cache the paper estimate is made from "
                                              "(default OUT/renders)"),
    ) -> None:
        """Time a fully cached study (run and figures, as `make study` runs them)."""
        from experiments.study.runner import known_variants
        from experiments.study.study_file import load_study

        load_study(study, known_variants())  # a bad study file: its one line, before any work
        typer.echo(f"filling the cache of {out} where renders are missing:")
        fill = _waterbench("study", "run", study, "--out", str(out), "--no-progress",
                           quiet=False)
        fill += _waterbench("study", "figures", str(out), quiet=True)
        totals = cached_study_seconds(study, out, repeats)
        typer.echo(f"study {study}, first pass (cache filled where needed) {fill:.1f} s; "
                   f"fully cached: {statistics.median(totals):.1f} s median of {repeats} "
                   f"(study run + study figures, fresh processes: "
                   f"{', '.join(f'{t:.1f}' for t in totals)} s)")
        cache = paper_cache if paper_cache is not None else out / "renders"
        typer.echo("paper study, estimated from the renders cached in "
                   f"{cache}:")
        _waterbench("study", "run", "paper", "--out", str(out.parent / "paper-estimate"),
                    "--cache", str(cache), "--dry-run", quiet=False)
