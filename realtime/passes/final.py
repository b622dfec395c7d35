"""Pass 6, final: the solids as shaded by the refraction pass (copied with their depth), then
the displaced water surface shaded with reflection, refraction, Fresnel and murk. Writes the
final image and the water pixels' effect buffers."""

from __future__ import annotations

from realtime.passes.base import Frame, Pass, bind, float_target, water_stages

OUTPUTS = ("final_colour", "final_reflection", "final_refraction", "final_absorption",
           "final_position", "final_normal")


class FinalPass(Pass):
    name = "final"
    reads = ("reflection_colour", "refraction_colour", "refraction_position",
             "refraction_normal", "refraction_depth", "water_depth", "water_positions")
    writes = OUTPUTS

    def setup(self, frame: Frame) -> None:
        for name in OUTPUTS:
            frame.textures[name] = float_target(frame, frame.size)
        depth = frame.keep(frame.ctx.depth_renderbuffer(frame.size))
        self.fbo = frame.keep(frame.ctx.framebuffer(
            color_attachments=[frame.textures[name] for name in OUTPUTS],
            depth_attachment=depth))
        copy = frame.program({"vertex_shader": "fullscreen.vert.glsl",
                              "fragment_shader": "final_solids.frag.glsl"})
        self.copy_program = copy
        self.copy_vao = frame.keep(frame.ctx.vertex_array(copy, []))

    def run(self, frame: Frame) -> None:
        import moderngl

        ctx, m = frame.ctx, frame.matrices
        self.fbo.use()
        self.fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "1"
        bind(self.copy_program, frame, {n: n for n in (
            "refraction_colour", "refraction_position", "refraction_normal",
            "refraction_depth")})
        self.copy_vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.depth_func = "<"
        program = frame.program(water_stages(frame, "final_water.frag.glsl"))
        bind(program, frame, {n: n for n in (
            "reflection_colour", "refraction_colour", "refraction_depth", "water_depth")})
        frame.gpu.draw_water(program, {
            "view_proj": m["camera_view_proj"], "eye": m["eye"],
            "eye_forward": m["eye_forward"], "near_plane": m["near"], "far_plane": m["far"],
            "viewport": (float(frame.size[0]), float(frame.size[1]))})
