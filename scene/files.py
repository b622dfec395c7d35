"""Files at the edges: JSON and text, each written atomically, and the one error for a file
that cannot be read.

Every file is written to a temporary name beside its target and renamed, so an interrupted
write never leaves a half-written file under the final name. A file that is missing, truncated
or not in its format is an ``UnreadableFileError`` naming it (a ``UserError``: one line).

Example::

    write_json(out / "meta.json", {"renderer": "realtime"})
    read_json(out / "meta.json")["renderer"]        # "realtime"
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from scene.errors import UserError


class UnreadableFileError(UserError):
    """An image or JSON file that cannot be read (missing, truncated, not that format): names
    it."""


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


def write_text(path, text: str) -> None:
    atomic_write(path, lambda tmp: Path(tmp).write_text(text))


def write_json(path, data) -> None:
    write_text(path, json.dumps(data, indent=2, sort_keys=True, default=str) + "\n")


def read_json(path) -> dict:
    """Parse a JSON file; one that is missing, not UTF-8 or not JSON is an ``UnreadableFileError``
    naming it."""
    try:
        return json.loads(Path(path).read_bytes().decode("utf-8"))
    except OSError as error:
        raise UnreadableFileError(f"{path}: {error.strerror or error}") from None
    except (UnicodeDecodeError, ValueError, RecursionError) as error:
        raise UnreadableFileError(f"{path}: not a JSON file ({str(error)[:120]})") from None
