"""A study's ``[animation]``: its frames, its seeds and the errors of a bad table."""

import pytest

from experiments.study import plan as plan_module
from experiments.study.animation import PRESET_LABEL, derive_frame_seeds
from experiments.study.study_file import StudyError, study_from_dict
from tests.experiments.animation_fixtures import ANIMATED
from tests.experiments.study_fixtures import VARIANTS


def _study(**animation):
    return study_from_dict({**ANIMATED, "animation": animation}, "anim.toml",
                           known_variants=VARIANTS)


def test_frames_run_from_the_scene_own_time_and_exclude_the_end():
    animation = _study(seconds=2.0, fps=12.0).animation
    pool = _study(seconds=2.0, fps=12.0).scenes["pool"]
    assert animation.frames == 24 and animation.start is None
    times = animation.times(pool)
    assert times[0] == pool.water.time == 1.0 and times[-1] == pytest.approx(1.0 + 23 / 12)
    assert times[1] == round(1.0 + 1 / 12, 9)  # rounded, so that a time names its frame
    assert animation.label == "scene+2s@12fps"
    started = _study(start=0.25, seconds=0.5, fps=4).animation
    assert started.times(pool) == (0.25, 0.5) and started.label == "0.25+0.5s@4fps"
    assert animation.effects == ("fresnel", "caustics")  # default: the study's effects
    assert animation.variants == {"fresnel": ("seed", "schlick"), "caustics": ("seed",)}


def test_every_frame_has_seeds_of_its_own_and_frame_zero_the_study_ones():
    seeds = derive_frame_seeds((0, 1, 2), 200)
    assert seeds[0] == (0, 1, 2)
    flat = [s for frame in seeds for s in frame]
    assert len(set(flat)) == len(flat) and all(0 <= s < 2**31 for s in flat)
    assert derive_frame_seeds((0, 1, 2), 50) == seeds[:50]  # longer animations extend it
    assert derive_frame_seeds((0, 1, 2), 5) == derive_frame_seeds((0, 1, 2), 5)


def test_variants_take_a_list_or_a_table_and_presets():
    data = {**ANIMATED, "presets": ["best"],
            "animation": {"seconds": 0.5, "fps": 8, "variants": ["seed", "preset:best"]}}
    study = study_from_dict(data, "anim.toml", known_variants=VARIANTS)
    assert study.animation.variants == {"fresnel": ("seed", "preset:best"),
                                        "caustics": ("seed", "preset:best")}
    table = _study(seconds=0.5, fps=8, variants={"fresnel": ["schlick"]}).animation
    assert table.variants == {"fresnel": ("schlick",), "caustics": ("seed",)}
    assert PRESET_LABEL == plan_module.PRESET_LABEL


@pytest.mark.parametrize("animation, key", [
    ({"fps": 8}, "animation.seconds"),
    ({"seconds": 1.0}, "animation.fps"),
    ({"seconds": 1.0, "fps": 0}, "animation.fps"),
    ({"seconds": -1.0, "fps": 8}, "animation.seconds"),
    ({"seconds": "2", "fps": 8}, "animation.seconds"),
    ({"seconds": 1.0, "fps": True}, "animation.fps"),
    ({"seconds": 1.0, "fps": 8, "start": "later"}, "animation.start"),
    ({"seconds": 0.1, "fps": 8}, "animation"),  # one frame: no temporal difference
    ({"seconds": 1.0, "fps": 8, "length": 2}, "animation.length"),
    ({"seconds": 1.0, "fps": 8, "scenes": ["pond"]}, "animation.scenes[0]"),
    ({"seconds": 1.0, "fps": 8, "effects": ["shadows"]}, "animation.effects[0]"),
    ({"seconds": 1.0, "fps": 8, "variants": ["exact"]}, "animation.variants"),
    ({"seconds": 1.0, "fps": 8, "variants": {"shadows": ["seed"]}}, "animation.variants.shadows"),
    ({"seconds": 1.0, "fps": 8, "variants": {"fresnel": "seed"}}, "animation.variants.fresnel"),
    ({"seconds": 1.0, "fps": 8, "variants": 3}, "animation.variants"),
    ({"seconds": 1.0, "fps": 8, "variants": ["preset:best"]}, "animation.variants"),
])
def test_a_bad_animation_names_its_key_in_one_line(animation, key):
    with pytest.raises(StudyError) as error:
        _study(**animation)
    assert error.value.key == key
    assert "\n" not in str(error.value) and str(error.value).startswith(f"anim.toml: {key}: ")


def test_an_animation_is_a_table_and_no_sweep_moves_its_time():
    with pytest.raises(StudyError, match="animation: expected a table"):
        study_from_dict({**ANIMATED, "animation": [1]}, "anim.toml", known_variants=VARIANTS)
    sweep = {"parameter": "water.time", "values": [0.5]}
    with pytest.raises(StudyError) as error:
        study_from_dict({**ANIMATED, "sweeps": [sweep]}, "anim.toml", known_variants=VARIANTS)
    assert error.value.key == "sweeps[0].parameter"
