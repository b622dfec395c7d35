"""Pass 2, caustic map: the water surface seen orthographically from the sun. Writes the
refracted light direction (x, z), the height of the water point behind each texel and a
coverage flag (0 where no water is), in one float texture.

On the grid path one full-screen draw does it all: each texel's sun ray is traced against the
displaced grid (``caustic_trace.frag.glsl``), which finds the point the rasteriser's depth test
would keep without rasterising the grid's triangles (a texel or two each, whose set-up is most
of a software rasteriser's work). On the tessellation path the displaced water is rasterised
first, keeping only the surface point each texel sees; a full-screen draw then refracts
sunlight at those points, once per texel.

The map is drawn only for variants that declare the need ``caustic_map`` (the seed caustics;
``realtime.variants``); otherwise the pass allocates it and leaves it undrawn."""

from __future__ import annotations

from realtime.gpu_scene import set_uniforms
from realtime.passes.base import Frame, Pass, float_target, water_stages
from realtime.passes.water_trace import bind_water_grid, traces_water
from realtime.variants import pipeline_needs


class CausticMapPass(Pass):
    name = "caustic_map"
    reads = ("water_positions",)
    writes = ("caustic_map",)

    def setup(self, frame: Frame) -> None:
        n = frame.gpu.scene.realtime.caustic_map_size
        ctx = frame.ctx
        self.draws = pipeline_needs(frame.variants, "caustic_map")
        caustic_map = frame.textures["caustic_map"] = float_target(frame, (n, n))
        self.map_fbo = frame.keep(ctx.framebuffer(color_attachments=[caustic_map]))
        if traces_water(frame):
            self.trace_program = frame.program({"vertex_shader": "fullscreen.vert.glsl",
                                                "fragment_shader": "caustic_trace.frag.glsl"})
            self.trace_vao = frame.keep(ctx.vertex_array(self.trace_program, []))
            return
        self.points = frame.keep(float_target(frame, (n, n)))
        depth = frame.keep(ctx.depth_renderbuffer((n, n)))
        self.points_fbo = frame.keep(ctx.framebuffer(color_attachments=[self.points],
                                                     depth_attachment=depth))
        self.map_program = frame.program({"vertex_shader": "fullscreen.vert.glsl",
                                          "fragment_shader": "caustic_map.frag.glsl"})
        self.map_vao = frame.keep(ctx.vertex_array(self.map_program, []))

    def run(self, frame: Frame) -> None:
        import moderngl

        if not self.draws:
            return  # no chosen variant reads the map (e.g. caustics from the photon map)
        ctx = frame.ctx
        if traces_water(frame):
            self.map_fbo.use()
            ctx.disable(moderngl.DEPTH_TEST)
            m = frame.matrices
            set_uniforms(self.trace_program, {
                **frame.gpu.uniforms, **bind_water_grid(frame), "still_origin": m["still_origin"],
                "still_step_x": m["still_step_x"], "still_step_y": m["still_step_y"]})
            self.trace_vao.render(moderngl.TRIANGLES, vertices=3)
            return
        self.points_fbo.use()
        self.points_fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        program = frame.program(water_stages(frame, "water_position.frag.glsl"))
        frame.gpu.draw_water(program, {"view_proj": frame.matrices["caustic_view_proj"]})
        self.map_fbo.use()
        ctx.disable(moderngl.DEPTH_TEST)
        self.points.use(location=0)
        self.map_program["sun_water_points"].value = 0
        set_uniforms(self.map_program, frame.gpu.uniforms)
        self.map_vao.render(moderngl.TRIANGLES, vertices=3)
