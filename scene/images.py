"""Image files at the edges: linear float EXR, display PNG, and the one tone map.

Every image is written atomically (``scene.files.atomic_write``): to a temporary name beside
its target, then renamed.
"""

from __future__ import annotations

import contextlib
import os
import threading

import numpy as np

from scene.files import UnreadableFileError, atomic_write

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


def read_exr_channels(path) -> dict[str, np.ndarray]:
    """Every channel (group) of an EXR, e.g. ``{"RGB": (h, w, 3)}``; a file OpenEXR cannot
    read (missing, truncated, not an EXR, an empty data window) is one ``UnreadableFileError``.
    OpenEXR's own messages on stderr are kept out of the terminal."""
    import OpenEXR

    try:
        with _quiet_stderr(), OpenEXR.File(str(path)) as exr:
            return {name: np.array(c.pixels) for name, c in exr.channels().items()}
    except (OSError, RuntimeError, ValueError, TypeError, MemoryError) as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise UnreadableFileError(f"{path}: not a readable EXR ({reason[:160]})") from None


def read_exr(path) -> np.ndarray:
    """Read an EXR written by ``write_exr`` (or Mitsuba): (h, w, 3) RGB or (h, w) scalar."""
    channels = read_exr_channels(path)
    if "RGB" in channels:
        return np.array(channels["RGB"], np.float32)
    if "Y" in channels:
        return np.array(channels["Y"], np.float32)
    if all(c in channels for c in "RGB"):
        return np.stack([np.array(channels[c], np.float32) for c in "RGB"], -1)
    if not channels:
        raise UnreadableFileError(f"{path}: an EXR without channels")
    return np.array(next(iter(channels.values())), np.float32)


def write_png(path, linear, exposure: float = DEFAULT_EXPOSURE) -> None:
    """Tone-map a linear image and write it as an 8-bit sRGB PNG."""
    display = tonemap(linear, exposure)
    if display.ndim == 3 and display.shape[2] == 1:
        display = display[..., 0]
    write_display_png(path, display)


def write_display_png(path, display) -> None:
    """An image already display-encoded in [0, 1] (no tone map) as an 8-bit PNG."""
    from PIL import Image

    pixels = np.round(np.clip(display, 0.0, 1.0) * 255.0).astype(np.uint8)
    atomic_write(path, lambda tmp: Image.fromarray(pixels).save(tmp, format="PNG"))


_STDERR_LOCK = threading.Lock()


@contextlib.contextmanager
def _quiet_stderr():
    """Send what C libraries print on file descriptor 2 to nowhere, for a moment."""
    with _STDERR_LOCK:
        try:
            saved = os.dup(2)
        except OSError:  # no stderr at all
            yield
            return
        try:
            with open(os.devnull, "w") as null:
                os.dup2(null.fileno(), 2)
                yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)
