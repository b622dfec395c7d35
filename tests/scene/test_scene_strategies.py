"""The generated scenes of ``tests/scene_strategies.py`` load, or are refused by a rule of the
loader between fields (25 scenes in ``make test``, 1,000 in ``make test-nightly``); and the
strategy reaches every kind of scene the render tests count on, and every refusal.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, find, given, settings

from scene.errors import SceneError
from scene.loading import scene_from_dict
from scene.model import Scene
from tests.scene_features import REFUSAL_KEYS, refusal_outcome, scene_features, tally
from tests.scene_strategies import load_drawn, scene_dicts

FEATURES = [f"{kind} {where} the surface" for kind in ("sphere", "cylinder", "box")
            for where in ("crossing", "not crossing")] + [
    "object on the floor", "object touching or cutting a wall", "objects overlapping",
    "no waves", "one wave", "several waves", "directional wave", "circular wave",
    "calm water", "gentle waves", "steep waves", "sun at the zenith", "sun high", "sun low",
    "sun near the horizon", "camera over the pool", "camera outside the pool", "camera high",
    "camera low over the water", "camera close to a wall", "deep water", "shallow water",
    "clear water", "murky water", "non-square image", "image under 8 px",
    "patterned material"]
# the first draw that has it, not a shrunk one: shrinking a whole scene takes long
FIRST = settings(max_examples=2000, derandomize=True, database=None, phases=[Phase.generate],
                 suppress_health_check=list(HealthCheck), deadline=None)


def _loaded(data: dict):
    with tempfile.TemporaryDirectory() as folder:
        return load_drawn(data, Path(folder))


@pytest.mark.generated
@given(scene_dicts(max_waves=16))
def test_a_drawn_scene_loads_or_is_refused_by_a_rule_between_fields(data):
    scene = _loaded(data)
    if isinstance(scene, SceneError):
        tally("loader", data, refusal_outcome(scene))
    else:
        assert isinstance(scene, Scene)
        tally("loader", data, "loaded")


@pytest.mark.parametrize("feature", FEATURES)
def test_the_strategy_draws_every_kind_of_scene(feature):
    found = find(scene_dicts(max_waves=16), lambda data: feature in scene_features(data),
                 settings=FIRST)
    assert feature in scene_features(found)


@pytest.mark.parametrize("key", REFUSAL_KEYS)
def test_the_strategy_draws_scenes_the_loader_refuses(key):
    def refused(data) -> bool:
        try:  # what load_scene does after parsing the file, without the file
            scene_from_dict(data)
        except SceneError as error:
            return error.key == key
        return False

    found = find(scene_dicts(max_waves=16), refused, settings=FIRST)
    assert refusal_outcome(_loaded(found)) == f"refused {key}"
