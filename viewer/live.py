"""A live frame source: one persistent real-time pipeline whose time, camera and variants
change between frames, for the interactive viewer and the demonstration video.

``LiveView(ctx, scene, (width, height), variants, geometry)`` builds the pipeline of
``realtime.pipeline`` once per variant set (programs, meshes and render targets; a set seen
before is reused). ``set_time`` (seconds) and ``set_camera`` (metres, degrees) only change
uniforms and matrices. ``draw()`` renders one frame and returns milliseconds per pass and
``"total"``; ``image(view)`` gives float32 (h, w, 3) display RGB in [0, 1], row 0 on top, for
each of ``VIEWS``:

- ``final``: the final image tone-mapped exactly as ``final.png`` (``scene.images.tonemap``);
- ``reflection``, ``refraction``: the radiance buffers, tone-mapped the same way;
- ``fresnel``, ``absorption`` (RGB), ``caustics``, ``shadows``: the buffers divided by the
  effect's ``value_range`` and clamped, in grey, as the study's crops figure shows them;
- ``caustic_map``: the light-space caustic texture itself, refracted direction x and z mapped
  from [-1, 1] to red and green, water coverage in blue (where no chosen variant needs the
  caustic map and one needs the photon map, as ``area_ratio`` caustics do, the photon
  irradiance map E / E_sun over 4, in grey; ``realtime.variants.NEEDS``); ``shadow_map``:
  the sun's depth texture in grey. Both are resampled (nearest texel) to the view's size;
- ``wireframe``: ``final`` with the displaced water's triangle edges blended over it.

``buffers()`` returns the render directory's linear buffers (``realtime.render.effect_buffers``),
the same arrays ``render_buffers`` gives for the same scene, size, variants, time and camera.

Example::

    live = LiveView(get_context(), load_scene("pool"), (256, 256), {"fresnel": "schlick"})
    live.set_time(1.5)
    live.set_camera((0.0, 3.0, 6.0), (0.0, 0.0, 0.0), fov_deg=50.0)
    timings_ms = live.draw()
    rgb = live.image("caustics")
    live.release()
"""

from __future__ import annotations

import dataclasses

import numpy as np

from realtime.glsl import preprocess
from realtime.gpu_scene import set_uniforms
from realtime.passes.base import water_stages
from realtime.pipeline import Pipeline, read_texture
from realtime.presets import preset_names, resolve_preset
from realtime.render import check_finite, check_size, choose_geometry, effect_buffers
from realtime.variants import resolve_variants, variant_needs
from scene.images import tonemap

VIEWS: tuple[str, ...] = ("final", "reflection", "refraction", "fresnel", "absorption",
                          "caustics", "shadows", "caustic_map", "shadow_map", "wireframe")
TONE_MAPPED = {"final": "final", "reflection": "reflection", "refraction": "refraction"}
SCALAR_RANGES = {"fresnel": 1.0, "absorption": 1.0, "caustics": 4.0, "shadows": 1.0}
PHOTON_MAP_RANGE = 4.0  # E / E_sun shown as white
MAX_CACHED_PIPELINES = 4  # variant sets kept built; the oldest is released beyond this
WIRE_COLOUR = (0.05, 0.9, 0.35)  # linear RGB of the wireframe lines
WIRE_OPACITY = 0.5  # the grid is often denser than the pixels: the shading shows through
WIRE_FRAGMENT = """#version 450 core
in vec3 v_position;
uniform vec4 wire_colour;
layout(location = 0) out vec4 out_colour;
void main() { out_colour = wire_colour; }
"""


def resolve_any(variants) -> dict[str, str]:
    """A preset name (``"seed"``, ``"best"``) or an effect -> variant dict -> every effect."""
    if isinstance(variants, str):
        return resolve_preset(variants)
    return resolve_variants(variants)


class LiveView:
    """One persistent real-time pipeline whose time, camera and variants change between frames
    without rebuilding what did not change (programs and meshes are built once per variant set)."""

    def __init__(self, ctx, scene, size: tuple[int, int], variants: dict[str, str] | None = None,
                 geometry: str = "auto"):
        self.ctx = ctx
        self.scene = scene
        self.size = check_size(size)
        self.geometry = choose_geometry(ctx, geometry)
        self.variants = resolve_any(variants)
        self._pipelines: dict[tuple, Pipeline] = {}
        self._wire = None  # (program, framebuffer, colour texture), built on first use
        self.pipeline = self._pipeline_for(self.variants)

    # -- state ------------------------------------------------------------------------------
    def set_time(self, seconds: float) -> None:
        """Water time t (s) of the wave model for the next ``draw``."""
        water = dataclasses.replace(self.scene.water, time=float(seconds))
        self.scene = dataclasses.replace(self.scene, water=water)

    def set_camera(self, position, look_at, fov_deg: float | None = None) -> None:
        """Eye position and the point looked at (m), optionally the vertical field of view."""
        camera = dataclasses.replace(
            self.scene.camera, position=tuple(float(v) for v in position),
            target=tuple(float(v) for v in look_at),
            fov_deg=float(fov_deg) if fov_deg is not None else self.scene.camera.fov_deg)
        self.scene = dataclasses.replace(self.scene, camera=camera)

    def set_variants(self, variants) -> None:
        """Switch to another variant set: a dict (unnamed effects: ``seed``) or a preset name
        of ``realtime.presets`` (``seed``, ``best``)."""
        if isinstance(variants, str) and variants not in preset_names():
            resolve_preset(variants)  # raises the one-line VariantError
        self.variants = resolve_any(variants)
        self.pipeline = self._pipeline_for(self.variants)

    def _pipeline_for(self, variants: dict[str, str]) -> Pipeline:
        key = tuple(sorted(variants.items()))
        if key not in self._pipelines:
            if len(self._pipelines) >= MAX_CACHED_PIPELINES:
                oldest = next(iter(self._pipelines))
                self._pipelines.pop(oldest).release()
            self._pipelines[key] = Pipeline(self.ctx, self.scene, self.size, dict(variants),
                                            self.geometry)
        else:  # most recently used last
            self._pipelines[key] = self._pipelines.pop(key)
        return self._pipelines[key]

    # -- frames -----------------------------------------------------------------------------
    def draw(self) -> dict[str, float]:
        """Render one frame at the current time, camera and variants; ms per pass, ``total``."""
        self.pipeline.update_view(self.scene)
        return self.pipeline.render()

    def buffers(self) -> dict[str, np.ndarray]:
        """The last frame's linear effect buffers, as a render directory holds them."""
        return effect_buffers(self.pipeline.frame.textures)

    def image(self, view: str = "final") -> np.ndarray:
        """The last frame as display RGB, float32 (h, w, 3) in [0, 1], row 0 on top."""
        if view not in VIEWS:
            raise ValueError(f"unknown view {view!r}; views are {', '.join(VIEWS)}")
        textures = self.pipeline.frame.textures
        if view in ("final", "wireframe"):
            source = textures["final_colour"] if view == "final" else self._wireframe()
            linear = read_texture(source)[..., :3]
            check_finite(self.scene.name, {"final": linear})  # a NaN is an error, not black
            shown = tonemap(linear)
        elif view in TONE_MAPPED:
            shown = tonemap(effect_buffers(textures)[TONE_MAPPED[view]])
        elif view in SCALAR_RANGES:
            scalar = effect_buffers(textures)[view]
            shown = grey(np.clip(scalar / SCALAR_RANGES[view], 0.0, 1.0))
        elif view == "shadow_map":
            shown = grey(read_texture(textures["shadow_depth"]))
        else:
            shown = self._caustic_map_display(textures)
        if shown.shape[:2] != (self.size[1], self.size[0]):
            shown = resample_nearest(shown, (self.size[1], self.size[0]))
        return np.ascontiguousarray(shown, dtype=np.float32)

    def _caustic_map_display(self, textures) -> np.ndarray:
        needs = variant_needs(self.variants)
        if "caustic_map" not in needs and "photon_map" in needs:
            irradiance = read_texture(textures["photon_irradiance"])[..., 0]
            return grey(np.clip(irradiance / PHOTON_MAP_RANGE, 0.0, 1.0))
        texels = read_texture(textures["caustic_map"])
        # Refracted light direction (x, z) in [-1, 1] to red and green; coverage to blue.
        return np.stack([np.clip(0.5 + 0.5 * texels[..., 0], 0, 1) * texels[..., 3],
                         np.clip(0.5 + 0.5 * texels[..., 1], 0, 1) * texels[..., 3],
                         texels[..., 3]], -1)

    def _wireframe(self):
        """Draw the final image's copy with the displaced water's edges over it, hidden edges
        removed by the water depth pass's depth; returns the texture."""
        import moderngl

        frame = self.pipeline.frame
        if self._wire is None or self._wire[3] is not self.pipeline:
            self._release_wire()
            stages = water_stages(frame, "water_position.frag.glsl")
            sources = {stage: preprocess(name, frame.variants, frame.constants)
                       for stage, name in stages.items() if stage != "fragment_shader"}
            program = self.ctx.program(**sources, fragment_shader=WIRE_FRAGMENT)
            colour = self.ctx.texture(self.size, 4, dtype="f4")
            fbo = self.ctx.framebuffer(color_attachments=[colour],
                                       depth_attachment=frame.textures["water_depth"])
            source = self.ctx.framebuffer(color_attachments=[frame.textures["final_colour"]])
            self._wire = (program, fbo, colour, self.pipeline, source)
        program, fbo, colour, _, source = self._wire
        self.ctx.copy_framebuffer(fbo, source)
        fbo.depth_mask = False
        fbo.use()
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.ctx.depth_func = "<="
        self.ctx.wireframe = True
        self.ctx.polygon_offset = (-1.0, -1.0)
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        set_uniforms(program, {"wire_colour": (*WIRE_COLOUR, WIRE_OPACITY)})
        frame.gpu.draw_water(program, {"view_proj": frame.matrices["camera_view_proj"]})
        self.ctx.disable(moderngl.BLEND)
        self.ctx.polygon_offset = (0.0, 0.0)
        self.ctx.wireframe = False
        self.ctx.depth_func = "<"
        self.ctx.disable(moderngl.DEPTH_TEST)
        self.ctx.finish()
        return colour

    def _release_wire(self) -> None:
        if self._wire is not None:
            program, fbo, colour, _, source = self._wire
            for gl_object in (source, fbo, colour, program):
                gl_object.release()
            self._wire = None

    def release(self) -> None:
        self._release_wire()
        for pipeline in self._pipelines.values():
            pipeline.release()
        self._pipelines.clear()


def grey(values: np.ndarray) -> np.ndarray:
    """A scalar map (h, w) as grey RGB; an RGB map (per-channel transmittance) as it is."""
    values = np.asarray(values, np.float64)
    return values if values.ndim == 3 else np.repeat(values[..., None], 3, axis=-1)


def resample_nearest(image: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """``image`` (h, w, c) at ``shape`` (rows, columns), each pixel its nearest texel."""
    rows = (np.arange(shape[0]) + 0.5) * image.shape[0] / shape[0]
    cols = (np.arange(shape[1]) + 0.5) * image.shape[1] / shape[1]
    return image[rows.astype(int)[:, None], cols.astype(int)[None, :]]
