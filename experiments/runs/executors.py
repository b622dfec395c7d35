"""Where renders run: in this process, in local worker processes, or on dask.distributed.

Each executor runs ``experiments.runs.cache.execute_render(spec, cache_dir, threads)`` for a list of
render specs and reports each start and each result through callbacks, keeping at most as
many renders in flight as there are workers (so "running" is exact). A render that raises is
reported through ``on_failed`` and the others go on; without ``on_failed`` its error is raised.
Only a pool that broke (a worker process killed) stops the whole list. Every worker process
creates its own GL context and Mitsuba backend on its first render (the renderers cache them
per process). Worker processes are started with ``spawn``: nothing of this process's GL or
Dr.Jit state is inherited.

A real-time render on llvmpipe and a reference render on Dr.Jit's LLVM back end each use every
core, so the default is one worker; with N workers each is capped at cores / N threads.
With ``--scheduler ADDRESS`` the dask workers must see the cache directory (shared disk).

Example::

    >>> run_renders("local", specs, "results/x/renders", workers=2,
    ...             on_start=print, on_done=lambda key, meta: None)
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
from collections.abc import Callable

from experiments.runs.cache import execute_render
from scene.errors import UserError

EXECUTORS = ("local", "dask")


class ExecutorError(UserError):
    """An executor that cannot start (bad worker count, unreachable dask scheduler)."""


def default_workers() -> int:
    return 1


def threads_per_worker(workers: int) -> int | None:
    if workers <= 1:
        return None
    return max(1, (os.cpu_count() or 1) // workers)


def run_renders(kind: str, specs: list[dict], cache_dir, *, workers: int | None = None,
                scheduler: str | None = None, on_start: Callable[[str], None],
                on_done: Callable[[str, dict], None],
                on_failed: Callable[[str, Exception], None] | None = None) -> None:
    """Render every spec; ``workers = 0`` with ``kind = "local"`` renders in this process.
    ``on_failed(key, error)`` hears of each render that raised (the rest still render)."""
    workers = default_workers() if workers is None else workers
    if workers < 0:
        raise ExecutorError(f"--workers must be >= 0, got {workers}")
    if kind not in EXECUTORS:
        raise ExecutorError(f"unknown executor {kind!r} (known: {', '.join(EXECUTORS)})")
    if not specs:
        return
    cache_dir = str(cache_dir)
    if kind == "dask":
        _run_dask(specs, cache_dir, max(1, workers), scheduler, on_start, on_done, on_failed)
    elif workers == 0:
        for spec in specs:
            on_start(spec["key"])
            try:
                meta = execute_render(spec, cache_dir)
            except Exception as error:
                if on_failed is None:
                    raise
                on_failed(spec["key"], error)
                continue
            on_done(spec["key"], meta)
    else:
        context = multiprocessing.get_context("spawn")
        with cf.ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
            threads = threads_per_worker(workers)
            _bounded(specs, workers, lambda s: pool.submit(execute_render, s, cache_dir, threads),
                     cf.wait, on_start, on_done, on_failed)


def _bounded(specs, limit, submit, wait_first, on_start, on_done, on_failed) -> None:
    queue = list(specs)
    running = {}
    def top_up():
        while queue and len(running) < limit:
            spec = queue.pop(0)
            on_start(spec["key"])
            running[submit(spec)] = spec["key"]

    try:
        while queue or running:
            top_up()
            done = wait_first(list(running), return_when=cf.FIRST_COMPLETED).done
            finished = [(running.pop(future), future) for future in done]
            top_up()  # keep the workers busy while this process compares what is done
            for key, future in finished:
                try:
                    meta = future.result()
                except (cf.BrokenExecutor, cf.CancelledError):
                    raise  # the pool itself is gone: no single render to blame
                except Exception as error:
                    if on_failed is None:
                        raise
                    on_failed(key, error)
                    continue
                on_done(key, meta)
    finally:
        for future in running:
            future.cancel()


def _run_dask(specs, cache_dir, workers, scheduler, on_start, on_done, on_failed) -> None:
    from dask.distributed import Client, LocalCluster, wait

    cluster = None
    try:
        if scheduler:
            try:
                client = Client(scheduler, timeout="20s")
            except OSError as error:
                raise ExecutorError(f"cannot reach the dask scheduler {scheduler}: {error}") \
                    from None
        else:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None)
            client = Client(cluster)
        with client:
            slots = max(1, sum(client.nthreads().values()))
            threads = threads_per_worker(workers) if cluster is not None else None
            _bounded(specs, slots,
                     lambda s: client.submit(execute_render, s, cache_dir, threads, pure=False),
                     lambda futures, return_when: wait(futures, return_when=return_when),
                     on_start, on_done, on_failed)
    finally:
        if cluster is not None:
            cluster.close()
