"""Pass 1, shadow map: depth of the scene without water, orthographic from the sun, with the
culling the knob ``realtime.shadow_culling`` asks for (front, back or none)."""

from __future__ import annotations

from realtime.passes.base import SOLID_DEPTH_STAGES, Frame, Pass, depth_target


class ShadowMapPass(Pass):
    name = "shadow_map"
    writes = ("shadow_depth",)

    def setup(self, frame: Frame) -> None:
        n = frame.gpu.scene.realtime.shadow_map_size
        depth = frame.textures["shadow_depth"] = depth_target(frame, (n, n))
        self.fbo = frame.keep(frame.ctx.framebuffer(depth_attachment=depth))

    def run(self, frame: Frame) -> None:
        import moderngl

        ctx = frame.ctx
        self.fbo.use()
        self.fbo.clear(depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        culling = frame.gpu.scene.realtime.shadow_culling
        if culling != "none":
            ctx.enable(moderngl.CULL_FACE)
            ctx.cull_face = culling
        program = frame.program(SOLID_DEPTH_STAGES)
        frame.gpu.draw_solids(program, {"view_proj": frame.matrices["sun_view_proj"]})
        ctx.disable(moderngl.CULL_FACE)
