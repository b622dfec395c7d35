"""Pass 5, water depth: the depth buffer of the scene with the water (the report's second
depth buffer; the murk compares it with the refraction pass's). It starts from a copy of the
refraction pass's depth of the solids (a copied depth can come back one 24-bit step farther;
the final pass allows for that), then the water is drawn with depth test "less". The same draw
keeps, per pixel, the nearest water surface point in front of the solids (alpha 1 where water),
which the final pass shades.

On the grid path one full-screen draw replaces the copy and the water's draw: each pixel's
camera ray is traced against the displaced grid (``water_trace.frag.glsl``), and the water
point found is kept where its depth is less than the solids' (the same test), so the grid's
triangles (a pixel or two each, whose set-up is most of a software rasteriser's work) are not
rasterised."""

from __future__ import annotations

import numpy as np

from realtime.gpu_scene import set_uniforms
from realtime.passes.base import Frame, Pass, bind, depth_target, float_target, water_stages
from realtime.passes.water_trace import bind_water_grid, traces_water


def pixel_rays(matrices) -> dict:
    """The camera's rays as water_trace.frag.glsl takes them: the far-plane point of NDC
    (x, y) minus the eye is ray_far + x ray_far_x + y ray_far_y (double precision)."""
    inverse = np.linalg.inv(matrices["camera_view_proj"])

    def far_point(x, y):
        q = inverse @ np.array([x, y, 1.0, 1.0])
        return q[:3] / q[3]

    centre = far_point(0.0, 0.0)
    return {"ray_far": tuple(centre - np.asarray(matrices["eye"], np.float64)),
            "ray_far_x": tuple(far_point(1.0, 0.0) - centre),
            "ray_far_y": tuple(far_point(0.0, 1.0) - centre)}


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
        if traces_water(frame):
            self.trace_program = frame.program({"vertex_shader": "fullscreen.vert.glsl",
                                                "fragment_shader": "water_trace.frag.glsl"})
            self.trace_vao = frame.keep(frame.ctx.vertex_array(self.trace_program, []))

    def run(self, frame: Frame) -> None:
        import moderngl

        ctx = frame.ctx
        if traces_water(frame):
            self.fbo.use()
            ctx.enable(moderngl.DEPTH_TEST)
            ctx.depth_func = "1"  # every pixel writes its depth, the water's or the solids'
            m = frame.matrices
            bind(self.trace_program, frame, {"refraction_depth": "refraction_depth"})
            set_uniforms(self.trace_program, {
                **frame.gpu.uniforms, **bind_water_grid(frame), **pixel_rays(m),
                "view_proj": m["camera_view_proj"], "eye": m["eye"],
                "viewport": (float(frame.size[0]), float(frame.size[1]))})
            self.trace_vao.render(moderngl.TRIANGLES, vertices=3)
            ctx.depth_func = "<"
            return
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
