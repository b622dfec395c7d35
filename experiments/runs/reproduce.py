"""Every render directory can make its render again.

``record_scene`` adds to a render directory's ``meta.json`` the whole resolved scene
(``resolved_scene``: every key of ``scene.loading.to_dict``, defaults filled in, overrides
applied, ``camera.resolution`` the size rendered) and the renderer's options
(``render_options``: variants and geometry, or quality and seed), and writes the same scene as
``scene.toml`` beside it. ``waterbench render realtime --scene DIR/meta.json`` then renders the
same image again (it takes the recorded options unless others are given); ``--scene
DIR/scene.toml`` takes the scene alone.

Example::

    >>> meta = record_scene("out/rt", scene, (64, 64), {"variants": {}, "geometry": "auto"})
    >>> recorded_options("out/rt/meta.json")
    {'variants': {}, 'geometry': 'auto'}
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from scene.files import read_json, write_json, write_text
from scene.loading import dump_toml, to_dict

SCENE_FILE = "scene.toml"


def resolved(scene, size) -> object:
    """The scene with ``camera.resolution`` set to the size actually rendered."""
    if size is None:
        return scene
    camera = dataclasses.replace(scene.camera, resolution=(int(size[0]), int(size[1])))
    return dataclasses.replace(scene, camera=camera)


def scene_record(scene, size, options: dict) -> dict:
    """The keys ``record_scene`` adds to a meta dict."""
    return {"resolved_scene": to_dict(resolved(scene, size)),
            "render_options": dict(sorted(options.items()))}


def write_scene_file(out_dir, scene, size) -> Path:
    path = Path(out_dir) / SCENE_FILE
    write_text(path, dump_toml(resolved(scene, size)))
    return path


def record_scene(out_dir, scene, size, options: dict) -> dict:
    """Add the resolved scene and options to ``out_dir/meta.json``; write ``scene.toml``."""
    out_dir = Path(out_dir)
    meta = read_json(out_dir / "meta.json")
    meta.update(scene_record(scene, size, options))
    write_scene_file(out_dir, scene, size)
    write_json(out_dir / "meta.json", meta)
    return meta


def recorded_options(scene_argument: str) -> dict:
    """The render options a ``--scene DIR/meta.json`` argument recorded ({} for a scene)."""
    path = Path(scene_argument)
    if path.suffix != ".json" or not path.is_file():
        return {}
    options = read_json(path).get("render_options")
    return options if isinstance(options, dict) else {}
