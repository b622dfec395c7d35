"""Reading a render directory's buffers strictly: what ``compare`` and the study score.

A buffer is an EXR holding one RGB group (``RGB``, or ``R``, ``G`` and ``B``) or one scalar
channel ``Y``, as ``scene.images.write_exr`` writes them, of at least one pixel, every value
finite. Anything else (a truncated or foreign file, a missing or an extra channel, an empty
image, a NaN or an infinity) is one ``RenderBufferError`` naming the file and the channel, so
that no score is ever computed from it.

Example::

    >>> image = read_buffer("out/rt/fresnel.exr")   # (h, w) or (h, w, 3) float32
"""

from __future__ import annotations

import numpy as np

from scene.errors import UserError
from scene.images import read_exr_channels

LAYOUTS = ({"RGB"}, {"Y"}, {"R", "G", "B"})


class RenderBufferError(UserError):
    """A render buffer that is not what the render-directory contract says."""


class SizeMismatch(RenderBufferError):
    """Buffers of two render directories that differ in size."""


def read_buffer(path) -> np.ndarray:
    channels = read_exr_channels(path)
    names = set(channels)
    if names not in LAYOUTS:
        if "RGB" in names or "Y" in names or {"R", "G", "B"} <= names:
            extra = sorted(names - {"RGB", "Y", "R", "G", "B"}) or sorted(names)
            raise RenderBufferError(f"{path}: channel {extra[0]}: unexpected (a buffer holds "
                                    f"RGB or Y only; found {', '.join(sorted(names)) or 'none'})")
        missing = sorted({"R", "G", "B"} - names) if names & {"R", "G", "B"} else ["Y"]
        raise RenderBufferError(f"{path}: channel {missing[0]}: missing (a buffer holds RGB or "
                                f"Y; found {', '.join(sorted(names)) or 'none'})")
    if names == {"R", "G", "B"}:
        image = np.stack([np.asarray(channels[c], np.float32) for c in "RGB"], -1)
        channel = "RGB"
    else:
        channel = next(iter(names))
        image = np.asarray(channels[channel], np.float32)
    if image.ndim not in (2, 3) or image.shape[0] == 0 or image.shape[1] == 0:
        raise RenderBufferError(f"{path}: channel {channel}: an empty image {image.shape}")
    if channel == "RGB" and (image.ndim != 3 or image.shape[2] != 3):
        raise RenderBufferError(f"{path}: channel RGB: expected 3 components, got shape "
                                f"{image.shape}")
    bad = int(np.count_nonzero(~np.isfinite(image)))
    if bad:
        raise RenderBufferError(f"{path}: channel {channel}: {bad} pixel values are NaN or "
                                "infinite")
    return image


def check_same_size(dirs, stems) -> None:
    """Every named buffer of the render directories ``dirs`` is readable (``read_buffer``) and
    of one size across them; otherwise one ``RenderBufferError`` naming both files."""
    from pathlib import Path

    for stem in sorted(stems):
        first = None
        for directory in dirs:
            path = Path(directory) / f"{stem}.exr"
            shape = read_buffer(path).shape[:2]
            if first is None:
                first = (path, shape)
            elif shape != first[1]:
                raise SizeMismatch(f"{path}: {shape[1]}x{shape[0]} pixels, but {first[0]} has "
                                  f"{first[1][1]}x{first[1][0]}; render both at one --size")
