"""The viewer's window: moderngl-window with its pyglet backend (OpenGL 4.5 core), showing the
frames of a ``viewer.session.ViewerSession`` and feeding it keys, mouse drags and the wheel.

``run_window(make_session, size, frames)`` opens a (w, h) window on ``$DISPLAY`` (a real X server or
``Xvfb``), builds the session on the window's GL context with ``make_session(ctx)``, and loops:
held movement keys move the camera for the frame's wall time, the water clock advances by it,
the session draws, and its frame (display RGB, HUD included) is uploaded to a texture and drawn
fitted into the window. A key pressed with ctrl or shift held is the key map's ``ctrl+`` or
``shift+`` key where it has one (the variant keys beyond ten effects), else the key alone.
``frames`` (None: until closed or ``escape``) closes it after that many.
No display, or a window that cannot be opened, is one ``ViewerWindowError`` line.

Example::

    run_window(lambda ctx: build_session(ctx, "pool", ...), (256, 256), frames=None)
"""

from __future__ import annotations

import os
import time

import numpy as np

from scene.errors import UserError
from viewer.keys import BY_NAME, MOVE_KEYS, ZOOM_STEP, split_modifier

KEY_ATTRIBUTES = {str(i): f"NUMBER_{i}" for i in range(10)} | {
    ".": "PERIOD", "[": "LEFT_BRACKET", "]": "RIGHT_BRACKET", "-": "MINUS", "=": "EQUAL"}
BLIT_VERTEX = """#version 450 core
uniform vec2 scale;
out vec2 v_uv;
void main() {
    vec2 corner = vec2(gl_VertexID & 1, gl_VertexID >> 1);
    v_uv = corner;
    gl_Position = vec4((corner * 2.0 - 1.0) * scale, 0.0, 1.0);
}
"""
BLIT_FRAGMENT = """#version 450 core
uniform sampler2D frame;
in vec2 v_uv;
out vec4 out_colour;
void main() { out_colour = vec4(texture(frame, v_uv).rgb, 1.0); }
"""


class ViewerWindowError(UserError):
    """No X display, or the window could not be opened."""


def key_codes(keys, names=None) -> dict[tuple[object, str], str]:
    """(moderngl-window key code, modifier: ``""``, ``"shift+"``, ``"ctrl+"``) -> key-map
    name, for every key of ``viewer.keys.KEYS`` (or of ``names``)."""
    codes = {}
    for name in BY_NAME if names is None else names:
        modifier, base = split_modifier(name)
        attribute = KEY_ATTRIBUTES.get(base, base.upper())
        if hasattr(keys, attribute):
            codes[(getattr(keys, attribute), modifier)] = name
    return codes


def pressed_name(codes, key, modifiers) -> str | None:
    """The key-map name of a key event: the key with its modifier where the map has that
    (``ctrl+`` before ``shift+``), else the key alone (``shift`` + ``=`` is ``=``)."""
    modifier = "ctrl+" if modifiers.ctrl else "shift+" if modifiers.shift else ""
    return codes.get((key, modifier), codes.get((key, "")))


def open_window(size: tuple[int, int]):
    if not os.environ.get("DISPLAY"):
        raise ViewerWindowError("no X display (DISPLAY is not set): use --headless --frames N "
                                "--out DIR, or start one (Xvfb :99 &, DISPLAY=:99)")
    try:
        import moderngl_window
        from moderngl_window.conf import settings

        settings.WINDOW["class"] = "moderngl_window.context.pyglet.Window"
        settings.WINDOW["gl_version"] = (4, 5)
        settings.WINDOW["size"] = tuple(size)
        settings.WINDOW["aspect_ratio"] = None
        settings.WINDOW["vsync"] = False
        settings.WINDOW["resizable"] = True
        settings.WINDOW["title"] = "waterbench view"
        return moderngl_window.create_window_from_settings()
    except Exception as error:  # pyglet and moderngl-window raise plain Exceptions
        reason = " ".join(str(error).split()) or type(error).__name__
        raise ViewerWindowError(f"cannot open a GL 4.5 window on {os.environ['DISPLAY']} "
                                f"({reason}); use --headless") from None


class FrameBlit:
    """Draws a display-RGB frame (row 0 on top) into the window, aspect kept."""

    def __init__(self, ctx):
        self.ctx = ctx
        self.program = ctx.program(vertex_shader=BLIT_VERTEX, fragment_shader=BLIT_FRAGMENT)
        self.vao = ctx.vertex_array(self.program, [])
        self.texture = None

    def draw(self, rgb: np.ndarray, window_size: tuple[int, int]) -> None:
        import moderngl

        h, w = rgb.shape[:2]
        if self.texture is None or self.texture.size != (w, h):
            if self.texture is not None:
                self.texture.release()
            self.texture = self.ctx.texture((w, h), 3, dtype="f1")
            self.texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        pixels = np.round(np.clip(rgb[::-1], 0.0, 1.0) * 255.0).astype(np.uint8)
        self.texture.write(np.ascontiguousarray(pixels).tobytes())
        self.texture.use(location=0)
        self.program["frame"].value = 0
        fit = min(window_size[0] / w, window_size[1] / h)
        self.program["scale"].value = (w * fit / window_size[0], h * fit / window_size[1])
        self.vao.render(moderngl.TRIANGLE_STRIP, vertices=4)

    def release(self) -> None:
        for gl_object in (self.texture, self.vao, self.program):
            if gl_object is not None:
                gl_object.release()


def run_window(make_session, size: tuple[int, int], frames: int | None = None) -> int:
    """Open a ``size`` (w, h) window, play until closed (or ``frames`` frames); returns the
    number of frames drawn."""
    window = open_window(size)
    session = blit = None
    drawn = 0
    try:
        session = make_session(window.ctx)
        blit = FrameBlit(window.ctx)
        codes = key_codes(window.keys)
        held: set[str] = set()

        def on_key(key, action, modifiers):
            name = pressed_name(codes, key, modifiers)
            if name is None:
                return
            if action == window.keys.ACTION_PRESS:
                if name in MOVE_KEYS:
                    held.add(name)
                else:
                    session.press(name)
            elif action == window.keys.ACTION_RELEASE:
                held.discard(name)

        window.key_event_func = on_key
        window.mouse_drag_event_func = lambda x, y, dx, dy: session.drag(dx, dy)
        window.mouse_scroll_event_func = lambda dx, dy: session.rig.zoom(ZOOM_STEP ** (-dy))
        last = time.perf_counter()
        while not window.is_closing and not session.quit_requested:
            now = time.perf_counter()
            seconds, last = now - last, now
            for name in held:
                session.hold(name, seconds)
            rgb = session.frame()
            session.advance(seconds)
            window.use()
            window.ctx.clear(0.0, 0.0, 0.0)
            blit.draw(rgb, window.buffer_size)
            window.swap_buffers()
            drawn += 1
            if frames is not None and drawn >= frames:
                break
    finally:
        if blit is not None:
            blit.release()
        if session is not None:
            session.close()
        window.destroy()
    return drawn
