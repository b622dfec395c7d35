"""``render_realtime``: one scene through the GLSL pipeline into a render directory.

Writes ``final.exr``/``final.png``, one EXR per effect buffer (water_mask, reflection,
refraction, fresnel, absorption, caustics, caustic_mask, shadows, solid_mask, position, normal)
and ``meta.json`` (settings, variants, geometry path, GL renderer string, timings, versions).
Arrays are float32, row 0 at the top.

Timing: one cold frame, then ``warm_frames`` warm frames of the same pipeline; the buffers are
read after the last frame (every frame draws the same image). ``meta.json`` holds, in ms:

- ``cold_ms``: building the pipeline (meshes, programs) plus the first frame, which includes
  the driver's shader compilation; ``setup_ms`` is the first part, ``cold_timings`` the first
  frame per pass;
- ``warm_ms``: the median total of the warm frames (``warm_frames_ms``, their list), and
  ``timings``: the per-pass medians of the warm frames; ``total_ms`` equals ``warm_ms``.

Example::

    from scene import load_scene
    meta = render_realtime(load_scene("pool"), "out/pool", size=(256, 256),
                           variants={"fresnel": "schlick"}, geometry="auto")
"""

from __future__ import annotations

import platform
import statistics
import time
from pathlib import Path

import numpy as np

from realtime.context import get_context, is_software, renderer_string
from realtime.errors import RenderError
from realtime.pipeline import Pipeline, read_texture
from realtime.variants import resolve_variants
from scene.files import write_json
from scene.images import write_exr, write_png
from scene.loading import to_dict

GEOMETRIES = ("auto", "tessellation", "grid")
WARM_FRAMES = 5  # warm frames timed after the cold one


def choose_geometry(ctx, geometry: str) -> str:
    """``auto`` means the grid on software rasterisers and tessellation on GPUs."""
    if geometry not in GEOMETRIES:
        raise RenderError(f"unknown geometry {geometry!r}; choose one of {', '.join(GEOMETRIES)}")
    if geometry == "auto":
        return "grid" if is_software(ctx) else "tessellation"
    return geometry


def check_size(size) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in size)
    except (TypeError, ValueError):
        raise RenderError(f"size must be (width, height), got {size!r}") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise RenderError(f"size must be within 1..16384 pixels per side, got {w}x{h}")
    return w, h


def effect_buffers(textures: dict) -> dict[str, np.ndarray]:
    """The contract's buffers from the pipeline's textures."""
    final = read_texture(textures["final_colour"])
    reflection = read_texture(textures["final_reflection"])
    aux = read_texture(textures["refraction_aux"])
    return {
        "final": final[..., :3], "water_mask": final[..., 3],
        "reflection": reflection[..., :3], "fresnel": reflection[..., 3],
        "refraction": read_texture(textures["final_refraction"])[..., :3],
        "absorption": read_texture(textures["final_absorption"])[..., :3],
        "caustics": aux[..., 0] * aux[..., 1], "caustic_mask": aux[..., 1],
        "shadows": aux[..., 2], "solid_mask": aux[..., 3],
        "position": read_texture(textures["final_position"])[..., :3],
        "normal": read_texture(textures["final_normal"])[..., :3],
    }


def check_finite(scene_name: str, buffers: dict[str, np.ndarray]) -> None:
    """Raise ``RenderError`` naming the first buffer with a NaN or an infinity."""
    for name, image in buffers.items():
        bad = ~np.isfinite(image)
        if bad.any():
            raise RenderError(f"the real-time render of {scene_name!r} has {int(bad.sum())} NaN "
                              f"or infinite values in its {name} buffer")


def median_timings(frames: list[dict[str, float]]) -> dict[str, float]:
    """Per-key median of several frames' timings (same keys in every frame)."""
    return {name: statistics.median(frame[name] for frame in frames) for name in frames[0]}


def timing_meta(setup_ms: float, cold: dict[str, float], warm: list[dict[str, float]]) -> dict:
    """The timing entries of ``meta.json`` from the setup time, the cold frame's timings and
    the warm frames' timings (each a dict of pass -> ms with a ``total``)."""
    warm_medians = median_timings(warm)
    return {
        "cold_ms": setup_ms + cold["total"], "setup_ms": setup_ms,
        "cold_timings": {k: v for k, v in cold.items() if k != "total"},
        "warm_ms": warm_medians["total"], "warm_frames_ms": [frame["total"] for frame in warm],
        "timings": {k: v for k, v in warm_medians.items() if k != "total"},
        "total_ms": warm_medians["total"],
    }


def timed_run(ctx, scene, size, variants: dict[str, str], geometry: str, frames: int,
              untimed: int = 0, read=None) -> dict:
    """Build a pipeline and draw its cold frame, ``untimed`` frames, then ``frames`` timed
    ones; returns ``setup_ms`` (construction), ``cold`` and ``warm`` (each frame's timings),
    the pipeline's triangle counts and timing method, and ``read(pipeline)`` after the last
    frame (None without ``read``). The pipeline is released whatever happens."""
    ctx.finish()
    start = time.perf_counter()
    pipeline = Pipeline(ctx, scene, size, variants, geometry)
    try:
        ctx.finish()
        setup_ms = (time.perf_counter() - start) * 1e3
        cold = pipeline.render()
        for _ in range(untimed):
            pipeline.render()
        warm = [pipeline.render() for _ in range(frames)]
        result = read(pipeline) if read is not None else None
    finally:
        pipeline.release()
    return {"setup_ms": setup_ms, "cold": cold, "warm": warm, "read": result,
            "water_triangles": pipeline.gpu.water_triangles,
            "solid_triangles": pipeline.gpu.solid_triangles,
            "timing_method": pipeline.timing_method}


def render_buffers(scene, *, size=None, variants=None, geometry="auto",
                   warm_frames: int = WARM_FRAMES):
    """Render without writing files: (buffers by name, meta dict); one cold frame, then
    ``warm_frames`` (at least 1) timed warm frames."""
    if isinstance(warm_frames, bool) or not isinstance(warm_frames, int) or warm_frames < 1:
        raise RenderError(f"warm_frames must be a positive integer, got {warm_frames!r}")
    ctx = get_context()
    chosen = resolve_variants(variants)
    path = choose_geometry(ctx, geometry)
    size = check_size(size if size is not None else scene.camera.resolution)
    run = timed_run(ctx, scene, size, chosen, path, warm_frames,
                    read=lambda pipeline: effect_buffers(pipeline.frame.textures))
    buffers = run["read"]
    check_finite(scene.name, buffers)
    meta = {
        "renderer": "realtime", "scene": scene.name, "size": list(size),
        "settings": {"realtime": to_dict(scene.realtime), "variants": chosen, "geometry": path,
                     "water_triangles": run["water_triangles"],
                     "solid_triangles": run["solid_triangles"]},
        "variants": chosen, "geometry": path,
        **timing_meta(run["setup_ms"], run["cold"], run["warm"]),
        "timing_method": run["timing_method"],
        "gl": {"renderer": renderer_string(ctx), "version": ctx.info.get("GL_VERSION"),
               "vendor": ctx.info.get("GL_VENDOR")},
        "versions": versions(),
    }
    return buffers, meta


def render_realtime(scene, out_dir, *, size=None, variants=None, geometry="auto",
                    warm_frames: int = WARM_FRAMES) -> dict:
    """Render ``scene`` into ``out_dir`` (created) and return the meta dict."""
    buffers, meta = render_buffers(scene, size=size, variants=variants, geometry=geometry,
                                   warm_frames=warm_frames)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for name, image in buffers.items():
        write_exr(out / f"{name}.exr", image)
    write_png(out / "final.png", buffers["final"])
    write_json(out / "meta.json", meta)
    return meta


def versions() -> dict:
    from importlib.metadata import PackageNotFoundError, version

    result = {"python": platform.python_version(), "numpy": np.__version__}
    for package in ("waterbench", "moderngl"):
        try:
            result[package] = version(package)
        except PackageNotFoundError:
            result[package] = "unknown"
    return result
