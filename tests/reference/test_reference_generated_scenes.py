"""Random valid scenes (``tests/scene_strategies.py``) through the path of ``waterbench render
reference`` in this process: written as a TOML file, loaded by ``load_scene``, rendered by
``render_reference`` at the camera's tiny resolution. Every output written must be finite,
or the loader must have refused the scene with one line naming the key of one of its rules.

``QUALITY`` is the preview preset with the fewest samples a render takes (one stratified
sample per pixel and half), few photons and shadow rays and a coarser water mesh, but the
same stages, texel grids and path depths as a preview render. Most of a render's time is
Dr.Jit compiling its kernels, which a new scene mostly needs again. The scenes take up to 24
waves (the real-time renderer takes 16).

``make test`` renders 2 scenes, ``make test-nightly`` (or ``pytest -m generated``) 300: the
profiles of ``tests/conftest.py``, derandomized so that the same command draws the same scenes
every time (hypothesis also draws constants it finds in the loaded modules, so another
selection of test files, or changed code, draws others), and Dr.Jit's cache on disk then holds
their kernels after the first run. The terminal summary tallies what they held. A failing
scene is reported as drawn, with its TOML, not shrunk: every step of shrinking would be
another render.
"""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import pytest
import tomli_w
from hypothesis import Phase, given, note, settings

from reference.quality import preset
from scene.errors import SceneError
from tests.scene_features import assert_finite_render, per_profile, refusal_outcome, tally
from tests.scene_strategies import load_drawn, scene_dicts

pytestmark = [pytest.mark.mitsuba, pytest.mark.generated]

QUALITY = dataclasses.replace(preset("preview"), name="generated", spp=2, term_spp=2,
                              photons=1 << 16, shadow_rays=2, water_resolution=128)


@settings(max_examples=per_profile(2, 300), derandomize=True,
          phases=[Phase.explicit, Phase.generate])
@given(data=scene_dicts(max_waves=24))
def test_a_drawn_scene_renders_finite_outputs_or_is_refused_on_load(data):
    from reference import render_reference

    note(f"scene:\n{tomli_w.dumps(data)}")
    with tempfile.TemporaryDirectory() as folder:
        scene = load_drawn(data, Path(folder))
        if isinstance(scene, SceneError):
            tally("reference", data, refusal_outcome(scene))
            return
        size = scene.camera.resolution
        out = Path(folder) / "render"
        render_reference(scene, out, size=size, quality=QUALITY, seed=0)
        assert_finite_render(out, size)
    tally("reference", data, "rendered")
