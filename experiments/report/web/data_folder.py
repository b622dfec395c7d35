"""``OUT/report/data/``: every array and settings file the pages load, each written once.

Keys are paths without the ``.js``: ``realtime-<hash>/final`` (a render's buffer),
``realtime-<hash>/meta`` (its ``meta.json``), ``pairs/<rt>-<ref>-<buffer>-<kind>/abs`` (an error
map). Many pages share a reference or a seed render; ``DataFolder`` writes each key the first
time a page asks for it. ``RenderReader`` reads the cache's buffers, each
once per build.

Example::

    >>> data = DataFolder(Path("results/smoke/report"))
    >>> data.array("reference-abc/final", image)   # -> "reference-abc/final"
    >>> data.script("reference-abc/final")          # -> "data/reference-abc/final.js"
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

from experiments.measure.render_dirs import read_buffer
from experiments.report.web.image_data import write_array_script, write_json_script
from scene.files import read_json

META_LEFT_OUT = ("files",)  # meta.json fields a reader does not need (file sizes)


class DataFolder:
    def __init__(self, report_dir: Path):
        self.root = Path(report_dir) / "data"
        self.written: set[str] = set()

    @staticmethod
    def script(key: str) -> str:
        """The script's path relative to the report folder."""
        return f"data/{key}.js"

    def path(self, key: str) -> Path:
        return self.root / f"{key}.js"

    def array(self, key: str, make, kind: str = "f16") -> str:
        """Write ``make()`` (an array, or a function that makes it) under ``key`` once."""
        if key not in self.written:
            write_array_script(self.path(key), key, make() if callable(make) else make, kind)
            self.written.add(key)
        return key

    def settings(self, render_dir: Path) -> str:
        """The render settings (``meta.json``, less its file sizes) of one render."""
        key = f"{render_dir.name}/meta"
        if key not in self.written:
            meta = read_json(render_dir / "meta.json") if (render_dir / "meta.json").is_file() \
                else {"note": "no meta.json in this render directory"}
            if isinstance(meta, dict):
                meta = {k: v for k, v in meta.items() if k not in META_LEFT_OUT}
            write_json_script(self.path(key), key, meta)
            self.written.add(key)
        return key


class RenderReader:
    """The buffers of the render cache, read once each (a build revisits the same renders)."""

    def __init__(self, cache_dir: Path):
        self.cache_dir = Path(cache_dir)

    def directory(self, renderer: str, key: str) -> Path:
        return self.cache_dir / f"{renderer}-{key}"

    @functools.lru_cache(maxsize=512)  # noqa: B019 (one reader per build; bounded)
    def buffer(self, renderer: str, key: str, stem: str) -> np.ndarray:
        return read_buffer(self.directory(renderer, key) / f"{stem}.exr")

    def buffers(self, renderer: str, key: str, stems) -> dict[str, np.ndarray]:
        return {stem: self.buffer(renderer, key, stem) for stem in stems}
