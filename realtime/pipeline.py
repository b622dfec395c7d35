"""The real-time pipeline: seven passes over one frame, timed one by one (eight with the
``area_ratio`` caustics, and the trapped light's, which works once per scene, with a trapping
variant).

Passes run in this order (each declares the textures it reads and writes): trapped light (only
with a trapping variant) -> water surface
(grid path: displaced vertices) -> shadow map -> caustic map -> photon caustics (only with
``area_ratio`` caustics, which leave the caustic map undrawn) -> reflection -> refraction ->
water depth -> final.
The water grid's triangles are a pixel or two each, and a software rasteriser spends nearly all
of a grid draw setting them up; so on the grid path the surface point behind each texel
(caustic map) or pixel (water depth) is found by tracing a ray through the displaced grid's own
triangles (``passes/water_trace.py``), and the tessellation path rasterises the patches. Full-
screen draws then shade those points once each (caustic map, final); the refraction pass shades
only the nearest solid per pixel (after a depth pre-pass).
On a hardware GL the times come from GL timer queries; on software rasterisers (whose timer
queries return nothing useful) from the CPU clock around ``ctx.finish()``.

Example::

    pipeline = Pipeline(ctx, scene, (512, 512), resolve_variants(None), "grid")
    timings_ms = pipeline.render()
    final = read_texture(pipeline.frame.textures["final_colour"])
"""

from __future__ import annotations

import time

import numpy as np

from realtime.context import is_software
from realtime.errors import RenderError
from realtime.gpu_scene import GpuScene, wave_uniforms
from realtime.passes import (
    CausticMapPass,
    FinalPass,
    PhotonCausticsPass,
    ReflectionPass,
    RefractionPass,
    ShadowMapPass,
    TrappedLightPass,
    WaterDepthPass,
    WaterSurfacePass,
)
from realtime.passes.base import Frame
from realtime.transforms import box_corners, camera_matrices, sun_matrices

PASSES = (TrappedLightPass, WaterSurfacePass, ShadowMapPass, CausticMapPass, PhotonCausticsPass,
          ReflectionPass, RefractionPass, WaterDepthPass, FinalPass)


def frame_matrices(scene, size, solid_positions: np.ndarray) -> dict:
    amplitude = sum(w.amplitude for w in scene.water.waves)
    hx, hz = scene.pool.size[0] / 2.0, scene.pool.size[1] / 2.0
    level = scene.water.level
    water_box = box_corners((-hx, level - amplitude, -hz), (hx, level + amplitude, hz))
    lo = np.minimum(solid_positions.min(axis=0), water_box.min(axis=0))
    hi = np.maximum(solid_positions.max(axis=0), water_box.max(axis=0))
    everything = box_corners(lo, hi)
    view, proj, near, far = camera_matrices(scene.camera, size, everything)
    caustic = sun_matrices(scene.sun.direction, water_box)
    origin, step_x, step_y = still_water_texels(caustic, scene.realtime.caustic_map_size, level)
    return {
        "still_origin": origin, "still_step_x": step_x, "still_step_y": step_y,
        "camera_view_proj": proj @ view, "eye": tuple(scene.camera.position),
        "eye_forward": tuple(-view[2, :3]), "near": near, "far": far,
        "sun_view_proj": sun_matrices(scene.sun.direction, everything),
        "caustic_view_proj": caustic,
    }


def program_constants(scene) -> dict:
    """What the scene fixes in every program: the number of waves (lib/waves.glsl)."""
    return {"WAVE_COUNT": len(scene.water.waves)}


def check_order(passes) -> None:
    """Every pass reads only what an earlier pass wrote (a wiring mistake is a bug)."""
    written: set[str] = set()
    for p in passes:
        missing = set(p.reads) - written
        if missing:
            raise RuntimeError(f"pass {p.name} reads {sorted(missing)} before any pass writes it")
        written.update(p.writes)


def still_water_texels(view_proj: np.ndarray, n: int, level: float):
    """Where the sun's ray through the centre of caustic texel (0, 0) meets still water, and
    how that point moves per texel along x and y (the map is orthographic, so it is affine)."""
    inverse = np.linalg.inv(view_proj)

    def point(tx, ty):
        ndc = (np.array([tx, ty]) + 0.5) / n * 2.0 - 1.0
        a, b = (inverse @ np.array([ndc[0], ndc[1], z, 1.0]) for z in (-1.0, 1.0))
        a, b = a[:3] / a[3], b[:3] / b[3]
        return a + (b - a) * (level - a[1]) / (b[1] - a[1])

    origin = point(0, 0)
    return tuple(origin), tuple(point(1, 0) - origin), tuple(point(0, 1) - origin)


class Pipeline:
    """All passes of one scene at one size with one set of variants, ready to render."""

    def __init__(self, ctx, scene, size, variants: dict[str, str], geometry: str):
        self.ctx = ctx
        self.gpu = GpuScene(ctx, scene, geometry)
        vertices = np.frombuffer(self.gpu.solid_vbo.read(), np.float32).reshape(-1, 9)
        self.solid_positions = vertices[:, :3].astype(np.float64)  # the camera's depth range
        self.frame = Frame(ctx, self.gpu, variants, tuple(size),
                           frame_matrices(scene, size, self.solid_positions),
                           constants=program_constants(scene))
        self.passes = [cls() for cls in PASSES if cls.used(variants)]
        check_order(self.passes)
        for p in self.passes:
            p.setup(self.frame)
        self.use_queries = not is_software(ctx)
        self.timing_method = "gl_timer_query" if self.use_queries else "cpu_after_finish"

    def render(self) -> dict[str, float]:
        """Run every pass once; returns milliseconds per pass and ``total``."""
        timings = {}
        self.ctx.finish()
        start = time.perf_counter()
        for p in self.passes:
            if self.use_queries:
                query = self.ctx.query(time=True)
                with query:
                    p.run(self.frame)
                timings[p.name] = query.elapsed / 1e6
                query.release()
            else:
                t0 = time.perf_counter()
                p.run(self.frame)
                self.ctx.finish()
                timings[p.name] = (time.perf_counter() - t0) * 1e3
        self.ctx.finish()
        timings["total"] = (time.perf_counter() - start) * 1e3
        return timings

    def update_view(self, scene) -> None:
        """Take ``scene``'s camera and ``water.time`` for the next ``render`` (its meshes,
        materials, knobs and number of waves must be those the pipeline was built with): the
        wave uniforms and the camera matrices are recomputed, nothing is rebuilt."""
        built_for = self.frame.constants["WAVE_COUNT"]
        if len(scene.water.waves) != built_for:
            raise RenderError(f"the pipeline was built for {built_for} waves, the scene has "
                              f"{len(scene.water.waves)}: build a new one")
        self.gpu.scene = scene
        self.gpu.uniforms.update(wave_uniforms(scene.water))
        self.frame.matrices.update(frame_matrices(scene, self.frame.size, self.solid_positions))

    def release(self) -> None:
        self.frame.release()
        self.gpu.release()


def read_texture(texture) -> np.ndarray:
    """A float texture as an (h, w, 4) float32 array, row 0 at the top; depth as (h, w)."""
    w, h = texture.size
    if texture.depth:
        data = np.frombuffer(texture.read(alignment=1), np.float32).reshape(h, w)
    else:
        data = np.frombuffer(texture.read(), np.float32).reshape(h, w, texture.components)
    return np.ascontiguousarray(data[::-1])
