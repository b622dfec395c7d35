"""The viewer's key map: one table, read by the window, the headless player, the HUD's help and
``waterbench view --help-keys``.

Each row is (key name, action, argument, what it does). Key names are what ``--keys`` takes
(comma-separated, so no key is named ``,``): letters, digits, ``space``, ``tab``, ``escape``,
``left``/``right``/``up``/``down``, ``f1``...``f10``, and ``.``, ``[``, ``]``, ``-``, ``=``;
a key held with a modifier is named ``shift+1``, ``ctrl+1``.
``viewer.session.ViewerSession.press`` carries out ``action(argument)``. The mouse is not in
the table: dragging turns the camera (orbit around the target, or look around in fly mode) and
the wheel zooms.

The variant keys come from the effect table, ``realtime.variants.EFFECTS``, in its order, so a
new effect gets its key without an edit here: the digits ``1``...``9`` then ``0`` cycle the
variants of the first ten effects, ``shift+1``...``shift+0`` those of the next ten and
``ctrl+1``...``ctrl+0`` the ten after (``variant_keys``). An effect added at the end of the
table leaves the other effects' keys as they were.

Example::

    check_keys(["f", "1", "space"])      # raises KeyNameError on an unknown name
    EFFECT_KEYS["fresnel"]               # "4", the key that cycles its variants
    print(help_text())
"""

from __future__ import annotations

from dataclasses import dataclass

from realtime.variants import EFFECTS
from scene.errors import UserError
from viewer.live import VIEWS

ORBIT_STEP_DEG = 10.0  # one arrow key press
ZOOM_STEP = 1.25  # one - or = press scales the orbit distance by this
MOVE_STEP_SECONDS = 0.25  # one WASD press moves this long at the camera's speed
STEP_SECONDS = 1.0 / 30.0  # one "." press advances the water by this (s)
EFFECT_DIGITS = "1234567890"  # the keyboard's row of digits, left to right
EFFECT_MODIFIERS = ("", "shift+", "ctrl+")  # each a row of ten more effects


class KeyNameError(UserError):
    """A scripted key (``--keys``) that is not in the key map."""


@dataclass(frozen=True)
class Key:
    name: str
    action: str
    argument: object
    help: str


def effect_key_name(index: int) -> str:
    """The key of the effect at ``index`` (from 0) of the effect table: ``1``...``9``, ``0``,
    then the same digits with ``shift+``, then with ``ctrl+``."""
    row, digit = divmod(index, len(EFFECT_DIGITS))
    if row >= len(EFFECT_MODIFIERS):
        raise ValueError(f"no variant key for effect {index + 1}: the key map has keys for "
                         f"{len(EFFECT_DIGITS) * len(EFFECT_MODIFIERS)} effects (add a modifier "
                         "to EFFECT_MODIFIERS)")
    return EFFECT_MODIFIERS[row] + EFFECT_DIGITS[digit]


def variant_keys(effects) -> tuple[Key, ...]:
    """One ``cycle_variant`` key per effect, in the effects' order."""
    return tuple(Key(effect_key_name(i), "cycle_variant", effect, f"next {effect} variant")
                 for i, effect in enumerate(effects))


KEYS: tuple[Key, ...] = (
    Key("w", "move", (1, 0, 0), "camera forward (held in a window: continuous)"),
    Key("s", "move", (-1, 0, 0), "camera back"),
    Key("a", "move", (0, -1, 0), "camera left"),
    Key("d", "move", (0, 1, 0), "camera right"),
    Key("e", "move", (0, 0, 1), "camera up"),
    Key("q", "move", (0, 0, -1), "camera down"),
    Key("left", "orbit", (-ORBIT_STEP_DEG, 0.0), "turn left (orbit: around the target)"),
    Key("right", "orbit", (ORBIT_STEP_DEG, 0.0), "turn right"),
    Key("up", "orbit", (0.0, ORBIT_STEP_DEG), "turn up"),
    Key("down", "orbit", (0.0, -ORBIT_STEP_DEG), "turn down"),
    Key("=", "zoom", 1.0 / ZOOM_STEP, "zoom in (fly: move along the view)"),
    Key("-", "zoom", ZOOM_STEP, "zoom out"),
    Key("tab", "toggle_mode", None, "switch orbit / fly camera"),
    Key("r", "reset_camera", None, "back to the scene's camera"),
    Key("c", "print_camera", None, "print the camera as a scene's [camera] section"),
    Key("space", "pause", None, "pause / play the water"),
    Key(".", "step", STEP_SECONDS, "pause and step the water by 1/30 s"),
    Key("[", "speed", 0.5, "animation half as fast"),
    Key("]", "speed", 2.0, "animation twice as fast"),
    *variant_keys(EFFECTS),
    Key("p", "toggle_preset", None, "switch the seed / best presets"),
    Key("f", "show_view", "final", "show the final image"),
    Key("v", "next_view", 1, "next view (effect buffer, map)"),
    Key("b", "next_view", -1, "previous view"),
    *(Key(f"f{i + 1}", "show_view", view, f"show {view}") for i, view in enumerate(VIEWS)),
    Key("g", "toggle_wireframe", None, "water wireframe on / off"),
    Key("t", "reference", None, "reference of this view and time (preview, background)"),
    Key("x", "close_comparison", None, "back from the side-by-side comparison"),
    Key("h", "toggle_help", None, "this help on screen"),
    Key("u", "toggle_hud", None, "on-screen line on / off"),
    Key("escape", "quit", None, "quit"),
)
BY_NAME: dict[str, Key] = {key.name: key for key in KEYS}
assert len(BY_NAME) == len(KEYS), "a key name appears twice in the key map"
GROUP_HELP = {"move": "camera forward, back, left, right, up, down",
              "orbit": "turn the camera left, right, up, down", "zoom": "zoom in, out",
              "speed": "animation half, twice as fast", "next_view": "next, previous view"}
MOVE_KEYS = frozenset(key.name for key in KEYS if key.action == "move")
EFFECT_KEYS: dict[str, str] = {key.argument: key.name for key in KEYS
                               if key.action == "cycle_variant"}


def split_modifier(name: str) -> tuple[str, str]:
    """``"shift+1"`` -> ``("shift+", "1")``; ``"f"`` -> ``("", "f")``."""
    modifier = next((m for m in EFFECT_MODIFIERS if m and name.startswith(m)), "")
    return modifier, name[len(modifier):]


def check_keys(names) -> list[str]:
    """The names, stripped; the first unknown one raises ``KeyNameError`` (one line)."""
    result = []
    for raw in names:
        name = raw.strip().lower()
        if name not in BY_NAME:
            raise KeyNameError(f"unknown key {raw!r} in --keys; keys are "
                               f"{' '.join(k.name for k in KEYS)} (waterbench view --help-keys)")
        result.append(name)
    return result


def parse_keys(text: str | None) -> list[str]:
    """``--keys "f,f,c"`` -> ``["f", "f", "c"]`` (checked); empty entries are skipped."""
    if not text:
        return []
    return check_keys([part for part in text.split(",") if part.strip()])


def help_lines() -> list[str]:
    width = max(len(key.name) for key in KEYS)
    return [f"{key.name:<{width}}  {key.help}" for key in KEYS] + [
        f"{'mouse':<{width}}  drag: turn the camera; wheel: zoom"]


def help_text() -> str:
    return "\n".join(help_lines())


def key_spans(keys) -> str:
    """``1-0, shift+1-shift+3``: the keys' names as runs that share a modifier."""
    runs: list[list[str]] = []
    for key in keys:
        if runs and split_modifier(runs[-1][0])[0] == split_modifier(key.name)[0]:
            runs[-1].append(key.name)
        else:
            runs.append([key.name])
    return ", ".join(run[0] if len(run) == 1 else f"{run[0]}-{run[-1]}" for run in runs)


def compact_help_lines() -> list[str]:
    """The key map in few lines for the screen: keys of one action on one line."""
    groups: list[tuple[str, list[Key]]] = []
    for key in KEYS:
        if groups and groups[-1][0] == key.action:
            groups[-1][1].append(key)
        else:
            groups.append((key.action, [key]))
    lines = []
    for action, keys in groups:
        names = " ".join(k.name for k in keys)
        if len(keys) == 1:
            lines.append(f"{names}: {keys[0].help}")
        elif action == "cycle_variant":
            lines.append(f"{key_spans(keys)}: next variant of "
                         + " ".join(str(k.argument) for k in keys))
        elif action == "show_view":
            lines.append(f"{keys[0].name}-{keys[-1].name}: show "
                         + " ".join(str(k.argument) for k in keys))
        else:
            lines.append(f"{names}: {GROUP_HELP[action]}")
    return lines + ["mouse: drag turns the camera, the wheel zooms"]
