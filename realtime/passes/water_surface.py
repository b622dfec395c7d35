"""Pass 0, water surface: on the grid path, displaces the grid's vertices by the wave model
once per frame (transform feedback into a vertex buffer the later water draws read). On the
tessellation path there is nothing to do: the evaluation shader displaces at every draw."""

from __future__ import annotations

from realtime.glsl import get_program
from realtime.passes.base import Frame, Pass


class WaterSurfacePass(Pass):
    name = "water_surface"
    writes = ("water_positions",)  # a vertex buffer of the scene (GpuScene), not a texture

    def setup(self, frame: Frame) -> None:
        self.program = None
        if frame.gpu.geometry == "grid":
            stages = {"vertex_shader": "water_displace.vert.glsl"}
            self.program = get_program(frame.ctx, stages, frame.variants,
                                       varyings=("out_position",))
            # Mesa skips draws, transform feedback included, without a complete framebuffer.
            depth = frame.keep(frame.ctx.depth_renderbuffer((1, 1)))
            self.fbo = frame.keep(frame.ctx.framebuffer(depth_attachment=depth))

    def run(self, frame: Frame) -> None:
        if self.program is not None:
            self.fbo.use()
            frame.gpu.displace_water(self.program)
