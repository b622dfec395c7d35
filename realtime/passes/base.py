"""What every pass shares: the frame (context, scene buffers, matrices, textures by name) and
the small helpers to allocate targets and bind inputs.

A pass is a class with ``name``, ``reads`` and ``writes`` (texture names in ``frame.textures``),
``setup(frame)`` allocating what it writes (once per pipeline) and ``run(frame)`` drawing; a
pass that only some variants need says so in ``used(variants)``, from the needs the chosen
variants declare (``realtime.variants.pipeline_needs``).
Water is drawn by ``water_stages(frame)``: the grid vertex shader or the tessellation stages.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from realtime.glsl import get_program


@dataclass
class Frame:
    ctx: object
    gpu: object  # realtime.gpu_scene.GpuScene
    variants: dict[str, str]
    size: tuple[int, int]  # width, height
    matrices: dict  # camera_view_proj, eye, eye_forward, near, far, sun/caustic matrices
    textures: dict = field(default_factory=dict)
    owned: list = field(default_factory=list)  # GL objects to release with the pipeline
    # what the scene fixes for every program of the pipeline (realtime.glsl: ``#define``s)
    constants: dict = field(default_factory=dict)

    def program(self, stages: dict[str, str]):
        return get_program(self.ctx, stages, self.variants, constants=self.constants)

    def keep(self, gl_object):
        """Remember a framebuffer, renderbuffer or vertex array for ``release``."""
        self.owned.append(gl_object)
        return gl_object

    def release(self) -> None:
        for gl_object in reversed(self.owned):
            gl_object.release()
        for texture in self.textures.values():
            texture.release()
        self.owned.clear()
        self.textures.clear()


class Pass:
    name = ""
    reads: tuple[str, ...] = ()
    writes: tuple[str, ...] = ()

    @classmethod
    def used(cls, variants: dict[str, str]) -> bool:
        """Whether a pipeline with these variants runs this pass (most always do)."""
        return True

    def setup(self, frame: Frame) -> None:
        raise NotImplementedError

    def run(self, frame: Frame) -> None:
        raise NotImplementedError


def water_stages(frame: Frame, fragment_shader: str) -> dict[str, str]:
    if frame.gpu.geometry == "tessellation":
        return {"vertex_shader": "water_patch.vert.glsl",
                "tess_control_shader": "water_patch.tesc.glsl",
                "tess_evaluation_shader": "water_patch.tese.glsl",
                "fragment_shader": fragment_shader}
    return {"vertex_shader": "water_grid.vert.glsl", "fragment_shader": fragment_shader}


SOLID_STAGES = {"vertex_shader": "solid.vert.glsl", "fragment_shader": "solid.frag.glsl"}
SOLID_DEPTH_STAGES = {"vertex_shader": "solid.vert.glsl",
                      "fragment_shader": "depth_only.frag.glsl"}


def float_target(frame: Frame, size, linear: bool = False):
    import moderngl

    texture = frame.ctx.texture(size, 4, dtype="f4")
    mode = moderngl.LINEAR if linear else moderngl.NEAREST
    texture.filter = (mode, mode)
    texture.repeat_x = texture.repeat_y = False
    return texture


def depth_target(frame: Frame, size):
    import moderngl

    texture = frame.ctx.depth_texture(size)
    texture.compare_func = ""
    texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
    texture.repeat_x = texture.repeat_y = False
    return texture


def bind(program, frame: Frame, samplers: dict[str, str]) -> None:
    """Bind ``frame.textures[texture]`` to each sampler uniform, one unit each."""
    for unit, (uniform, texture) in enumerate(sorted(samplers.items())):
        if uniform in program:
            frame.textures[texture].use(location=unit)
            program[uniform].value = unit


def lighting_inputs(program, frame: Frame) -> dict:
    """Bind the shadow, caustic and trapped-light maps and return their matrices and tables
    (for solid shading)."""
    bind(program, frame, {"shadow_map": "shadow_depth", "caustic_map": "caustic_map",
                          "photon_depth": "photon_depth",
                          "photon_irradiance": "photon_irradiance",
                          "trapped_light": "trapped_light"})
    m = frame.matrices
    names = ("sun_view_proj", "caustic_view_proj", "still_origin", "still_step_x",
             "still_step_y", "photon_view_proj", "photon_dir", "photon_depth_per_metre",
             "photon_texel_metres", "trapped_block", "trapped_heights")
    return {name: m[name] for name in names if name in m}
