"""Text drawn into frames: the viewer's on-screen line and the video's captions.

Frames are float32 or uint8 arrays of shape (height, width, 3), row 0 at the top, as the
render directories hold them. Text is drawn on a translucent dark band so that it stays legible
over bright water and sky; the font is Pillow's bundled FreeType face, so the pixels are the
same on every machine with the pinned Pillow.

Example::

    frame = draw_lines(frame, ["fresnel: schlick", "12.3 ms"], corner="top-left")
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from PIL import Image, ImageDraw, ImageFont

CORNERS = ("top-left", "top-right", "bottom-left", "bottom-right", "bottom-centre")
BAND_OPACITY = 0.6  # how much of the frame the band behind the text hides
MARGIN = 6  # pixels between the band and the frame's edge, and around the text


@lru_cache(maxsize=8)
def font(size: int) -> ImageFont.FreeTypeFont:
    return ImageFont.load_default(size=size)


def font_size_for(height: int) -> int:
    """A legible size for a frame of this height: 14 px at 512 rows, never below 9."""
    return max(9, round(14 * height / 512))


def draw_lines(frame: np.ndarray, lines: list[str], *, corner: str = "top-left",
               size: int | None = None) -> np.ndarray:
    """Return a copy of ``frame`` with ``lines`` drawn in one corner (same dtype and shape)."""
    if corner not in CORNERS:
        raise ValueError(f"corner must be one of {', '.join(CORNERS)}, got {corner!r}")
    frame = np.asarray(frame)
    if frame.ndim != 3 or frame.shape[2] != 3:
        raise ValueError(f"frame must have shape (height, width, 3), got {frame.shape}")
    lines = [line for line in lines if line]
    if not lines:
        return frame.copy()
    height, width = frame.shape[:2]
    face = font(size or font_size_for(height))
    text = "\n".join(lines)
    probe = ImageDraw.Draw(Image.new("L", (1, 1)))
    left, top, right, bottom = probe.multiline_textbbox((0, 0), text, font=face)
    box_w, box_h = right - left + 2 * MARGIN, bottom - top + 2 * MARGIN
    x = MARGIN if corner.endswith("left") else width - box_w - MARGIN
    if corner == "bottom-centre":
        x = (width - box_w) // 2
    y = MARGIN if corner.startswith("top") else height - box_h - MARGIN
    x, y = max(0, x), max(0, y)
    x1, y1 = min(width, x + box_w), min(height, y + box_h)
    # The glyphs as a coverage mask of the band's size; white text over the darkened band.
    mask = Image.new("L", (box_w, box_h), 0)
    ImageDraw.Draw(mask).multiline_text((MARGIN - left, MARGIN - top), text, font=face,
                                        fill=255)
    coverage = np.asarray(mask, dtype=np.float32)[: y1 - y, : x1 - x, None] / 255.0
    white = 255.0 if frame.dtype == np.uint8 else 1.0
    out = frame.astype(np.float32, copy=True)
    band = out[y:y1, x:x1] * (1.0 - BAND_OPACITY)
    out[y:y1, x:x1] = band * (1.0 - coverage) + white * coverage
    if frame.dtype == np.uint8:
        return np.clip(out + 0.5, 0, 255).astype(np.uint8)
    return out.astype(frame.dtype)
