"""A dask worker plugin that swaps both renderers for synthetic ones which log every render
they make (``KEY PID START END`` to a counter file), so that a test can count how often each
item was rendered across worker processes. Used by test_dask_concurrency.py.

Example::

    client.register_plugin(CountingRenderers("/tmp/renders.log", seconds=0.3))
"""

from __future__ import annotations

import time
import zlib
from pathlib import Path

from distributed.diagnostics.plugin import WorkerPlugin


def counting_renderer(renderer: str, log: str, seconds: float):
    """A renderer that writes synthetic buffers after ``seconds`` and logs itself."""

    def render(scene, work, size=None, **options):
        import os

        from study_fixtures import synthetic_buffers

        from scene.images import write_exr

        work = Path(work)
        key = work.name.split(".")[0]
        start = time.time()
        time.sleep(seconds)  # long enough for another worker to ask for the same render
        seed = options.get("seed", 0) if renderer == "reference" else zlib.crc32(key.encode())
        buffers = (synthetic_buffers(noise=0.002 * seed, seed=seed) if renderer == "reference"
                   else synthetic_buffers(offset=0.05, noise=0.01, seed=seed % 1000))
        for stem, image in buffers.items():
            write_exr(work / f"{stem}.exr", image)
        with open(log, "a") as out:
            out.write(f"{key} {os.getpid()} {start} {time.time()}\n")
        return {"renderer": renderer, "scene": scene.name, "size": list(size),
                "total_ms": 1000.0 * seconds, "warm_ms": 1.0, "cold_ms": 10.0}

    return render


class CountingRenderers(WorkerPlugin):
    def __init__(self, log: str, seconds: float = 0.3):
        self.log = log
        self.seconds = seconds

    def setup(self, worker):
        import realtime
        import reference

        realtime.render_realtime = counting_renderer("realtime", self.log, self.seconds)
        reference.render_reference = counting_renderer("reference", self.log, self.seconds)
