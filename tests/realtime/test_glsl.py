"""The shader preprocessor's constants, and the pipeline's programs built for their scene's
number of waves: the same images as programs that read it from a uniform."""

from __future__ import annotations

import numpy as np
import pytest

from realtime.glsl import preprocess, with_constants
from scene import load_scene


def test_constants_become_defines_after_the_version_line():
    text = "#version 450 core\nvoid main() { int n = WAVE_COUNT + A; }\n"
    out = with_constants(text, {"WAVE_COUNT": 3, "A": 1})
    assert out.splitlines() == ["#version 450 core", "#define A 1", "#define WAVE_COUNT 3",
                                "void main() { int n = WAVE_COUNT + A; }"]
    assert with_constants(text, {}) == text


def test_a_constant_the_source_does_not_use_is_left_out():
    text = "#version 450 core\nuniform int wave_count_seen;\nvoid main() {}\n"
    assert with_constants(text, {"WAVE_COUNT": 3}) == text


def test_a_shader_without_its_version_line_first_is_refused():
    with pytest.raises(ValueError, match="#version"):
        with_constants("void main() { int n = WAVE_COUNT; }\n", {"WAVE_COUNT": 3})


@pytest.mark.gl
def test_a_program_built_for_the_wave_count_no_longer_reads_the_uniform(gl):
    from realtime.glsl import get_program

    stages = {"vertex_shader": "fullscreen.vert.glsl", "fragment_shader": "photon_trace.frag.glsl"}
    variants = {"geometry": "seed"}
    assert "wave_count" in get_program(gl, stages, variants)
    assert "wave_count" not in get_program(gl, stages, variants, constants={"WAVE_COUNT": 2})
    source = preprocess("photon_trace.frag.glsl", variants, {"WAVE_COUNT": 2})
    assert source.splitlines()[1] == "#define WAVE_COUNT 2"


@pytest.mark.gl
@pytest.mark.parametrize("name", ["flat", "ocean", "pond", "pool"])
def test_programs_built_for_the_wave_count_render_the_same_images(gl, name, monkeypatch):
    # The same arithmetic in the same order: on a software rasteriser the same bits; a
    # hardware compiler may schedule an unrolled loop's arithmetic otherwise.
    import realtime.pipeline
    from realtime.context import is_software
    from realtime.presets import resolve_preset
    from realtime.render import render_buffers

    scene = load_scene(name)
    variants = resolve_preset("best", {"reflection": "raymarch_fallback",
                                       "refraction": "raymarch_fallback"})

    def render():
        return render_buffers(scene, size=(48, 48), variants=variants, geometry="grid",
                              warm_frames=1)[0]

    built_for_scene = render()
    monkeypatch.setattr(realtime.pipeline, "program_constants", lambda scene: {})
    from_uniform = render()
    tolerance = 0.0 if is_software(gl) else 1e-5
    for buffer, values in built_for_scene.items():
        np.testing.assert_allclose(values, from_uniform[buffer], rtol=0.0, atol=tolerance,
                                   err_msg=buffer)


@pytest.mark.gl
def test_a_pipeline_refuses_a_scene_with_another_number_of_waves(gl):
    import dataclasses

    from realtime.errors import RenderError
    from realtime.pipeline import Pipeline
    from realtime.variants import resolve_variants
    from scene.loading import with_overrides

    scene = load_scene("pond")
    one_wave = dataclasses.replace(scene, water=dataclasses.replace(
        scene.water, waves=scene.water.waves[:1]))
    pipeline = Pipeline(gl, scene, (16, 16), resolve_variants(None), "grid")
    try:
        pipeline.update_view(with_overrides(scene, {"water.time": 1.0}))  # same waves: fine
        with pytest.raises(RenderError, match="built for 2 waves, the scene has 1"):
            pipeline.update_view(one_wave)
    finally:
        pipeline.release()
