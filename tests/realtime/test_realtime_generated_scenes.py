"""Random valid scenes (``tests/scene_strategies.py``) through the path of ``waterbench render
realtime`` in this process: written as a TOML file, loaded by ``load_scene``, checked against
the texture budget, rendered by ``render_realtime`` at the camera's tiny resolution. Every
buffer written must be finite, or the loader must have refused the scene with one line naming
the key of one of its rules.

Each scene is drawn with a variant of every effect and a geometry path. ``make test`` renders
5 scenes, ``make test-nightly`` (or ``pytest -m generated``) 300: the profiles of
``tests/conftest.py``, both derandomized so that the same command draws the same scenes every
time (hypothesis also draws constants it finds in the loaded modules, so another selection of
test files, or changed code, draws others). The terminal summary tallies what they held. A
failure prints the scene's TOML.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
import tomli_w
from hypothesis import given, note, settings
from hypothesis import strategies as st

from realtime.gpu_scene import MAX_WAVES
from realtime.render import GEOMETRIES
from realtime.texture_memory import check_fits
from realtime.variants import effect_variants
from scene.errors import SceneError
from tests.scene_features import assert_finite_render, per_profile, refusal_outcome, tally
from tests.scene_strategies import load_drawn, scene_dicts

pytestmark = [pytest.mark.gl, pytest.mark.generated]

VARIANTS = st.fixed_dictionaries({effect: st.sampled_from(names)
                                  for effect, names in effect_variants().items()})


@settings(max_examples=per_profile(5, 300), derandomize=True)
@given(data=scene_dicts(max_waves=MAX_WAVES), variants=VARIANTS,
       geometry=st.sampled_from(GEOMETRIES))
def test_a_drawn_scene_renders_finite_buffers_or_is_refused_on_load(gl, data, variants,
                                                                     geometry):
    from realtime import render_realtime

    note(f"variants {variants}, geometry {geometry}, scene:\n{tomli_w.dumps(data)}")
    with tempfile.TemporaryDirectory() as folder:
        scene = load_drawn(data, Path(folder))
        if isinstance(scene, SceneError):
            tally("realtime", data, refusal_outcome(scene))
            return
        size = scene.camera.resolution
        check_fits(scene, size)
        out = Path(folder) / "render"
        render_realtime(scene, out, size=size, variants=variants, geometry=geometry,
                        warm_frames=1)
        assert_finite_render(out, size)
    tally("realtime", data, "rendered")
