"""A render directory makes its render again: from meta.json (scene and options) or from
scene.toml (the scene), with --set overrides recorded."""

from __future__ import annotations

import numpy as np
import pytest

from scene.files import read_json
from scene.images import read_exr
from scene.loading import load_scene, to_dict, with_overrides
from waterbench.cli import main


@pytest.mark.gl
def test_rerender_from_meta_json_and_scene_toml_is_identical(tmp_path):
    first, again, toml = tmp_path / "first", tmp_path / "again", tmp_path / "toml"
    assert main(["render", "realtime", "--scene", "pool", "--out", str(first), "--size",
                 "16x16", "--warm-frames", "1", "--variant", "fresnel=schlick", "--set",
                 "water.waves.0.amplitude=0.04", "--set", "realtime.caustic_map_size=64"]) == 0
    meta = read_json(first / "meta.json")
    expected = with_overrides(load_scene("pool"), {"water.waves.0.amplitude": 0.04,
                                                   "realtime.caustic_map_size": 64,
                                                   "camera.resolution": [16, 16]})
    assert meta["resolved_scene"] == to_dict(expected)
    assert meta["render_options"]["variants"]["fresnel"] == "schlick"
    assert main(["render", "realtime", "--scene", str(first / "meta.json"), "--out",
                 str(again), "--warm-frames", "1"]) == 0
    assert main(["render", "realtime", "--scene", str(first / "scene.toml"), "--out",
                 str(toml), "--warm-frames", "1", "--variant", "fresnel=schlick"]) == 0
    for stem in ("final", "fresnel", "caustics", "position"):
        image = read_exr(first / f"{stem}.exr")
        assert np.array_equal(image, read_exr(again / f"{stem}.exr")), stem
        assert np.array_equal(image, read_exr(toml / f"{stem}.exr")), stem
