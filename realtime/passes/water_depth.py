"""Pass 5, water depth: the depth buffer of the scene with the water (the report's second
depth buffer; the murk compares it with the refraction pass's)."""

from __future__ import annotations

from realtime.passes.base import SOLID_DEPTH_STAGES, Frame, Pass, depth_target, water_stages


class WaterDepthPass(Pass):
    name = "water_depth"
    reads = ("water_positions",)
    writes = ("water_depth",)

    def setup(self, frame: Frame) -> None:
        frame.textures["water_depth"] = depth_target(frame, frame.size)
        self.fbo = frame.keep(frame.ctx.framebuffer(depth_attachment=frame.textures["water_depth"]))

    def run(self, frame: Frame) -> None:
        import moderngl

        self.fbo.use()
        self.fbo.clear(depth=1.0)
        frame.ctx.enable(moderngl.DEPTH_TEST)
        view_proj = {"view_proj": frame.matrices["camera_view_proj"]}
        frame.gpu.draw_solids(frame.program(SOLID_DEPTH_STAGES), view_proj)
        water = frame.program(water_stages(frame, "depth_only.frag.glsl"))
        frame.gpu.draw_water(water, view_proj)
