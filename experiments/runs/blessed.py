"""Blessed reference statistics: what K renders of a scene say its buffers should hold.

``bless_scene`` renders a scene with ``DEFAULT_SEEDS`` seeds from ``FIRST_SEED`` (far from the
seeds a user renders by default, 0 and up, so that a new render is never one of the blessed
ones) at a small size, and writes one compressed ``.npz`` per scene (default folder
``reference/blessed/``, ``<scene>.npz``). For every buffer of the render (every ``X.exr`` but
the ``X_sigma.exr`` noise maps: images, scalars, masks, the analytic terms too) it keeps the
per-pixel mean over the seeds, the per-render variance (ddof = 1), the count and each
render's ``tile`` x ``tile`` tile means (``experiments.measure.render_regression``); ``meta``
holds the scene's name and ``scene_hash`` of its resolved scene, the size (w, h pixels), the
quality, the seeds, the tile size and the reference's ``code_version``.

Example::

    >>> path = bless_scene(load_scene("pool"), BLESSED_DIR)   # reference/blessed/pool.npz
    >>> blessed = read_blessed(resolve_blessed("pool"))
    >>> blessed.buffers["final"].mean.shape
    (24, 32, 3)
"""

from __future__ import annotations

import io
import json
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from experiments.measure.render_dirs import read_buffer
from experiments.measure.render_regression import DEFAULT_TILE, as_channels, tile_means
from experiments.runs.cache import PACKAGE_ROOT, code_version, content_key
from experiments.runs.seed_renders import render_seeds
from scene.errors import UserError
from scene.files import UnreadableFileError, atomic_write, read_json
from scene.loading import shipped_scenes

BLESSED_DIR = PACKAGE_ROOT / "reference" / "blessed"
SUFFIX = ".npz"
FIRST_SEED = 1000
DEFAULT_SEEDS = 16
DEFAULT_SIZE = (32, 24)
DEFAULT_QUALITY = "preview"
FIELDS = ("mean", "variance", "count", "tiles")


class NoBlessedFileError(UserError):
    """A blessed file that does not exist, or a scene with none."""


@dataclass(frozen=True)
class BlessedBuffer:
    mean: np.ndarray  # (h, w, C)
    variance: np.ndarray  # (h, w, C), per render, ddof = 1
    count: int
    tiles: np.ndarray  # (count, rows, columns, C): each render's tile means


@dataclass(frozen=True)
class Blessed:
    meta: dict
    buffers: dict[str, BlessedBuffer]


def scene_hash(resolved_scene: dict) -> str:
    """Hash of a render's recorded scene, without what never changes the reference's pixels
    (the free-text description and the real-time knobs)."""
    scene = {k: v for k, v in resolved_scene.items() if k not in ("description", "realtime")}
    return content_key(scene)


def buffer_names(render_dir) -> list[str]:
    """Every buffer a render directory holds: its ``X.exr`` files, not the ``X_sigma.exr``."""
    return sorted(p.stem for p in Path(render_dir).glob("*.exr")
                  if not p.stem.endswith("_sigma"))


def stack_buffers(dirs, names) -> dict[str, np.ndarray]:
    """name -> (K, h, w, C) float64 of the buffers ``names`` of the render directories."""
    return {name: np.stack([as_channels(read_buffer(Path(d) / f"{name}.exr")) for d in dirs])
            for name in names}


def render_meta(directory) -> dict:
    """The ``meta.json`` of a reference render that recorded its scene."""
    meta = read_json(Path(directory) / "meta.json")
    if meta.get("renderer") != "reference" or not isinstance(meta.get("resolved_scene"), dict):
        raise UnreadableFileError(f"{Path(directory) / 'meta.json'}: not the meta.json of a "
                                  "reference render that recorded its scene (render it with "
                                  "`waterbench render reference`)")
    return meta


def bless_dirs(dirs, seeds, tile: int = DEFAULT_TILE) -> Blessed:
    """The blessed statistics of the render directories ``dirs`` (one scene, one size and
    quality), made with ``seeds``."""
    metas = [render_meta(d) for d in dirs]
    first = metas[0]
    names = buffer_names(dirs[0])
    samples = stack_buffers(dirs, names)
    buffers = {name: BlessedBuffer(mean=s.mean(0).astype(np.float32),
                                   variance=s.var(0, ddof=1).astype(np.float32),
                                   count=s.shape[0], tiles=tile_means(s, tile))
               for name, s in samples.items()}
    meta = {"scene": first["scene"], "scene_hash": scene_hash(first["resolved_scene"]),
            "size": list(first["size"]), "quality": first["quality"],
            "seeds": [int(s) for s in seeds], "tile": int(tile),
            "code_version": code_version("reference"), "buffers": names}
    return Blessed(meta=meta, buffers=buffers)


def write_blessed(path, blessed: Blessed) -> Path:
    """Write ``blessed`` as one compressed ``.npz`` (atomically)."""
    arrays = {"meta": np.array(json.dumps(blessed.meta, sort_keys=True))}
    for name, buffer in blessed.buffers.items():
        arrays.update({f"{name}.mean": buffer.mean, f"{name}.variance": buffer.variance,
                       f"{name}.count": np.array(buffer.count, np.int64),
                       f"{name}.tiles": buffer.tiles})
    data = io.BytesIO()
    np.savez_compressed(data, **arrays)
    atomic_write(Path(path), lambda tmp: Path(tmp).write_bytes(data.getvalue()))
    return Path(path)


def read_blessed(path) -> Blessed:
    """A blessed file; one that is missing or not one is a one-line ``UserError``."""
    path = Path(path)
    if not path.is_file():
        raise NoBlessedFileError(f"{path}: no such blessed file")
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {key: data[key] for key in data.files}
        meta = json.loads(str(arrays["meta"]))
        buffers = {name: BlessedBuffer(mean=arrays[f"{name}.mean"],
                                       variance=arrays[f"{name}.variance"],
                                       count=int(arrays[f"{name}.count"]),
                                       tiles=arrays[f"{name}.tiles"])
                   for name in meta["buffers"]}
    except (OSError, ValueError, KeyError, TypeError, EOFError) as error:
        raise UnreadableFileError(f"{path}: not a blessed file ({str(error)[:120]})") from None
    return Blessed(meta=meta, buffers=buffers)


def resolve_blessed(name_or_path) -> Path:
    """A shipped scene's name (its file in ``BLESSED_DIR``) or the path of a blessed file."""
    text = str(name_or_path)
    if text in shipped_scenes() and not Path(text).exists():
        path = BLESSED_DIR / f"{text}{SUFFIX}"
        if not path.is_file():
            raise NoBlessedFileError(f"no blessed file for scene {text} ({path}); make it "
                                     f"with `waterbench reference bless --scene {text}`")
        return path
    return Path(text)


def bless_scene(scene, folder=BLESSED_DIR, *, seeds: int = DEFAULT_SEEDS,
                size=DEFAULT_SIZE, quality: str = DEFAULT_QUALITY,
                tile: int = DEFAULT_TILE, on_render=None) -> Path:
    """Render ``seeds`` seeds from ``FIRST_SEED`` of ``scene`` and write
    ``folder/<scene>.npz``; ``on_render(seed, meta)`` follows each render."""
    if seeds < 2:
        raise UserError(f"--seeds must be 2 or more to estimate a variance, not {seeds}")
    with tempfile.TemporaryDirectory(prefix="bless-") as tmp:
        dirs = render_seeds(scene, tmp, size=size, quality=quality, first=FIRST_SEED,
                            count=seeds, on_render=on_render)
        blessed = bless_dirs(dirs, range(FIRST_SEED, FIRST_SEED + seeds), tile)
    return write_blessed(Path(folder) / f"{scene.name}{SUFFIX}", blessed)
