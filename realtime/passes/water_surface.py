"""Pass 0, water surface: on the grid path, displaces the grid's vertices by the wave model
once per frame into a vertex buffer (``GpuScene.water_positions``) that the later water draws
and traces read. On the tessellation path there is nothing to do: the evaluation shader
displaces at every draw.

The displacement runs as fragments, one per vertex of a (cells + 1)^2 viewport, each writing
its vertex into the buffer (``water_displace.frag.glsl``): a software rasteriser shades
fragments on all its threads, while transform feedback runs the vertex stage on one."""

from __future__ import annotations

from realtime.gpu_scene import set_uniforms
from realtime.passes.base import Frame, Pass

DISPLACED_BINDING, FLAT_BINDING = 0, 1  # as water_displace.frag.glsl declares them


class WaterSurfacePass(Pass):
    name = "water_surface"
    writes = ("water_positions",)  # a vertex buffer of the scene (GpuScene), not a texture

    def setup(self, frame: Frame) -> None:
        self.program = None
        if frame.gpu.geometry == "grid":
            ctx = frame.ctx
            self.row_vertices = frame.gpu.scene.realtime.grid_resolution + 1
            self.program = frame.program({"vertex_shader": "fullscreen.vert.glsl",
                                          "fragment_shader": "water_displace.frag.glsl"})
            self.vao = frame.keep(ctx.vertex_array(self.program, []))
            # The draw writes no colour; Mesa skips draws without a complete framebuffer.
            size = (self.row_vertices, self.row_vertices)
            target = frame.keep(ctx.renderbuffer(size, 1, dtype="f1"))
            self.fbo = frame.keep(ctx.framebuffer(color_attachments=[target]))
            self.fbo.color_mask = (False, False, False, False)

    def run(self, frame: Frame) -> None:
        import moderngl

        if self.program is None:
            return
        gpu = frame.gpu
        self.fbo.use()
        frame.ctx.disable(moderngl.DEPTH_TEST)
        gpu.water_positions.bind_to_storage_buffer(DISPLACED_BINDING)
        gpu.water_vbo.bind_to_storage_buffer(FLAT_BINDING)
        set_uniforms(self.program, {**gpu.uniforms, "grid_row_vertices": self.row_vertices})
        self.vao.render(moderngl.TRIANGLES, vertices=3)
        # Later draws read the buffer as vertices or storage: make the writes visible.
        frame.ctx.memory_barrier()
