"""Pass 2, caustic map: the water surface seen orthographically from the sun. Writes the
refracted light direction (x, z), the height of the water point behind each texel and a
coverage flag (0 where no water is), in one float texture."""

from __future__ import annotations

from realtime.passes.base import Frame, Pass, float_target, water_stages


class CausticMapPass(Pass):
    name = "caustic_map"
    reads = ("water_positions",)
    writes = ("caustic_map",)

    def setup(self, frame: Frame) -> None:
        n = frame.gpu.scene.realtime.caustic_map_size
        for name in self.writes:
            frame.textures[name] = float_target(frame, (n, n))
        depth = frame.keep(frame.ctx.depth_renderbuffer((n, n)))
        self.fbo = frame.keep(frame.ctx.framebuffer(
            color_attachments=[frame.textures[name] for name in self.writes],
            depth_attachment=depth))

    def run(self, frame: Frame) -> None:
        import moderngl

        self.fbo.use()
        self.fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        frame.ctx.enable(moderngl.DEPTH_TEST)
        program = frame.program(water_stages(frame, "caustic_map.frag.glsl"))
        frame.gpu.draw_water(program, {"view_proj": frame.matrices["caustic_view_proj"]})
