"""Pass 2b, photon caustics (only with a variant that declares the need ``photon_map``, the
``area_ratio`` caustics; ``realtime.variants``): the refracted photon grid. Writes the photon
map, an orthographic view of the solids under water along the direction still water refracts
sunlight into: their depth (``photon_depth``) and the sun's irradiance that reaches them
through the water (``photon_irradiance``, E / E_sun per unit area of the map's plane).

Three draws: the solids' depth under the water level; one photon per vertex of a
``realtime.photon_grid``^2 grid over the pool, refracted at the displaced surface and marched
through that depth to its receiver (one fragment per photon, ``photon_trace.frag.glsl``, which
writes the photon buffer); the grid's quads drawn at their receivers with additive blending,
each of their triangles spreading the flux it received over the area it covers. A quad is drawn
as the texel-aligned box around it, and every texel of the box takes the share of each
triangle's flux that overlaps it, computed exactly (``photon_splat.*.glsl``): triangles thinner
than a texel, which gather where the refracted grid focuses and folds, then keep their light,
where texel-centre sampling would drop it or multiply it. A pipeline whose variants do not
need the photon map has no such pass."""

from __future__ import annotations

import numpy as np

from realtime.gpu_scene import set_uniforms, water_grid_vertices
from realtime.passes.base import SOLID_STAGES, Frame, Pass, depth_target, float_target
from realtime.transforms import box_corners, sun_matrices
from realtime.variants import pipeline_needs
from scene.optics import refract

# Per photon, 8 floats: receiver (map texture coordinates) and source (m); flux (3) and found.
PHOTON_FLOATS = 8
SPLAT_ATTRIBUTES = ("in_place", "in_light")
PHOTONS_BINDING, GRID_BINDING = 0, 1  # as photon_trace.frag.glsl declares them


def grid_quads(resolution: int) -> np.ndarray:
    """The corners of every quad of a ``resolution``^2 grid of (resolution + 1)^2 vertices,
    row by row: a, b (a one row on), a + 1, b + 1, as one lines-adjacency primitive each."""
    quads = np.arange(resolution * resolution)
    a = quads // resolution * (resolution + 1) + quads % resolution
    b = a + resolution + 1
    return np.stack([a, b, a + 1, b + 1], -1).astype(np.int32).ravel()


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
        xz, _ = water_grid_vertices(scene.pool, scene.realtime.photon_grid)
        self.grid = frame.keep(ctx.buffer(xz.tobytes()))
        self.photons = frame.keep(ctx.buffer(reserve=len(xz) * PHOTON_FLOATS * 4))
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
                                            "geometry_shader": "photon_splat.geom.glsl",
                                            "fragment_shader": "photon_splat.frag.glsl"})
        self.quads = frame.keep(ctx.buffer(grid_quads(scene.realtime.photon_grid).tobytes()))
        self.splat_vao = frame.keep(ctx.vertex_array(
            self.splat_program, [(self.photons, "4f 4f", *SPLAT_ATTRIBUTES)], self.quads))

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
        set_uniforms(self.splat_program, {"photon_texel_area": m["photon_texel_area"],
                                          "photon_map_texels": m["photon_map_texels"]})
        self.splat_vao.render(moderngl.LINES_ADJACENCY)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        ctx.disable(moderngl.BLEND)
        # Receivers read the mean over their pixel's footprint (trilinear, anisotropic).
        frame.textures["photon_irradiance"].build_mipmaps()
