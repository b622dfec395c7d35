"""``--set KEY=VALUE``: scene overrides on the command line, shared by every command.

KEY is a dotted scene key as the studies' sweeps write it (``water.waves.0.amplitude``,
``camera.position.1``, ``realtime.caustic_map_size``, or a derived key of
``scene.derived_keys`` such as ``camera.distance`` or ``sun.elevation_deg``); VALUE
is a TOML value (``0.1``, ``[0.0, 2.0, 5.0]``, ``"front"``), and a bare word that is no TOML
value is taken as a string (``--set realtime.shadow_culling=front``). The overridden scene is
validated like a file (``scene.loading.with_overrides``): a bad key or value is one error
naming ``--set`` and the key. When a key is given twice the last one wins.

Example::

    @app.command("view")
    def view(scene: str = typer.Option(...), sets: list[str] = set_option()):
        loaded = apply_sets(load_scene(scene), sets)
"""

from __future__ import annotations

import re
import tomllib

import typer

from scene.errors import UserError
from scene.loading import with_overrides

OPTION = "--set"
HELP = ("KEY=VALUE: override a scene key (dotted, as in the studies' sweeps: "
        "water.waves.0.amplitude=0.1, camera.distance=12); VALUE is a TOML value; repeatable")
_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z0-9_]+)*")
_BARE_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_\-]*")


class OverrideError(UserError):
    """A ``--set`` that is not KEY=VALUE or whose value is no TOML value."""


def set_option():
    """The typer option every command declares as ``sets: list[str] = set_option()``."""
    return typer.Option([], OPTION, metavar="KEY=VALUE", help=HELP)


def parse_value(text: str, key: str):
    try:
        return tomllib.loads(f"value = {text}")["value"]
    except (tomllib.TOMLDecodeError, RecursionError):
        if _BARE_WORD.fullmatch(text):
            return text
        raise OverrideError(f"{OPTION} {key}: {text!r} is not a TOML value (numbers as 0.1, "
                            'arrays as [1.0, 2.0], strings as "text")') from None


def parse_sets(items) -> dict[str, object]:
    """``["a.b=1", ...]`` -> ``{"a.b": 1, ...}`` (TOML values), checked for form only."""
    result = {}
    for item in items:
        key, sep, text = item.partition("=")
        key, text = key.strip(), text.strip()
        if not sep or not text:
            raise OverrideError(f"{OPTION} must look like KEY=VALUE, got {item!r}")
        if not _KEY.fullmatch(key):
            raise OverrideError(f"{OPTION} {key!r}: a key is dotted names or indices, such as "
                                "water.waves.0.amplitude")
        result[key] = parse_value(text, key)
    return result


def apply_sets(scene, items):
    """The scene with every ``--set`` applied, validated like a file."""
    overrides = parse_sets(items)
    return with_overrides(scene, overrides, source=OPTION) if overrides else scene
