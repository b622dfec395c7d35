"""The shader preprocessor's constants, and the pipeline's programs built for their scene's
number of waves: the same images as programs that read it from a uniform."""

from __future__ import annotations

import numpy as np
import pytest

from realtime.glsl import preprocess, with_constants
from scene import load_scene


def test_constants_become_defines_after_the_version_line():
    text = "#version 450 core\nvoid main() {}\n"
    out = with_constants(text, {"WAVE_COUNT": 3, "A": 1})
    assert out.splitlines() == ["#version 450 core", "#define A 1", "#define WAVE_COUNT 3",
                                "void main() {}"]
    assert with_constants(text, {}) == text


def test_a_shader_without_its_version_line_first_is_refused():
    with pytest.raises(ValueError, match="#version"):
        with_constants("void main() {}\n", {"WAVE_COUNT": 3})


def test_the_wave_loops_run_to_the_defined_count():
    source = preprocess("final_water.frag.glsl", {e: "seed" for e in (
        "reflection", "refraction", "fresnel", "absorption", "composite")}, {"WAVE_COUNT": 2})
    assert "#define WAVE_COUNT 2" in source.splitlines()[1]
    assert "i < wave_count" not in source


@pytest.mark.gl
@pytest.mark.parametrize("name", ["ocean", "pool"])
def test_programs_built_for_the_wave_count_render_the_same_images(gl, name, monkeypatch):
    import realtime.pipeline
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
    for buffer, values in built_for_scene.items():
        np.testing.assert_array_equal(values, from_uniform[buffer], err_msg=buffer)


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
