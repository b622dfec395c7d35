"""Pass 2b, photon caustics (only with a variant that declares the need ``photon_map``, the
``area_ratio`` caustics; ``realtime.variants``): the refracted photon grid. Writes the photon
map, an orthographic view of the solids under water along the direction still water refracts
sunlight into: their depth (``photon_depth``) and the sun's irradiance that reaches them
through the water (``photon_irradiance``, E / E_sun per unit area of the map's plane).

Three draws: the solids' depth under the water level; one photon per vertex of a
``realtime.photon_grid``^2 grid over the pool, refracted at the displaced surface and marched
through that depth to its receiver (one fragment per photon, ``photon_trace.frag.glsl``, which
writes the photon buffer); the grid's triangles drawn at their
receivers with additive blending, each spreading the flux it received over the area it covers
(``photon_splat.frag.glsl``). A pipeline whose variants do not need the photon map has no such
pass."""

from __future__ import annotations

import numpy as np

from realtime.gpu_scene import (
    GL_PRIMITIVE_RESTART_FIXED_INDEX,
    set_uniforms,
    water_grid_vertices,
)
from realtime.passes.base import SOLID_STAGES, Frame, Pass, depth_target, float_target
from realtime.transforms import box_corners, sun_matrices
from realtime.variants import pipeline_needs
from scene.optics import refract

SPLAT_ATTRIBUTES = ("in_receiver", "in_source", "in_flux")  # the photon buffer's 9 floats
PHOTONS_BINDING, GRID_BINDING = 0, 1  # as photon_trace.frag.glsl declares them


def photon_matrices(scene, n: int) -> dict:
    """The photon map's projection and the constants its shaders need: an orthographic view
    along still water's refracted sun direction, tight around the pool's water volume."""
    sun = np.asarray(scene.sun.direction, np.float64)
    down, _ = refract(-sun, np.array([0.0, 1.0, 0.0]), scene.water.ior)
    amplitude = sum(w.amplitude for w in scene.water.waves)
    hx, hz = scene.pool.size[0] / 2.0, scene.pool.size[1] / 2.0
    box = box_corners((-hx, scene.pool.floor, -hz), (hx, scene.water.level + amplitude, hz))
    view_proj = sun_matrices(-down, box)
    rows = np.linalg.norm(view_proj[:3, :3], axis=1)  # clip units per metre: x, y, depth
    width, height = 2.0 / rows[0] / n, 2.0 / rows[1] / n
    return {"photon_view_proj": view_proj, "photon_dir": tuple(down),
            "photon_depth_per_metre": float(rows[2] / 2.0),
            "photon_texel_metres": float(max(width, height)),
            "photon_texel_area": float(width * height), "photon_map_texels": n}


class PhotonCausticsPass(Pass):
    name = "photon_caustics"
    reads = ("shadow_depth",)
    writes = ("photon_depth", "photon_irradiance")

    @classmethod
    def used(cls, variants: dict[str, str]) -> bool:
        return pipeline_needs(variants, "photon_map")

    def setup(self, frame: Frame) -> None:
        import moderngl

        ctx, scene = frame.ctx, frame.gpu.scene
        n = scene.realtime.photon_map_size
        frame.matrices.update(photon_matrices(scene, n))
        depth = frame.textures["photon_depth"] = depth_target(frame, (n, n))
        depth.filter = (moderngl.LINEAR, moderngl.LINEAR)  # the march reads between texels
        irradiance = frame.textures["photon_irradiance"] = float_target(frame, (n, n), True)
        irradiance.build_mipmaps()
        irradiance.anisotropy = 16.0
        self.depth_fbo = frame.keep(ctx.framebuffer(depth_attachment=depth))
        self.map_fbo = frame.keep(ctx.framebuffer(color_attachments=[irradiance]))
        xz, strips = water_grid_vertices(scene.pool, scene.realtime.photon_grid)
        self.grid = frame.keep(ctx.buffer(xz.tobytes()))
        self.strips = frame.keep(ctx.buffer(strips.tobytes()))
        self.photons = frame.keep(ctx.buffer(reserve=len(xz) * 9 * 4))
        self.depth_program = frame.program({"vertex_shader": SOLID_STAGES["vertex_shader"],
                                            "fragment_shader": "photon_depth.frag.glsl"})
        self.row_vertices = scene.realtime.photon_grid + 1
        self.trace_program = frame.program({"vertex_shader": "fullscreen.vert.glsl",
                                            "fragment_shader": "photon_trace.frag.glsl"})
        self.trace_vao = frame.keep(ctx.vertex_array(self.trace_program, []))
        # The trace writes no colour; Mesa skips draws without a complete framebuffer.
        target = frame.keep(ctx.renderbuffer((self.row_vertices, self.row_vertices), 1,
                                             dtype="f1"))
        self.trace_fbo = frame.keep(ctx.framebuffer(color_attachments=[target]))
        self.trace_fbo.color_mask = (False, False, False, False)
        self.splat_program = frame.program({"vertex_shader": "photon_splat.vert.glsl",
                                            "fragment_shader": "photon_splat.frag.glsl"})
        self.splat_vao = frame.keep(ctx.vertex_array(
            self.splat_program, [(self.photons, "3f 2f 4f", *SPLAT_ATTRIBUTES)], self.strips))

    def run(self, frame: Frame) -> None:
        import moderngl

        ctx, m = frame.ctx, frame.matrices
        self.depth_fbo.use()
        self.depth_fbo.clear(depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        frame.gpu.draw_solids(self.depth_program, {"view_proj": m["photon_view_proj"]})
        ctx.disable(moderngl.DEPTH_TEST)

        self.trace_fbo.use()
        frame.textures["shadow_depth"].use(location=0)
        frame.textures["photon_depth"].use(location=1)
        self.photons.bind_to_storage_buffer(PHOTONS_BINDING)
        self.grid.bind_to_storage_buffer(GRID_BINDING)
        set_uniforms(self.trace_program, {
            **frame.gpu.uniforms, **m, "shadow_map": 0, "photon_depth": 1,
            "grid_row_vertices": self.row_vertices})
        self.trace_vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.memory_barrier()  # the splat reads the photons as vertices

        self.map_fbo.use()
        self.map_fbo.clear(0.0, 0.0, 0.0, 0.0)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.ONE, moderngl.ONE
        set_uniforms(self.splat_program, {"photon_texel_area": m["photon_texel_area"]})
        ctx.enable_direct(GL_PRIMITIVE_RESTART_FIXED_INDEX)
        self.splat_vao.render(moderngl.TRIANGLE_STRIP)
        ctx.disable_direct(GL_PRIMITIVE_RESTART_FIXED_INDEX)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        ctx.disable(moderngl.BLEND)
        # Receivers read the mean over their pixel's footprint (trilinear, anisotropic).
        frame.textures["photon_irradiance"].build_mipmaps()
