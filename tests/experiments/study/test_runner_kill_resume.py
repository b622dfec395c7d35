"""A study killed with SIGKILL at random points resumes to the results of an uninterrupted
run: no duplicate rows, no leftover temporary files, nothing recomputed that was complete.

Each run is a process that ``kill_driver.py`` forks once the harness is imported, so that a
kill lands in the study's work rather than in the interpreter's start. The default suite kills
a one-effect study (two variants, both renderers, rows and a figure) three times: the first
kill lands as a randomly chosen render starts, the others at random times in a window that
shrinks as less work is left. ``-m slow`` kills the whole synthetic study 20 times."""

from __future__ import annotations

import contextlib
import json
import os
import queue
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pandas as pd
import pytest
import tomli_w

from experiments.runs.cache import damage
from tests.experiments.study_fixtures import STUDY

DRIVER = Path(__file__).resolve().parent.parent / "kill_driver.py"
ROOT = Path(__file__).resolve().parent.parent.parent
KEYS = ["scene", "effect", "variant", "parameter", "value", "metric"]
# one effect, two variants: two real-time renders, the two reference seeds, one figure
SMALL = {**STUDY, "size": [24, 24], "effects": ["fresnel"],
         "variants": {"fresnel": ["seed", "schlick"]}, "sweeps": []}
RUN_TIMEOUT = 300


class Driver:
    """``kill_driver.py`` serving runs: ``start`` forks one (its pid), ``wait`` gives its exit
    status (negative: the signal that ended it) or None if it still runs after ``timeout``."""

    def __init__(self, errors: Path):
        self.errors = errors
        with open(errors, "w") as stderr:
            self.process = subprocess.Popen([sys.executable, str(DRIVER)], cwd=ROOT, text=True,
                                            stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                            stderr=stderr)
        self.lines: queue.Queue = queue.Queue()
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()
        self.pid, self.running = 0, False

    def _read(self):
        for line in self.process.stdout:
            self.lines.put(line.strip())
        self.lines.put(None)

    def _next(self, timeout: float) -> str:
        line = self.lines.get(timeout=timeout)
        assert line is not None, f"the driver ended:\n{self.errors.read_text()}"
        return line

    def start(self, study: Path, out: Path, log: Path) -> None:
        self.process.stdin.write(json.dumps([str(study), str(out), str(log), True]) + "\n")
        self.process.stdin.flush()
        self.pid, self.running = int(self._next(RUN_TIMEOUT)), True

    def wait(self, timeout: float) -> int | None:
        try:
            line = self._next(timeout)
        except queue.Empty:
            return None
        self.running = False
        return int(line.removeprefix("exit "))

    def kill(self) -> bool:
        """SIGKILL the run; True if the signal ended it (False: it had ended already)."""
        try:
            os.kill(self.pid, signal.SIGKILL)
        except ProcessLookupError:  # ended and reaped: its exit status is on its way
            pass
        code = self.wait(60)
        assert code in (0, -signal.SIGKILL), f"exit {code}:\n{self.errors.read_text()}"
        return code == -signal.SIGKILL

    def close(self):
        if self.running:  # a failed check left a run going: end it with the driver
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pid, signal.SIGKILL)
        self.process.stdin.close()
        self.process.wait(timeout=60)
        self.reader.join(timeout=60)
        self.process.stdout.close()


def _table(out):
    table = pd.read_parquet(out / "results.parquet")
    return table[KEYS + ["score", "noise_floor"]].sort_values(KEYS).reset_index(drop=True)


def _complete(out):
    renders = out / "renders"
    done = {p.name for p in renders.glob("*-*") if damage(p) is None} if renders.is_dir() \
        else set()
    rows = {p.name: p.stat().st_mtime_ns for p in (out / "rows").glob("*.json")} \
        if (out / "rows").is_dir() else {}
    return done, rows


def _log_lines(log) -> list[str]:
    return log.read_text().splitlines() if log.exists() else []


def _kill_at_a_render(driver, log, before: int, render: int) -> bool:
    """Kill the run as soon as it has started its ``render``-th render (counted in the log
    from line ``before``); False if it ended first."""
    deadline = time.monotonic() + RUN_TIMEOUT
    while len(_log_lines(log)) - before < render:
        code = driver.wait(0.005)
        if code is not None:
            assert code == 0, f"exit {code}:\n{driver.errors.read_text()}"
            return False
        assert time.monotonic() < deadline, "the study started no render"
    return driver.kill()


def _kill_after(driver, seconds: float) -> bool:
    """Kill the run after ``seconds`` unless it has ended by then; True if it was killed."""
    code = driver.wait(seconds)
    if code is None:
        return driver.kill()
    assert code == 0, f"exit {code}:\n{driver.errors.read_text()}"
    return False


def _kill_and_resume(tmp_path, data: dict, kills: int) -> int:
    """Kill a run of ``data`` ``kills`` times, resume it, compare with a clean run; returns
    how many kills landed before their run ended."""
    study = tmp_path / "study.toml"
    study.write_text(tomli_w.dumps(data))
    driver = Driver(tmp_path / "driver.err")
    try:
        return _kill_and_resume_with(driver, tmp_path, study, kills)
    finally:
        driver.close()


def _kill_and_resume_with(driver, tmp_path, study, kills: int) -> int:
    clean = tmp_path / "clean"
    driver.start(study, clean, tmp_path / "clean.log")
    started = time.perf_counter()
    assert driver.wait(RUN_TIMEOUT) == 0, driver.errors.read_text()
    duration = time.perf_counter() - started
    expected = _table(clean)
    renders = len(_log_lines(tmp_path / "clean.log"))

    out, log = tmp_path / "killed", tmp_path / "killed.log"
    rng = random.Random(12)
    landed = 0
    for attempt in range(kills):
        done, rows = _complete(out)
        before = len(_log_lines(log))
        driver.start(study, out, log)
        if attempt == 0:  # nothing is cached yet: this run makes every render
            killed = _kill_at_a_render(driver, log, before, rng.randint(1, renders))
            assert killed, "the first run ended before its kill"
        else:  # a random time in a window that shrinks as less work is left
            killed = _kill_after(driver, rng.uniform(0.0, duration) * (kills - attempt) / kills)
        landed += killed
        assert not set(_log_lines(log)[before:]) & done, "a complete render was made again"
        assert all((out / "rows" / name).stat().st_mtime_ns == stamp
                   for name, stamp in rows.items()), "complete rows were rewritten"
    done, rows = _complete(out)
    before = len(_log_lines(log))
    driver.start(study, out, log)
    assert driver.wait(RUN_TIMEOUT) == 0, driver.errors.read_text()
    assert not set(_log_lines(log)[before:]) & done
    table = _table(out)
    assert not table.duplicated(KEYS).any()
    pd.testing.assert_frame_equal(table, expected)
    leftovers = [p for p in out.rglob("*") if p.name.endswith((".part", ".new"))
                 or ".stale." in p.name or ".damaged." in p.name]
    assert not leftovers and not list((out / "renders" / ".partial").iterdir())
    assert not (out / ".lock").exists()
    assert (out / "figures" / "summary.md").is_file()
    return landed


def test_killed_study_resumes_to_the_same_results(tmp_path):
    _kill_and_resume(tmp_path, SMALL, kills=3)  # the first kill always lands


@pytest.mark.slow
def test_killed_study_resumes_after_20_kills(tmp_path):
    landed = _kill_and_resume(tmp_path, {**STUDY, "size": [32, 32]}, kills=20)
    print(f"kills that landed before their run ended: {landed} of 20")
