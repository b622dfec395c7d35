"""Pass 4, refraction: the scene without water from the camera, into a linear-filtered colour
texture with its depth. The same draw writes, per pixel of the straight camera ray, the caustic
factor, the under-water receiver mask, the sun visibility and the position and normal (the
effect buffers that the contract defines with the water ignored).

A depth-only pre-pass finds the nearest solid first, so that the expensive shading (the caustic
gather of every receiver under water) runs once per pixel, for the surface that is seen, instead
of for every surface drawn over another. The pixels the pre-pass leaves at the far plane get the
sky from one full-screen draw with the same depth test, instead of clearing the four targets
first (a software rasteriser's clears write every pixel of every target)."""

from __future__ import annotations

from realtime.gpu_scene import set_uniforms
from realtime.passes.base import (
    SOLID_DEPTH_STAGES,
    SOLID_STAGES,
    Frame,
    Pass,
    depth_target,
    float_target,
    lighting_inputs,
)


class RefractionPass(Pass):
    name = "refraction"
    reads = ("shadow_depth", "caustic_map")
    writes = ("refraction_colour", "refraction_aux", "refraction_position",
              "refraction_normal", "refraction_depth")

    def setup(self, frame: Frame) -> None:
        t = frame.textures
        t["refraction_colour"] = float_target(frame, frame.size, linear=True)
        for name in ("refraction_aux", "refraction_position", "refraction_normal"):
            t[name] = float_target(frame, frame.size)
        t["refraction_depth"] = depth_target(frame, frame.size)
        colours = [t[n] for n in self.writes[:4]]
        self.depth_fbo = frame.keep(frame.ctx.framebuffer(depth_attachment=t["refraction_depth"]))
        self.fbo = frame.keep(frame.ctx.framebuffer(color_attachments=colours,
                                                    depth_attachment=t["refraction_depth"]))
        self.fbo.depth_mask = False  # the pre-pass has written the depth
        self.sky_program = frame.program({"vertex_shader": "sky_far.vert.glsl",
                                          "fragment_shader": "sky_refraction.frag.glsl"})
        self.sky_vao = frame.keep(frame.ctx.vertex_array(self.sky_program, []))

    def run(self, frame: Frame) -> None:
        import moderngl

        ctx, m = frame.ctx, frame.matrices
        self.depth_fbo.use()
        self.depth_fbo.clear(depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        frame.gpu.draw_solids(frame.program(SOLID_DEPTH_STAGES),
                              {"view_proj": m["camera_view_proj"]})
        self.fbo.use()
        ctx.depth_func = "=="
        program = frame.program(SOLID_STAGES)
        uniforms = lighting_inputs(program, frame)
        uniforms.update({"view_proj": m["camera_view_proj"], "eye": m["eye"]})
        frame.gpu.draw_solids(program, uniforms, reversed_order=True)
        set_uniforms(self.sky_program, {"sky_radiance": frame.gpu.scene.sky.radiance})
        self.sky_vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.depth_func = "<"
