"""Pass 5, water depth: the depth buffer of the scene with the water (the report's second
depth buffer; the murk compares it with the refraction pass's). It starts from a copy of the
refraction pass's depth of the solids (a copied depth can come back one 24-bit step farther;
the final pass allows for that), then the water is drawn with depth test "less". The same draw
keeps, per pixel, the nearest water surface point in front of the solids (alpha 1 where water),
which the final pass shades."""

from __future__ import annotations

from realtime.passes.base import Frame, Pass, bind, depth_target, float_target, water_stages


class WaterDepthPass(Pass):
    name = "water_depth"
    reads = ("water_positions", "refraction_depth")
    writes = ("water_depth", "water_position")

    def setup(self, frame: Frame) -> None:
        t = frame.textures
        t["water_depth"] = depth_target(frame, frame.size)
        t["water_position"] = float_target(frame, frame.size)
        self.depth_fbo = frame.keep(frame.ctx.framebuffer(depth_attachment=t["water_depth"]))
        self.fbo = frame.keep(frame.ctx.framebuffer(color_attachments=[t["water_position"]],
                                                    depth_attachment=t["water_depth"]))
        self.copy_program = frame.program({"vertex_shader": "fullscreen.vert.glsl",
                                           "fragment_shader": "depth_copy.frag.glsl"})
        self.copy_vao = frame.keep(frame.ctx.vertex_array(self.copy_program, []))

    def run(self, frame: Frame) -> None:
        import moderngl

        ctx = frame.ctx
        self.fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        self.depth_fbo.use()
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "1"
        bind(self.copy_program, frame, {"refraction_depth": "refraction_depth"})
        self.copy_vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.depth_func = "<"
        self.fbo.use()
        water = frame.program(water_stages(frame, "water_position.frag.glsl"))
        frame.gpu.draw_water(water, {"view_proj": frame.matrices["camera_view_proj"]})
