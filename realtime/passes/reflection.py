"""Pass 3, reflection: the scene mirrored about the water plane, clipped at the water level
(GL clip distance), water not drawn, sky behind; a linear-filtered float texture."""

from __future__ import annotations

from realtime.passes.base import SOLID_STAGES, Frame, Pass, float_target, lighting_inputs
from realtime.transforms import mirror_y

GL_CLIP_DISTANCE0 = 0x3000


class ReflectionPass(Pass):
    name = "reflection"
    reads = ("shadow_depth", "caustic_map")
    writes = ("reflection_colour",)

    def setup(self, frame: Frame) -> None:
        frame.textures["reflection_colour"] = float_target(frame, frame.size, linear=True)
        depth = frame.keep(frame.ctx.depth_renderbuffer(frame.size))
        self.fbo = frame.keep(frame.ctx.framebuffer(
            color_attachments=[frame.textures["reflection_colour"]], depth_attachment=depth))

    def run(self, frame: Frame) -> None:
        import moderngl

        ctx, scene = frame.ctx, frame.gpu.scene
        level = scene.water.level
        self.fbo.use()
        self.fbo.clear(*scene.sky.radiance, 1.0, depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.enable_direct(GL_CLIP_DISTANCE0)
        program = frame.program(SOLID_STAGES)
        eye = frame.matrices["eye"]
        uniforms = lighting_inputs(program, frame)
        uniforms.update({"view_proj": frame.matrices["camera_view_proj"],
                         "model": mirror_y(level), "clip_level": level,
                         "eye": (eye[0], 2.0 * level - eye[1], eye[2])})
        frame.gpu.draw_solids(program, uniforms)
        ctx.disable_direct(GL_CLIP_DISTANCE0)
