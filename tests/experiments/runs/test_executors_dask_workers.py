"""A small population study through a dask cluster as a real one is started: a scheduler and
two workers, each a ``dask`` command-line process of its own, which know the harness only
because they run in its environment. The study is submitted with ``--executor dask
--scheduler ADDRESS`` semantics (``run_study(executor="dask", scheduler=...)``); every planned
render is made once, on the workers, and the results equal a local run's.

The renderers are synthetic (``counting_renderers.synthetic_execute_render``, sent to the
workers by value); the executor, the cache and its claims are the real ones.
"""

from __future__ import annotations

import functools
import json
import os
import shutil
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pandas as pd
import pytest

from experiments.runs import executors
from experiments.study.plan import make_plan
from experiments.study.runner import run_study
from experiments.study.study_file import study_from_dict
from tests.experiments.counting_renderers import read_log, synthetic_execute_render
from tests.experiments.study_fixtures import STUDY, VARIANTS

ROOT = Path(__file__).resolve().parents[3]
KEYS = ["scene", "effect", "variant", "parameter", "value", "metric"]
POPULATION = {**STUDY, "name": "tiny-population", "scenes": [], "effects": ["fresnel", "shadows"],
              "variants": {"fresnel": ["seed", "exact"]}, "sweeps": [],
              "population": {"count": 3, "seed": 5, "base": "pool",
                             "ranges": {"sun.elevation_deg": [20.0, 70.0],
                                        "water.waves.0.amplitude": [0.0, 0.04]}}}
START_S = 60  # a cold interpreter importing dask on a busy 2-core machine


def _dask_command() -> list[str]:
    found = shutil.which("dask") or str(Path(sys.executable).parent / "dask")
    return [found]


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A scheduler and two one-thread workers, each its own ``dask`` process."""
    folder = tmp_path_factory.mktemp("cluster")
    address_file = folder / "scheduler.json"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    logs = [open(folder / f"{name}.log", "w") for name in ("scheduler", "worker-a", "worker-b")]
    processes = [subprocess.Popen(
        [*_dask_command(), "scheduler", "--scheduler-file", str(address_file), "--port", "0",
         "--no-dashboard"], cwd=ROOT, env=env, stdout=logs[0], stderr=subprocess.STDOUT)]
    try:
        deadline = time.monotonic() + START_S
        while not address_file.is_file() and time.monotonic() < deadline:
            time.sleep(0.2)
        assert address_file.is_file(), (folder / "scheduler.log").read_text()
        address = json.loads(address_file.read_text())["address"]
        for log in logs[1:]:
            processes.append(subprocess.Popen(
                [*_dask_command(), "worker", address, "--nworkers", "1", "--nthreads", "1",
                 "--no-dashboard"], cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT))
        import cloudpickle
        from dask.distributed import Client

        from tests.experiments import counting_renderers

        cloudpickle.register_pickle_by_value(counting_renderers)
        with Client(address, timeout=START_S) as client:
            client.wait_for_workers(2, timeout=START_S)
            workers = {w["id"] for w in client.scheduler_info()["workers"].values()}
            yield address, workers
    finally:
        for process in reversed(processes):
            process.terminate()
        for process in processes:
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
        for log in logs:
            log.close()


@pytest.mark.slow  # three dask processes start, each importing dask and the harness
def test_a_population_runs_on_two_dask_worker_processes(tmp_path, cluster, monkeypatch):
    address, workers = cluster
    assert len(workers) == 2
    log = tmp_path / "renders.log"
    monkeypatch.setattr(executors, "execute_render", functools.partial(
        synthetic_execute_render, log=str(log), fail=(), seconds=0.0))
    study = study_from_dict(dict(POPULATION), "tiny-population.toml", known_variants=VARIANTS)
    assert len(study.scenes) == 3
    summary = run_study(study, tmp_path / "dask", executor="dask", scheduler=address, workers=2,
                        cache_dir=tmp_path / "renders", show_progress=False, variants=VARIANTS)
    assert not summary.failures
    planned = {f"{s['renderer']}-{key}" for key, s in make_plan(study, VARIANTS).renders.items()}
    made = Counter(name for name, _status in read_log(log))
    assert set(made) == planned and max(made.values()) == 1, made
    assert (tmp_path / "dask" / "population" / "design.csv").is_file()

    local = run_study(study, tmp_path / "local", executor="local", workers=0,
                      cache_dir=tmp_path / "renders-local", show_progress=False,
                      variants=VARIANTS)
    on_dask, here = (s.table.sort_values(KEYS).reset_index(drop=True)[KEYS + ["score"]]
                     for s in (summary, local))
    pd.testing.assert_frame_equal(on_dask, here)
