"""Two studies that share one render cache, run at once on one dask cluster of two worker
processes, make every render once between them and come to the same results; and a render
that fails on a dask worker leaves the rest of a study done and its failure recorded.

The renderers are synthetic and log each render they make
(``counting_renderers.synthetic_execute_render``); the executor, the cache and its render
claims are the real ones. Which worker makes which render is the scheduler's choice and is
not checked: what the system promises is that each is made once and nothing is left half
done.
"""

from __future__ import annotations

import functools
import threading
from collections import Counter

import pandas as pd
import pytest

from experiments.runs import executors
from experiments.study.plan import make_plan
from experiments.study.runner import run_study
from experiments.study.study_file import study_from_dict
from tests.experiments.counting_renderers import read_log, synthetic_execute_render
from tests.experiments.failure_checks import FAILING_STUDY, KNOWN, check_failed_run, failing_names
from tests.experiments.study_fixtures import STUDY, VARIANTS

KEYS = ["scene", "effect", "variant", "parameter", "value", "metric"]


@pytest.fixture(scope="module")
def scheduler():
    import cloudpickle
    from dask.distributed import Client, LocalCluster

    from tests.experiments import counting_renderers

    cloudpickle.register_pickle_by_value(counting_renderers)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as local, Client(local) as client:
        client.wait_for_workers(2)  # both workers registered before any study submits
        yield local.scheduler_address


def _use(monkeypatch, log, fail=(), seconds=0.0):
    monkeypatch.setattr(executors, "execute_render", functools.partial(
        synthetic_execute_render, log=str(log), fail=tuple(fail), seconds=seconds))


def test_two_studies_on_two_dask_workers_render_each_item_once(tmp_path, scheduler,
                                                                monkeypatch):
    log = tmp_path / "renders.log"
    _use(monkeypatch, log, seconds=0.3)  # long enough for both studies to ask for a render
    study = study_from_dict(dict(STUDY), "synthetic.toml", known_variants=VARIANTS)
    cache = tmp_path / "renders"
    summaries, errors = {}, []

    def run(name):
        try:
            summaries[name] = run_study(study, tmp_path / name, executor="dask",
                                        scheduler=scheduler, workers=2, cache_dir=cache,
                                        show_progress=False, variants=VARIANTS)
        except Exception as error:  # reported by the assertion below
            errors.append(error)

    threads = [threading.Thread(target=run, args=(name,)) for name in ("a", "b")]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=300)
    assert not errors, errors
    assert set(summaries) == {"a", "b"} and not any(s.failures for s in summaries.values())
    counts = Counter(name for name, _status in read_log(log))
    planned = {f"{s['renderer']}-{key}" for key, s in make_plan(study, VARIANTS).renders.items()}
    assert set(counts) == planned and max(counts.values()) == 1, counts
    a, b = (summaries[n].table.sort_values(KEYS).reset_index(drop=True)[KEYS + ["score"]]
            for n in ("a", "b"))
    assert len(a) == sum(len(e.metrics) for e in make_plan(study, VARIANTS).evaluations)
    pd.testing.assert_frame_equal(a, b)
    assert not list((cache / ".partial").iterdir())


def test_a_render_failing_on_a_dask_worker_leaves_the_rest_done(tmp_path, scheduler,
                                                                 monkeypatch):
    study = study_from_dict(FAILING_STUDY, "failing.toml", known_variants=KNOWN)
    plan = make_plan(study, KNOWN)
    log = tmp_path / "renders.log"
    _use(monkeypatch, log, failing_names(plan))
    out = tmp_path / "out"
    summary = run_study(study, out, executor="dask", scheduler=scheduler, workers=2,
                        show_progress=False, variants=KNOWN)
    check_failed_run(out, plan, log, summary)
