"""Synthetic renderers that log every render they make (``KEY PID START END made|failed`` to a
log file) and fail for the renders a test chooses, so that a test can count how often each
item was rendered across worker processes and what a failed render leaves behind.

``synthetic_execute_render`` is ``experiments.runs.cache.execute_render`` (the real cache, its
render claims and its error handling) with both renderers swapped for these ones for the
duration of the call. Bound with ``functools.partial`` it pickles, so it runs the same in this
process (``--workers 0``), in a spawned local worker and on a dask worker: a test puts it in
place of ``experiments.runs.executors.execute_render``. Used by test_dask_concurrency.py and
test_study_failures.py.

Example::

    run = functools.partial(synthetic_execute_render, log="/tmp/renders.log",
                            fail=("realtime-<key>",))
    monkeypatch.setattr(executors, "execute_render", run)
"""

from __future__ import annotations

import time
import zlib
from pathlib import Path

FAILURE = "output final has 138 NaN or infinite values"  # what a failing render raises


def counting_renderer(renderer: str, log: str, seconds: float, fail=(), interrupt=()):
    """A renderer that writes synthetic buffers after ``seconds`` and logs itself; a render
    whose name (``<renderer>-<key>``) is in ``fail`` raises a ``UserError`` instead, one in
    ``interrupt`` a ``KeyboardInterrupt`` (Ctrl-C during that render)."""

    def render(scene, work, size=None, **options):
        import os

        from scene.errors import UserError
        from scene.images import write_exr
        from tests.experiments.study_fixtures import synthetic_buffers

        work = Path(work)
        key = work.name.split(".")[0]
        start = time.time()
        time.sleep(seconds)  # long enough for another worker to ask for the same render
        failing = key in fail
        with open(log, "a") as out:
            out.write(f"{key} {os.getpid()} {start} {time.time()} "
                      f"{'failed' if failing else 'made'}\n")
        if failing:
            raise UserError(f"{renderer} {FAILURE}")
        if key in interrupt:
            raise KeyboardInterrupt
        seed = options.get("seed", 0) if renderer == "reference" else zlib.crc32(key.encode())
        buffers = (synthetic_buffers(noise=0.002 * seed, seed=seed) if renderer == "reference"
                   else synthetic_buffers(offset=0.05, noise=0.01, seed=seed % 1000))
        for stem, image in buffers.items():
            write_exr(work / f"{stem}.exr", image)
        return {"renderer": renderer, "scene": scene.name, "size": list(size),
                "total_ms": 1000.0 * seconds, "warm_ms": 1.0, "cold_ms": 10.0}

    return render


def synthetic_execute_render(spec: dict, cache_dir: str, threads: int | None = None, *,
                             log: str, fail=(), interrupt=(), seconds: float = 0.0) -> dict:
    """``experiments.runs.cache.execute_render`` with the counting renderers in place."""
    import realtime
    import reference
    from experiments.runs import cache

    saved = realtime.render_realtime, reference.render_reference
    realtime.render_realtime = counting_renderer("realtime", log, seconds, fail, interrupt)
    reference.render_reference = counting_renderer("reference", log, seconds, fail, interrupt)
    try:
        return cache.execute_render(spec, cache_dir, threads)
    finally:
        realtime.render_realtime, reference.render_reference = saved


def read_log(log) -> list[tuple[str, str]]:
    """(render name, made | failed) of every render logged, in order."""
    path = Path(log)
    lines = path.read_text().splitlines() if path.is_file() else []
    return [(fields[0], fields[-1]) for fields in (line.split() for line in lines)]
