"""Pass 6, final: full-screen draws. Where the water depth pass stored a visible water point,
that point of the displaced surface is shaded with reflection, refraction, Fresnel and murk;
elsewhere the solids keep what the refraction pass shaded. Writes the final image and the water
pixels' effect buffers.

Shading the stored points (rather than rasterising the water grid a second time) runs the same
per-pixel computation on the same surface point, once per pixel: on a software rasteriser the
grid's triangles are a pixel or two each, and shading them one by one wastes most of the work.
The water's shading and the solids' copy are two draws, each kept to its own pixels by a depth
mask of the water (``water_cull.frag.glsl``): a software rasteriser runs every branch of a
shader on every pixel it shades, so one shader for both would run the water's shading on the
solids too, while the depth test drops whole blocks of pixels before they are shaded."""

from __future__ import annotations

from realtime.gpu_scene import set_uniforms
from realtime.passes.base import Frame, Pass, bind, float_target
from realtime.passes.reflection import mirrored_view_proj

OUTPUTS = ("final_colour", "final_reflection", "final_refraction", "final_absorption",
           "final_position", "final_normal")
INPUTS = ("reflection_colour", "reflection_depth", "refraction_colour", "refraction_position",
          "refraction_normal", "refraction_depth", "water_depth", "water_position")
SOLID_INPUTS = ("refraction_colour", "refraction_position", "refraction_normal")


class FinalPass(Pass):
    name = "final"
    reads = INPUTS
    writes = OUTPUTS

    def setup(self, frame: Frame) -> None:
        ctx = frame.ctx
        for name in OUTPUTS:
            frame.textures[name] = float_target(frame, frame.size)
        self.water_mask = frame.keep(ctx.depth_renderbuffer(frame.size))
        self.mask_fbo = frame.keep(ctx.framebuffer(depth_attachment=self.water_mask))
        self.fbo = frame.keep(ctx.framebuffer(
            color_attachments=[frame.textures[name] for name in OUTPUTS],
            depth_attachment=self.water_mask))
        self.fbo.depth_mask = False  # the shading draws only test the mask
        self.draws = {}
        for step, fragment in (("mask", "water_cull.frag.glsl"),
                               ("solids", "final_solids.frag.glsl"),
                               ("water", "final_water.frag.glsl")):
            program = frame.program({"vertex_shader": "fullscreen.vert.glsl",
                                     "fragment_shader": fragment})
            self.draws[step] = (program, frame.keep(ctx.vertex_array(program, [])))

    def run(self, frame: Frame) -> None:
        import moderngl

        ctx, m = frame.ctx, frame.matrices
        ctx.enable(moderngl.DEPTH_TEST)
        # 1: the water pixels at depth 0, the others at 1 (every pixel written)
        self.mask_fbo.use()
        ctx.depth_func = "1"
        program, vao = self.draws["mask"]
        bind(program, frame, {"water_position": "water_position"})
        vao.render(moderngl.TRIANGLES, vertices=3)
        # 2 and 3: the full-screen triangle lies at depth 0.5, in front of the others' 1 and
        # behind the water's 0; neither draw writes depth
        self.fbo.use()
        ctx.depth_func = "<"
        program, vao = self.draws["solids"]
        bind(program, frame, {n: n for n in SOLID_INPUTS})
        vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.depth_func = ">"
        program, vao = self.draws["water"]
        bind(program, frame, {n: n for n in INPUTS})
        set_uniforms(program, {
            **frame.gpu.uniforms, "view_proj": m["camera_view_proj"],
            "reflection_view_proj": mirrored_view_proj(frame), "eye": m["eye"],
            "eye_forward": m["eye_forward"], "near_plane": m["near"], "far_plane": m["far"],
            "viewport": (float(frame.size[0]), float(frame.size[1]))})
        vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.depth_func = "<"
        ctx.disable(moderngl.DEPTH_TEST)
