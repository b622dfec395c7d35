"""Reading pixels from a page and driving it with keys, the mouse wheel and drags.

Generic helpers over Playwright's sync API, with no knowledge of any page's layout:

- ``canvas_rgba(locator)``: a ``<canvas>``'s own pixels (its ``width`` x ``height``, not its CSS
  size), exactly as the page drew them, as a ``(height, width, 4)`` uint8 array (RGBA,
  not premultiplied). It copies the canvas onto a 2D canvas first, so it reads 2D canvases
  and WebGL canvases whose drawing buffer is preserved alike, without touching their context.
- ``element_rgba(locator)``: what the screen shows of any element (a screenshot at the page's
  device pixel ratio), as the same kind of array.
- ``save_screenshot(target, path)``: a PNG of a page or element, written to ``path`` (its folders
  made), for a look after a failure.
- ``press_keys(page, *keys)``: presses each key in turn (Playwright key names: "a", "ArrowLeft",
  "Shift+R").
- ``scroll_wheel(locator, delta_y, delta_x)``: the mouse over the element's centre, then one wheel
  event of those deltas (CSS pixels; positive ``delta_y`` scrolls down).
- ``drag(locator, dx, dy, steps)``: press the left button at the element's centre, move by
  (``dx``, ``dy``) CSS pixels in ``steps`` moves, release.

Events are dispatched when these return, but what a page does with them may run later: wait for
its visible result (``page.wait_for_function``), never for a fixed time.

Example::

    press_keys(page, "ArrowRight")
    page.wait_for_function("() => document.body.dataset.frame === '2'")
    assert canvas_rgba(page.locator("canvas"))[0, 0].tolist() == [255, 0, 0, 255]
"""

from __future__ import annotations

import base64
import io
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from PIL import Image

if TYPE_CHECKING:
    from playwright.sync_api import Locator, Page

# The canvas's pixels copied onto a 2D canvas, as base64 of the RGBA bytes, row by row; the
# bytes go through String.fromCharCode in chunks so that large canvases fit the call stack.
_CANVAS_BYTES_JS = """canvas => {
    const copy = document.createElement("canvas");
    copy.width = canvas.width;
    copy.height = canvas.height;
    const context = copy.getContext("2d");
    context.drawImage(canvas, 0, 0);
    const bytes = context.getImageData(0, 0, copy.width, copy.height).data;
    let text = "";
    for (let i = 0; i < bytes.length; i += 0x8000) {
        text += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
    }
    return {width: copy.width, height: copy.height, base64: btoa(text)};
}"""


def canvas_rgba(canvas: Locator) -> np.ndarray:
    """The pixels of the ``<canvas>`` ``canvas`` points at: (height, width, 4) uint8 RGBA."""
    read = canvas.evaluate(_CANVAS_BYTES_JS)
    pixels = np.frombuffer(base64.b64decode(read["base64"]), dtype=np.uint8)
    return pixels.reshape(read["height"], read["width"], 4)


def element_rgba(element: Locator) -> np.ndarray:
    """What the screen shows of ``element``: (height, width, 4) uint8 RGBA, device pixels."""
    with Image.open(io.BytesIO(element.screenshot())) as image:
        return np.asarray(image.convert("RGBA"))


def save_screenshot(target: Page | Locator, path: Path) -> Path:
    """Writes a PNG of the page or element ``target`` to ``path`` and returns ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    target.screenshot(path=path)
    return path


def press_keys(page: Page, *keys: str) -> None:
    """Presses (down, then up) each of ``keys`` in turn in the focused element of ``page``."""
    for key in keys:
        page.keyboard.press(key)


def element_centre(element: Locator) -> tuple[float, float]:
    """The centre of ``element`` in the page's viewport, CSS pixels, scrolled into view."""
    element.scroll_into_view_if_needed()
    box = element.bounding_box()
    if box is None:
        raise AssertionError(f"{element} is not visible, so the mouse cannot reach it")
    return box["x"] + box["width"] / 2, box["y"] + box["height"] / 2


def scroll_wheel(element: Locator, delta_y: float, delta_x: float = 0.0) -> None:
    """One wheel event of (``delta_x``, ``delta_y``) CSS pixels over ``element``'s centre."""
    x, y = element_centre(element)
    element.page.mouse.move(x, y)
    element.page.mouse.wheel(delta_x, delta_y)


def drag(element: Locator, dx: float, dy: float, steps: int = 8) -> None:
    """A left-button drag from ``element``'s centre by (``dx``, ``dy``) CSS pixels."""
    x, y = element_centre(element)
    mouse = element.page.mouse
    mouse.move(x, y)
    mouse.down()
    mouse.move(x + dx, y + dy, steps=steps)
    mouse.up()
