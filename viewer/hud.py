"""The viewer's on-screen lines: frame time, water clock, view, active variants, camera, the
reference job's progress, the comparison's scores and the key help, drawn with
``viewer.text.draw_lines`` on translucent bands.

``status_lines(session)`` is the top-left block: the pipeline's frame time in ms (its
``total``, the warm frame's wall time on software GL), the water time in seconds with the
speed factor, the view and camera mode; the variants (the preset's name when they are one,
otherwise ``effect=variant`` for each effect not at ``seed``, the effect by its short name:
``short_names`` makes them from the effect table ``realtime.variants.EFFECTS``); the camera's
eye and target (m) and vertical field of view (degrees); the reference job's progress line.
While a comparison is shown, ``score_lines`` lists each effect's primary metric at the bottom.
``draw(image, session)`` returns the frame with all of it (only the frame when the HUD is off);
the key help, when on, replaces them (one line per action).

Example::

    frame = draw(live.image(), session)     # float32 (h, w, 3)
"""

from __future__ import annotations

import numpy as np

from realtime.variants import EFFECTS, SEED
from viewer.keys import compact_help_lines
from viewer.text import draw_lines, font_size_for

SHORT_LETTERS = 4  # an effect's name on the HUD: its first letters, more where two share them


def short_names(effects) -> dict[str, str]:
    """Effect -> its HUD name: the shortest start of at least ``SHORT_LETTERS`` letters that no
    other effect's name starts with (``refl``, ``refr``), the whole name when it is shorter."""
    names = {}
    for effect in effects:
        others = [other for other in effects if other != effect]
        length = min(SHORT_LETTERS, len(effect))
        while length < len(effect) and any(o.startswith(effect[:length]) for o in others):
            length += 1
        names[effect] = effect[:length]
    return names


SHORT_EFFECT = short_names(EFFECTS)


def vector(values) -> str:
    return "(" + ", ".join(f"{v:.2f}" for v in values) + ")"


def variant_line(session) -> str:
    preset = session.preset()
    if preset is not None:
        return f"variants: {preset} preset"
    changed = [f"{SHORT_EFFECT[e]}={v}" for e, v in session.live.variants.items() if v != SEED]
    return "variants: " + " ".join(changed)


def status_lines(session) -> list[str]:
    ms = session.last_timings.get("total")
    clock = f"t {session.time:.2f} s x{session.speed:g}" + (" paused" if session.paused else "")
    camera = session.camera()
    lines = [
        f"{ms:.1f} ms | {clock}" if ms is not None else clock,
        f"view {session.view} | {session.rig.mode} camera",
        variant_line(session),
        f"eye {vector(camera.position)} -> {vector(camera.target)} fov {camera.fov_deg:g}",
    ]
    if session.job is not None:
        lines.append(session.job.progress_line())
    if session.comparison is not None:
        lines.append("real-time | reference | error (x: back)")
    return lines


def score_lines(scores: dict[str, tuple[str, float]]) -> list[str]:
    items = [f"{effect} {metric} {score:.3g}" for effect, (metric, score) in scores.items()]
    return [" | ".join(items[i:i + 4]) for i in range(0, len(items), 4)]


def draw(image: np.ndarray, session) -> np.ndarray:
    frame = np.asarray(image, np.float32)
    if session.show_help:
        lines = compact_help_lines()
        # small enough for every line to fit the frame's height (a line is ~1.45 font sizes)
        height = frame.shape[0]
        size = max(6, min(font_size_for(height), int(height / (len(lines) * 1.45 + 2))))
        return draw_lines(frame, lines, corner="top-left", size=size)
    if not session.show_hud:
        return frame
    frame = draw_lines(frame, status_lines(session), corner="top-left")
    if session.comparison is not None:
        frame = draw_lines(frame, score_lines(session.comparison["scores"]),
                           corner="bottom-left")
    return frame
