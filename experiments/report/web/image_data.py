"""Image data a report page loads from ``file://``: one classic script per array.

A page opened from ``file://`` cannot fetch files, so every array is a small script that
registers itself on the page: ``reportData.add("<key>", {...})`` with the height, width,
channels, the element type (``f16``: IEEE half floats, ``u8``: bytes) and the little-endian
bytes deflated (zlib, which the browser's ``DecompressionStream("deflate")`` inflates) and
base64-encoded. Half floats keep HDR radiance (up to 65504; larger values are clipped there)
with a relative precision of about 1e-3; masks are bytes. ``static/data.js`` decodes them.

Example::

    >>> write_array_script(Path("report/data/x.js"), "x", np.ones((4, 4, 3)))
    >>> decode_record(encode_array(np.ones((2, 2))))  # the inverse, as the page decodes it
"""

from __future__ import annotations

import base64
import json
import zlib
from pathlib import Path

import numpy as np

from scene.files import write_text

HALF_MAX = 65504.0  # the largest finite half float
KINDS = {"f16": np.dtype("<f2"), "u8": np.dtype("u1")}


def encode_array(array, kind: str = "f16") -> dict:
    """The record of a (h, w) or (h, w, c) array: ``h``, ``w``, ``c``, ``type``, ``data``."""
    array = np.asarray(array)
    if array.ndim == 2:
        array = array[..., None]
    if array.ndim != 3:
        raise ValueError(f"an image array is (h, w) or (h, w, c), not {array.shape}")
    if kind == "f16":
        values = np.clip(np.nan_to_num(np.asarray(array, np.float64), nan=0.0), -HALF_MAX,
                         HALF_MAX)
    else:
        values = np.clip(np.asarray(array, np.float64), 0, 255).round()
    raw = np.ascontiguousarray(values.astype(KINDS[kind])).tobytes()
    h, w, c = array.shape
    return {"h": h, "w": w, "c": c, "type": kind,
            "data": base64.b64encode(zlib.compress(raw, 9)).decode("ascii")}


def decode_record(record: dict) -> np.ndarray:
    """The (h, w, c) array of a record, decoded as the page decodes it."""
    raw = zlib.decompress(base64.b64decode(record["data"]))
    values = np.frombuffer(raw, KINDS[record["type"]])
    return values.reshape(record["h"], record["w"], record["c"])


def array_script(key: str, record: dict) -> str:
    """The script text that registers ``record`` under ``key``."""
    return f"reportData.add({json.dumps(key)}, {json.dumps(record, separators=(',', ':'))});\n"


def write_array_script(path: Path, key: str, array, kind: str = "f16") -> None:
    write_text(path, array_script(key, encode_array(array, kind)))


def write_json_script(path: Path, key: str, value) -> None:
    """A script that registers a JSON value (the render settings of an image) under ``key``."""
    text = json.dumps(value, sort_keys=True, default=str)  # NaN and Infinity are JS names
    write_text(path, f"reportData.addJSON({json.dumps(key)}, {text});\n")
