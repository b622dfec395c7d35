"""K reference renders of one scene with consecutive seeds, and reading such a set back.

``render_seeds`` renders seeds ``first .. first + count - 1`` of a scene into ``OUT/seed-<n>/``
(each an ordinary reference render directory, its scene and options recorded as
``waterbench render reference`` records them) and writes ``OUT/seeds.json`` naming them: the
seeds, the quality, the size (w, h pixels) and the scene's name. ``seed_dirs`` reads either
kind of folder back: a ``seeds.json`` folder gives its renders in seed order, a single render
directory (one with a ``meta.json``) gives itself.

Example::

    >>> render_seeds(load_scene("pool"), "out/pool-seeds", size=(32, 24), quality="preview",
    ...              first=0, count=4)
    >>> [seed for seed, _ in seed_dirs("out/pool-seeds")]
    [0, 1, 2, 3]
"""

from __future__ import annotations

from pathlib import Path

import reference
from experiments.runs.reproduce import record_scene
from scene.errors import UserError
from scene.files import UnreadableFileError, read_json, write_json

SEEDS_FILE = "seeds.json"


class NotARenderError(UserError):
    """A folder that is neither a reference render directory nor a set of seeded renders."""


def seed_dir_name(seed: int) -> str:
    return f"seed-{int(seed)}"


def render_seeds(scene, out, *, size, quality: str, first: int, count: int,
                 on_render=None) -> list[Path]:
    """Render ``count`` seeds from ``first`` into ``out/seed-<n>/``; write ``out/seeds.json``
    last, so that a set without it is one that did not finish. ``on_render(seed, meta)`` is
    called after each render. Returns the render directories in seed order."""
    out = Path(out)
    size = tuple(int(s) for s in size)
    seeds = list(range(int(first), int(first) + int(count)))
    dirs = []
    for seed in seeds:
        target = out / seed_dir_name(seed)
        reference.render_reference(scene, target, size=size, quality=quality, seed=seed)
        meta = record_scene(target, scene, size, {"quality": quality, "seed": seed})
        if on_render is not None:
            on_render(seed, meta)
        dirs.append(target)
    write_json(out / SEEDS_FILE, {"seeds": seeds, "quality": quality, "size": list(size),
                                  "scene": scene.name,
                                  "renders": [seed_dir_name(s) for s in seeds]})
    return dirs


def seed_dirs(path) -> list[tuple[int, Path]]:
    """(seed, render directory) of a ``seeds.json`` folder, or of one render directory."""
    path = Path(path)
    if (path / SEEDS_FILE).is_file():
        listing = read_json(path / SEEDS_FILE)
        seeds, names = listing.get("seeds"), listing.get("renders")
        if not isinstance(seeds, list) or not isinstance(names, list) or not seeds \
                or len(seeds) != len(names) or not all(isinstance(s, int) for s in seeds):
            raise UnreadableFileError(f"{path / SEEDS_FILE}: no list of seeds and renders")
        return [(seed, path / str(name)) for seed, name in zip(seeds, names)]
    if (path / "meta.json").is_file():
        seed = read_json(path / "meta.json").get("seed", 0)
        if not isinstance(seed, int):
            raise UnreadableFileError(f"{path / 'meta.json'}: seed {seed!r} is no integer")
        return [(seed, path)]
    raise NotARenderError(f"{path}: not a reference render directory (no meta.json) nor a "
                          f"set of seeded renders (no {SEEDS_FILE})")
