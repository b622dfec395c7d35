"""Evaluate GLSL functions on the GPU at many inputs: a vertex shader run by transform feedback.

``transform(ctx, source, variants, uniforms, inputs, layout, attributes, varyings, floats)``
compiles ``source`` (with the project's ``#include`` expansion, the chosen variants and, where
given, the ``constants`` a pipeline builds its programs for: ``realtime.glsl``), feeds
one vertex per row of ``inputs`` (float32 attributes described by ``layout``), and returns the
captured varyings, ``floats`` per vertex, as an (n, floats) float64 array.
"""

from __future__ import annotations

import numpy as np


def transform(ctx, source: str, variants: dict, uniforms: dict, inputs: np.ndarray,
              layout: str, attributes: tuple[str, ...], varyings: tuple[str, ...],
              floats: int, skip_errors: bool = False,
              constants: dict | None = None) -> np.ndarray:
    import moderngl

    from realtime.glsl import expand_source, with_constants
    from realtime.gpu_scene import set_uniforms

    program = ctx.program(vertex_shader=with_constants(expand_source(source, variants),
                                                       constants or {}),
                          varyings=list(varyings))
    set_uniforms(program, uniforms)
    vbo = ctx.buffer(inputs.astype(np.float32).tobytes())
    out = ctx.buffer(reserve=len(inputs) * 4 * floats)
    vao = ctx.vertex_array(program, [(vbo, layout, *attributes)], skip_errors=skip_errors)
    fbo = ctx.framebuffer(depth_attachment=ctx.depth_renderbuffer((1, 1)))
    fbo.use()
    vao.transform(out, moderngl.POINTS, vertices=len(inputs))
    data = np.frombuffer(out.read(), np.float32).reshape(-1, floats).astype(np.float64)
    for thing in (vao, vbo, out, fbo, program):
        thing.release()
    return data
