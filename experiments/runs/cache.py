"""Content-addressed render cache: one directory per render, named by a hash of its inputs.

A render's key hashes everything that determines it: the resolved scene (as a dict, minus the
free-text description; minus the ``realtime`` knobs for the reference, which ignores them),
the image size, the renderer's options (variants and geometry, or quality and seed) and a code
version hash of the renderer's and the scene package's source files. A render is made in a
temporary directory under ``CACHE/.partial`` and renamed to ``CACHE/<renderer>-<key>`` only when
complete, so the cache never holds a half-written render; an interrupted run leaves at most a
partial directory, removed by the next run.

A cached render is trusted only when its ``meta.json`` parses and every file its manifest
(``meta["files"]``: name -> bytes) lists is there at that size; a folder that fails (a
truncated EXR, a meta.json that does not parse) is reported on stderr in one line, moved
aside and rendered again. Each render is claimed first (``CACHE/.partial/.claim-<name>``, a
lock file of ``experiments.runs.lock``): a second worker asked for a render that a live one is
making waits for it rather than render it twice. Each render's ``meta.json`` holds the whole
resolved scene and its options, and ``scene.toml`` beside it (``experiments.runs.reproduce``).

``execute_render(spec, cache_dir)`` is the unit of work every executor runs (in this process,
in a local worker process, or on a dask worker): it must stay a picklable top-level function.

Example::

    >>> spec = render_spec("reference", scene, (96, 96), {"quality": "preview", "seed": 0})
    >>> meta = execute_render(spec, "results/smoke/renders")
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

import realtime
import reference
from experiments.runs import lock
from experiments.runs.reproduce import scene_record, write_scene_file
from scene.errors import UserError
from scene.files import UnreadableFileError, read_json, write_json
from scene.loading import scene_from_dict, to_dict

PACKAGE_ROOT = Path(__file__).resolve().parents[2]
_SOURCE_SUFFIXES = (".py", ".glsl", ".toml")
_RENDERER_PACKAGES = {"realtime": ("realtime", "scene"), "reference": ("reference", "scene")}
PARTIAL = ".partial"
CLAIM_PREFIX = ".claim-"  # CACHE/.partial/.claim-<renderer>-<key>: who is making it
CLAIM_POLL_S = 0.2
# Sources of a renderer package that never change a render's pixels, so editing them keeps the
# cache valid: what chooses what to render (a render's spec already holds what they chose: the
# variants; the resolved scene that reading and checking a scene file gave), the memory
# estimates that refuse a render before it starts, the benchmarks, and the shipped scene files
# (a render's spec holds the scene it rendered).
NOT_RENDERING = {Path("realtime/presets.py"), Path("scene/loading.py"),
                 Path("scene/tomlfile.py"), Path("scene/renderable.py"),
                 Path("scene/memory_budget.py"), Path("reference/memory.py"),
                 Path("realtime/texture_memory.py"), Path("reference/bench.py"),
                 Path("realtime/bench.py"), Path("scene/scenes"), Path("scene/derived_keys.py"),
                 Path("reference/validation.py")}


@functools.cache
def code_version(renderer: str) -> str:
    """Hash of the source files (.py, .glsl, .toml) of a renderer and of ``scene``."""
    digest = hashlib.sha256()
    for package in _RENDERER_PACKAGES[renderer]:
        root = PACKAGE_ROOT / package
        for path in sorted(p for p in root.rglob("*") if p.suffix in _SOURCE_SUFFIXES):
            relative = path.relative_to(PACKAGE_ROOT)
            if "__pycache__" in path.parts or NOT_RENDERING & {relative, *relative.parents}:
                continue
            digest.update(str(relative).encode())
            digest.update(b"\0")
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def modules_version(*modules) -> str:
    """Hash of the source files of the given modules, so that editing one recomputes what
    it made."""
    digest = hashlib.sha256()
    for module in modules:
        digest.update(Path(module.__file__).read_bytes())
    return digest.hexdigest()[:16]


def content_key(data) -> str:
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def render_spec(renderer: str, scene, size: tuple[int, int], options: dict) -> dict:
    """The JSON-able description of one render, with its cache key."""
    scene_dict = to_dict(scene)
    scene_dict.pop("description", None)
    if renderer == "reference":
        scene_dict.pop("realtime", None)
    scene_dict["camera"]["resolution"] = list(size)
    spec = {"renderer": renderer, "scene": scene_dict, "size": list(size),
            "options": dict(sorted(options.items())), "code": code_version(renderer)}
    spec["key"] = content_key(spec)
    return spec


def render_dir(cache_dir, spec: dict) -> Path:
    return Path(cache_dir) / f"{spec['renderer']}-{spec['key']}"


def damage(path) -> str | None:
    """Why the render folder ``path`` cannot be trusted, or None when it is complete."""
    path = Path(path)
    try:
        meta = read_json(path / "meta.json")
    except UnreadableFileError as error:
        return str(error).removeprefix(f"{path}/")
    if not isinstance(meta, dict):
        return "meta.json: not a JSON object"
    files = meta.get("files")
    if isinstance(files, dict):
        for name, size in sorted(files.items()):
            try:
                actual = (path / name).stat().st_size
            except OSError:
                return f"{name}: missing"
            if actual != size:
                return f"{name}: {actual} bytes, {size} expected (truncated or rewritten)"
    else:  # written before manifests: every buffer must at least hold something
        for exr in sorted(path.glob("*.exr")):
            if exr.stat().st_size == 0:
                return f"{exr.name}: empty"
    return None


def is_cached(cache_dir, spec: dict) -> bool:
    """Whether the render is in the cache and complete; a damaged one is reported, moved
    aside and counts as not cached."""
    final = render_dir(cache_dir, spec)
    if not final.exists():
        return False
    reason = damage(final)
    if reason is None:
        return True
    discard(cache_dir, final, reason)
    return False


def discard(cache_dir, final: Path, reason: str) -> None:
    print(f"waterbench: cache: {final}: {reason}; rendering it again", file=sys.stderr)
    partial_root = Path(cache_dir) / PARTIAL
    partial_root.mkdir(parents=True, exist_ok=True)
    aside = partial_root / f"{final.name}.damaged.{os.getpid()}.{time.time_ns()}"
    try:
        os.rename(final, aside)
    except FileNotFoundError:
        return
    shutil.rmtree(aside, ignore_errors=True)


def read_meta(cache_dir, spec: dict) -> dict:
    return read_json(render_dir(cache_dir, spec) / "meta.json")


class RenderFailed(UserError):
    """A renderer refused a render (bad scene, no GL context, NaN ...): one picklable line;
    ``reason`` is the renderer's own message, without the render's name."""

    def __init__(self, message: str, reason: str | None = None):
        super().__init__(message, message if reason is None else reason)

    def __str__(self) -> str:
        return self.args[0]

    @property
    def reason(self) -> str:
        return self.args[1]


def execute_render(spec: dict, cache_dir: str, threads: int | None = None) -> dict:
    """Render ``spec`` into the cache unless it is there already; returns its meta dict.

    ``threads`` caps the threads of llvmpipe and Dr.Jit in this process (several workers on
    one machine); it takes effect before the process's first render. A renderer's
    ``UserError`` comes back as ``RenderFailed`` (it must cross process boundaries).
    """
    try:
        return _execute_render(spec, cache_dir, threads)
    except UserError as error:
        raise RenderFailed(f"{spec['renderer']} render {spec.get('label', spec['key'])}: "
                           f"{error}", str(error)) from None


def _execute_render(spec: dict, cache_dir: str, threads: int | None) -> dict:
    final = render_dir(cache_dir, spec)
    claim = Path(cache_dir) / PARTIAL / f"{CLAIM_PREFIX}{final.name}"
    while True:
        if is_cached(cache_dir, spec):
            return read_json(final / "meta.json")
        if lock.claim(claim, f"render {final.name}"):
            break
        time.sleep(CLAIM_POLL_S)  # a live worker is making this render: wait for it
    try:
        if is_cached(cache_dir, spec):  # finished between the check and the claim
            return read_json(final / "meta.json")
        return _render_into_cache(spec, cache_dir, threads, final)
    finally:
        lock.release(claim)


def _render_into_cache(spec: dict, cache_dir: str, threads: int | None, final: Path) -> dict:
    if threads:
        os.environ.setdefault("LP_NUM_THREADS", str(threads))
    partial_root = Path(cache_dir) / PARTIAL
    partial_root.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f"{final.name}.{os.getpid()}.", dir=partial_root))
    try:
        scene = scene_from_dict(spec["scene"], f"render {spec['key']}")
        size = tuple(spec["size"])
        options = spec["options"]
        start = time.perf_counter()
        if spec["renderer"] == "realtime":
            meta = realtime.render_realtime(scene, work, size=size, variants=options["variants"],
                                            geometry=options["geometry"])
        else:
            if threads:
                import drjit

                drjit.set_thread_count(threads)
            meta = reference.render_reference(scene, work, size=size,
                                              quality=options["quality"], seed=options["seed"])
        wall_s = time.perf_counter() - start
        write_json(work / "spec.json", {**spec, "wall_s": wall_s})
        write_scene_file(work, scene, size)
        meta = dict(meta)
        meta.setdefault("total_ms", wall_s * 1000.0)
        meta.update(scene_record(scene, size, options))
        meta["files"] = {p.name: p.stat().st_size for p in sorted(work.iterdir())
                         if p.is_file() and p.name != "meta.json"}
        # meta.json last: its presence marks a complete render.
        write_json(work / "meta.json", meta)
        try:
            os.rename(work, final)
        except OSError:
            if damage(final) is not None:
                raise
        return meta
    finally:
        if work.exists():
            shutil.rmtree(work, ignore_errors=True)


def clean_partials(cache_dir) -> int:
    """Remove partial renders and render claims left by processes that no longer run;
    returns how many partial renders went."""
    root = Path(cache_dir) / PARTIAL
    removed = 0
    for path in root.glob("*") if root.is_dir() else ():
        if path.name.startswith(CLAIM_PREFIX):
            lock.remove_if_stale(path)
            continue
        if path.name.startswith("."):  # a lock file being written, or one set aside
            if time.time() - path.stat().st_mtime > 60.0:
                path.unlink(missing_ok=True)
            continue
        try:
            pid = int(path.name.split(".")[1])
        except (IndexError, ValueError):
            pid = -1
        if lock.process_alive(pid):
            continue
        shutil.rmtree(path, ignore_errors=True)
        removed += 1
    return removed

