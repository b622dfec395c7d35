"""Lock files: one owner at a time for a study's output folder and for each render.

A lock is a small JSON file ``{"pid", "host", "started", "what"}`` created atomically (written
under a temporary name, then hard-linked to its final name, which fails when the name exists),
so that a reader never sees half of one. A lock whose owner is gone (same host, no such pid)
or that cannot be read is stale: the next taker removes it and takes the lock. A lock held on
another host is never taken over.

- ``StudyLock(out_dir)``: held for the whole of ``study run``; a second run on the same folder
  fails at once with ``LockedError``, one line naming the lock file, its pid and host.
- ``claim(path)`` / ``release(path)``: the per-render claim of ``experiments.runs.cache``; a worker
  that finds a render claimed by a live owner waits for it instead of rendering it too.

Example::

    >>> with StudyLock("results/smoke"):
    ...     run_study(...)
"""

from __future__ import annotations

import json
import os
import socket
import tempfile
import time
from pathlib import Path

from scene.errors import UserError

STUDY_LOCK = ".lock"


class LockedError(UserError):
    """Another live process holds the lock."""


def owner_record(what: str) -> dict:
    return {"pid": os.getpid(), "host": socket.gethostname(), "started": time.time(),
            "what": what}


def read_owner(path) -> dict | None:
    """The owner recorded in a lock file; None if there is none or it cannot be read."""
    try:
        owner = json.loads(Path(path).read_bytes().decode("utf-8"))
    except (OSError, UnicodeDecodeError, ValueError):
        return None
    if not isinstance(owner, dict) or not isinstance(owner.get("pid"), int):
        return None
    return owner


def owner_alive(owner: dict | None) -> bool:
    if owner is None:
        return False
    if owner.get("host") != socket.gethostname():
        return True  # cannot tell; never take over another machine's lock
    return process_alive(owner["pid"])


def process_alive(pid: int) -> bool:
    """Whether a process of this machine with that pid is running (not a zombie)."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return _not_zombie(pid)


def _not_zombie(pid: int) -> bool:
    try:
        status = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return True
    return status.rsplit(")", 1)[-1].split()[0] != "Z"


def try_create(path, what: str) -> bool:
    """Create the lock file with this process as owner; False if it exists."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".new", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as handle:
            json.dump(owner_record(what), handle)
        try:
            os.link(tmp, path)
        except FileExistsError:
            return False
        return True
    finally:
        os.unlink(tmp)


def remove_if_stale(path) -> bool:
    """Remove the lock when its owner is gone; True if it is gone now."""
    path = Path(path)
    owner = read_owner(path)
    if owner_alive(owner):
        return False
    aside = path.with_name(f".{path.name}.stale.{os.getpid()}")
    try:
        os.rename(path, aside)
    except FileNotFoundError:
        return True
    moved = read_owner(aside)
    if owner_alive(moved) and moved != owner:  # a live taker got there between the two
        os.rename(aside, path)
        return False
    aside.unlink(missing_ok=True)
    return True


def claim(path, what: str) -> bool:
    """Take the lock (recovering a stale one); False while a live owner holds it."""
    for _ in range(3):
        if try_create(path, what):
            return True
        if not remove_if_stale(path):
            return False
    return False


def release(path) -> None:
    owner = read_owner(path)
    if owner is not None and owner.get("pid") == os.getpid() \
            and owner.get("host") == socket.gethostname():
        Path(path).unlink(missing_ok=True)


class StudyLock:
    """Held while a study runs in ``out_dir``; ``LockedError`` if another run holds it."""

    def __init__(self, out_dir):
        self.path = Path(out_dir) / STUDY_LOCK

    def __enter__(self):
        if not claim(self.path, "study run"):
            owner = read_owner(self.path) or {}
            raise LockedError(f"{self.path}: the output folder is locked by another `study "
                              f"run` (pid {owner.get('pid', '?')} on host "
                              f"{owner.get('host', '?')}); wait for it to finish, or delete "
                              "the lock file if that process is gone")
        return self

    def __exit__(self, *exc) -> None:
        release(self.path)
