"""Image files at the edges: linear float EXR, display PNG, and the one tone map.

Every file is written to a temporary name beside its target and renamed, so an interrupted
write never leaves a half-written file under the final name.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

DEFAULT_EXPOSURE = 1.0


def tonemap(linear, exposure: float = DEFAULT_EXPOSURE) -> np.ndarray:
    """Linear radiance -> display values in [0, 1]: 1 - exp(-exposure x), then sRGB-encoded.

    The same curve makes the PNGs and the inputs of every LDR metric.
    """
    x = np.clip(np.nan_to_num(np.asarray(linear, np.float64)), 0.0, None)
    return srgb_encode(1.0 - np.exp(-exposure * x))


def srgb_encode(linear) -> np.ndarray:
    x = np.clip(np.asarray(linear, np.float64), 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1.0 / 2.4) - 0.055)


def atomic_write(path: Path, write) -> None:
    """Call ``write(tmp)`` with a temporary file beside ``path``, then rename it to ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_exr(path, image) -> None:
    """Write a float image (h, w), (h, w, 1) or (h, w, 3) as a 32-bit float EXR."""
    import OpenEXR

    image = np.asarray(image, np.float32)
    if image.ndim == 3 and image.shape[2] == 1:
        image = image[..., 0]
    if image.ndim == 2:
        channels = {"Y": np.ascontiguousarray(image)}
    elif image.ndim == 3 and image.shape[2] == 3:
        channels = {"RGB": np.ascontiguousarray(image)}
    else:
        raise ValueError(f"cannot write an image of shape {image.shape} as EXR")
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}

    def write(tmp):
        with OpenEXR.File(header, channels) as exr:
            exr.write(tmp)

    atomic_write(path, write)


def read_exr(path) -> np.ndarray:
    """Read an EXR written by ``write_exr`` (or Mitsuba): (h, w, 3) RGB or (h, w) scalar."""
    import OpenEXR

    with OpenEXR.File(str(path)) as exr:
        channels = exr.channels()
        if "RGB" in channels:
            return np.array(channels["RGB"].pixels, np.float32)
        if "Y" in channels:
            return np.array(channels["Y"].pixels, np.float32)
        if all(c in channels for c in "RGB"):
            return np.stack([np.array(channels[c].pixels, np.float32) for c in "RGB"], -1)
        name = next(iter(channels))
        return np.array(channels[name].pixels, np.float32)


def write_png(path, linear, exposure: float = DEFAULT_EXPOSURE) -> None:
    """Tone-map a linear image and write it as an 8-bit sRGB PNG."""
    from PIL import Image

    display = tonemap(linear, exposure)
    if display.ndim == 3 and display.shape[2] == 1:
        display = display[..., 0]
    pixels = np.round(display * 255.0).astype(np.uint8)
    atomic_write(path, lambda tmp: Image.fromarray(pixels).save(tmp, format="PNG"))


def write_text(path, text: str) -> None:
    atomic_write(path, lambda tmp: Path(tmp).write_text(text))


def write_json(path, data) -> None:
    write_text(path, json.dumps(data, indent=2, sort_keys=True, default=str) + "\n")


def read_json(path) -> dict:
    return json.loads(Path(path).read_text())
