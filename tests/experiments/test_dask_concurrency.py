"""Two dask workers never render the same item twice: two studies that share one render cache
run at once on one dask cluster of two worker processes, and every render is made once.

The workers' renderers are synthetic and log each render they make
(``counting_renderers.CountingRenderers``); the executor, the cache and its render claims are
the real ones.
"""

from __future__ import annotations

import threading
from collections import Counter

import pandas as pd
import pytest
from study_fixtures import STUDY, VARIANTS

from experiments.plan import make_plan
from experiments.runner import run_study
from experiments.study import study_from_dict

KEYS = ["scene", "effect", "variant", "parameter", "value", "metric"]


@pytest.fixture
def cluster(tmp_path):
    import cloudpickle
    import counting_renderers
    from dask.distributed import Client, LocalCluster

    cloudpickle.register_pickle_by_value(counting_renderers)
    log = tmp_path / "renders.log"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as local, Client(local) as client:
        client.wait_for_workers(2)  # a worker not yet registered would get no render
        client.register_plugin(counting_renderers.CountingRenderers(str(log)))
        yield local.scheduler_address, log


def test_two_studies_on_two_dask_workers_render_each_item_once(tmp_path, cluster):
    address, log = cluster
    study = study_from_dict(dict(STUDY), "synthetic.toml", known_variants=VARIANTS)
    cache = tmp_path / "renders"
    summaries, errors = {}, []

    def run(name):
        try:
            summaries[name] = run_study(study, tmp_path / name, executor="dask",
                                        scheduler=address, workers=2, cache_dir=cache,
                                        show_progress=False, variants=VARIANTS)
        except Exception as error:  # reported by the assertion below
            errors.append(error)

    threads = [threading.Thread(target=run, args=(name,)) for name in ("a", "b")]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=300)
    assert not errors, errors
    made = [line.split() for line in log.read_text().splitlines()]
    counts = Counter(key for key, *_ in made)
    planned = {f"{s['renderer']}-{key}" for key, s in make_plan(study, VARIANTS).renders.items()}
    assert set(counts) == planned and max(counts.values()) == 1, counts
    assert len({pid for _key, pid, *_ in made}) == 2, "both workers should have rendered"
    a, b = (summaries[n].table.sort_values(KEYS).reset_index(drop=True)[KEYS + ["score"]]
            for n in ("a", "b"))
    pd.testing.assert_frame_equal(a, b)
    assert not list((cache / ".partial").iterdir())
