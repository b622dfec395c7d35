"""Read, check, write and override scene files (TOML).

Every key is checked: an unknown key, a wrong type or a value out of range raises one
``SceneError`` that names the file and the dotted key (``water.waves[1].amplitude``).
Direction vectors are normalised on load. Bytes that are not UTF-8, a syntax error, a
duplicate key or runaway nesting are ``SceneError`` too (``scene.tomlfile``), and so are values
that validate one by one but cannot make a picture (``scene.renderable``): wave troughs below
the pool's floor, a camera below the floor, in a solid or under water, a sun below the
horizon. A render's ``meta.json`` (``resolved_scene``) loads like a TOML file.
``to_dict`` and ``dump_toml`` write a scene back so that ``load(dump(scene)) == scene``.
``with_overrides`` also takes derived keys that set several fields at once
(``scene.derived_keys``): ``camera.distance`` (m) moves the eye along its line of sight;
``camera.elevation_deg``, ``camera.azimuth_deg``, ``sun.elevation_deg`` and ``sun.azimuth_deg``
set one angle of the view or of the sun and keep the rest (``scene.conventions``).
"""

from __future__ import annotations

import dataclasses
import json
import math
import reprlib
import types
import typing
from pathlib import Path

import tomli_w

from scene.derived_keys import DERIVED_KEYS
from scene.errors import SceneError
from scene.model import Scene
from scene.renderable import check_renderable
from scene.tomlfile import read_toml

SCENES_DIR = Path(__file__).resolve().parent / "scenes"


def shipped_scenes() -> dict[str, Path]:
    """Name -> path of every scene shipped in ``scene/scenes``."""
    return {p.stem: p for p in sorted(SCENES_DIR.glob("*.toml"))}


def resolve_scene_path(name_or_file: str) -> Path:
    """A shipped scene's name, or a path to a TOML file."""
    shipped = shipped_scenes()
    if name_or_file in shipped:
        return shipped[name_or_file]
    path = Path(name_or_file)
    if path.suffix in (".toml", ".json") or path.exists():
        return path
    raise SceneError(name_or_file, "scene",
                     f"no such scene; shipped scenes are {', '.join(shipped)}")


def load_scene(name_or_file: str | Path) -> Scene:
    """Load a shipped scene by name or a TOML file by path, fully validated."""
    path = resolve_scene_path(str(name_or_file))
    if path.suffix == ".json":
        return _scene_from_meta(path)

    def fail(key, message):
        raise SceneError(str(path), key, message) from None

    data = read_toml(path, fail)
    data.setdefault("name", path.stem)
    return scene_from_dict(data, str(path))


def _scene_from_meta(path: Path) -> Scene:
    """The scene a render directory's ``meta.json`` recorded (key ``resolved_scene``)."""
    try:
        meta = json.loads(path.read_bytes().decode("utf-8"))
    except OSError as error:
        raise SceneError(str(path), "file", error.strerror or str(error)) from None
    except (UnicodeDecodeError, ValueError, RecursionError) as error:
        raise SceneError(str(path), "json", f"not a JSON file: {error}") from None
    if not isinstance(meta, dict) or not isinstance(meta.get("resolved_scene"), dict):
        raise SceneError(str(path), "resolved_scene",
                         "missing: not the meta.json of a render directory")
    return scene_from_dict(meta["resolved_scene"], str(path))


def scene_from_dict(data: dict, source: str = "<dict>") -> Scene:
    scene = _build(Scene, data, source, "")
    _check_cross_references(scene, source)
    return scene


def to_dict(scene) -> dict:
    """Plain, TOML-ready nested dict of a scene (or any part of it); None values dropped."""
    if dataclasses.is_dataclass(scene):
        return {f.name: to_dict(getattr(scene, f.name)) for f in dataclasses.fields(scene)
                if getattr(scene, f.name) is not None}
    if isinstance(scene, dict):
        return {key: to_dict(value) for key, value in scene.items()}
    if isinstance(scene, tuple):
        return [to_dict(value) for value in scene]
    return scene


def dump_toml(scene: Scene) -> str:
    return tomli_w.dumps(to_dict(scene))


def with_overrides(scene: Scene, overrides: dict[str, object], source: str = "override") -> Scene:
    """A copy of the scene with dotted keys set, e.g. ``{"water.waves.0.amplitude": 0.1}``.

    The result is validated like a file, so a bad path or value raises ``SceneError``.
    """
    data = to_dict(scene)
    for dotted, value in overrides.items():
        if dotted in DERIVED_KEYS:
            DERIVED_KEYS[dotted](data, value, source, dotted)
            continue
        node = data
        keys = dotted.split(".")
        for key in keys[:-1]:
            try:
                node = node[int(key)] if isinstance(node, list) else node[key]
            except (KeyError, IndexError, ValueError, TypeError):
                raise SceneError(source, dotted, "no such key in the scene") from None
        last = keys[-1]
        if isinstance(node, list):
            try:
                node[int(last)] = value
            except (IndexError, ValueError):
                raise SceneError(source, dotted, "no such key in the scene") from None
        elif isinstance(node, dict):
            node[last] = value
        else:
            raise SceneError(source, dotted, "no such key in the scene")
    return scene_from_dict(data, source)


def _build(cls, data, source: str, prefix: str):
    if not isinstance(data, dict):
        raise SceneError(source, prefix or "<root>", "expected a table")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for key in data:
        if key not in fields:
            allowed = ", ".join(fields)
            raise SceneError(source, _join(prefix, key), f"unknown key (allowed: {allowed})")
    values = {}
    for name, f in fields.items():
        key = _join(prefix, name)
        if name not in data:
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise SceneError(source, key, "missing")
            continue
        values[name] = _convert(hints[name], data[name], source, key, f.metadata)
    return cls(**values)


def _convert(hint, value, source, key, rules):
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        inner = [a for a in args if a is not type(None)][0]
        return _convert(inner, value, source, key, rules)
    if dataclasses.is_dataclass(hint):
        return _build(hint, value, source, key)
    if origin is dict:
        if not isinstance(value, dict):
            raise SceneError(source, key, "expected a table")
        return {k: _convert(args[1], v, source, _join(key, k), {}) for k, v in value.items()}
    if origin is tuple and len(args) == 2 and args[1] is Ellipsis:
        if not isinstance(value, list):
            raise SceneError(source, key, "expected an array of tables")
        return tuple(_convert(args[0], v, source, f"{key}[{i}]", rules)
                     for i, v in enumerate(value))
    if origin is tuple:
        if not isinstance(value, list) or len(value) != len(args):
            raise SceneError(source, key, f"expected an array of {len(args)} numbers")
        items = tuple(_scalar(a, v, source, key) for a, v in zip(args, value))
        for item in items:
            _check_range(item, source, key, rules)
        if rules.get("nonzero"):
            norm = math.sqrt(sum(v * v for v in items))
            if norm == 0.0:
                raise SceneError(source, key, "must not be the zero vector")
            if key.endswith("direction") and abs(norm - 1.0) > 1e-12:
                items = tuple(v / norm for v in items)
        return items
    item = _scalar(hint, value, source, key)
    _check_range(item, source, key, rules)
    return item


def _scalar(hint, value, source, key):
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise SceneError(source, key, f"expected a number, got {_show(value)}")
        try:
            number = float(value)
        except OverflowError:
            raise SceneError(source, key, "must be finite") from None
        if not math.isfinite(number):
            raise SceneError(source, key, "must be finite")
        return number
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise SceneError(source, key, f"expected an integer, got {_show(value)}")
        return value
    if hint is str:
        if not isinstance(value, str):
            raise SceneError(source, key, f"expected a string, got {_show(value)}")
        return value
    raise TypeError(f"unsupported field type {hint!r}")


def _check_range(value, source, key, rules):
    if rules.get("choices") and value not in rules["choices"]:
        raise SceneError(source, key, f"must be one of {', '.join(rules['choices'])}")
    bounds = [("gt", lambda v, b: v > b, ">"), ("ge", lambda v, b: v >= b, ">="),
              ("lt", lambda v, b: v < b, "<"), ("le", lambda v, b: v <= b, "<=")]
    for name, ok, symbol in bounds:
        bound = rules.get(name)
        if bound is not None and not ok(value, bound):
            raise SceneError(source, key, f"must be {symbol} {bound}, got {_show(value)}")


def _check_cross_references(scene: Scene, source: str) -> None:
    if math.dist(scene.camera.position, scene.camera.target) == 0.0:
        raise SceneError(source, "camera.target", "must differ from camera.position")
    forward = [t - p for t, p in zip(scene.camera.target, scene.camera.position)]
    up = scene.camera.up
    cross = (forward[1] * up[2] - forward[2] * up[1], forward[2] * up[0] - forward[0] * up[2],
             forward[0] * up[1] - forward[1] * up[0])
    if math.sqrt(sum(c * c for c in cross)) < 1e-9:
        raise SceneError(source, "camera.up", "must not be parallel to the view direction")
    if scene.sun.direction[1] <= 0.0:
        raise SceneError(source, "sun.direction", "the sun must be above the horizon (y > 0)")
    pool = scene.pool
    if not pool.floor < scene.water.level <= pool.rim:
        raise SceneError(source, "water.level", "must lie above pool.floor and not above pool.rim")
    names = [("pool.floor_material", pool.floor_material),
             ("pool.wall_material", pool.wall_material),
             ("pool.deck_material", pool.deck_material)]
    names += [(f"objects[{i}].material", o.material) for i, o in enumerate(scene.objects)]
    for key, name in names:
        if name not in scene.materials:
            raise SceneError(source, key, f"no material named {_show(name)} in [materials]")
    check_renderable(scene, source)


def _show(value) -> str:
    """A value for an error message: its repr, cut short (a fuzzed file can hold anything)."""
    return reprlib.repr(value)


def _join(prefix: str, key: str) -> str:
    return f"{prefix}.{key}" if prefix else key
