"""The knob table and the study keys of tuning, with no renderer: names, boxes, bad input."""

import dataclasses

import pytest

from experiments.study.knobs import (
    KNOBS,
    TUNABLE_EFFECTS,
    KnobError,
    choose_knobs,
    knobs_of,
    search_box,
)
from experiments.study.study_file import StudyError, study_from_dict
from scene.loading import load_scene, shipped_scenes
from scene.model import Realtime
from waterbench.cli import main


def test_every_knob_is_a_declared_realtime_field_of_one_effect():
    fields = {f.name for f in dataclasses.fields(Realtime)}
    assert {knob.name for knob in KNOBS} <= fields
    assert set(TUNABLE_EFFECTS) == {"absorption", "refraction", "reflection", "caustics",
                                    "shadows"}
    assert [k.name for k in knobs_of("refraction")] == ["refraction_strength",
                                                         "refraction_z_power"]


@pytest.mark.parametrize("scene_name", sorted(shipped_scenes()))
@pytest.mark.parametrize("effect", TUNABLE_EFFECTS)
def test_the_search_starts_at_the_scenes_own_knobs(scene_name, effect):
    scene = load_scene(scene_name)
    box = search_box(scene, effect, [k.name for k in knobs_of(effect)])
    start = box.start()
    assert ((start >= 0.0) & (start <= 1.0)).all()
    for name, value in box.to_knobs(start).items():
        own = getattr(scene.realtime, name)
        assert value == (list(own) if isinstance(own, tuple) else own)
    corner = box.to_knobs([1.0] * len(start))
    assert corner != box.to_knobs(start)  # the box is not a point


def test_the_ocean_murk_scale_widens_the_box_to_hold_its_value():
    box = search_box(load_scene("ocean"), "absorption")
    assert box.to_knobs(box.start())["murk_z_scale"] == 200.0


@pytest.mark.parametrize("effect, names, message", [
    ("fresnel", None, "has no knobs"),
    ("absorption", ["shadow_bias"], "belongs to shadows"),
    ("caustics", ["caustic_size"], "unknown knob"),
])
def test_bad_knobs_are_refused(effect, names, message):
    with pytest.raises(KnobError, match=message):
        choose_knobs(effect, names)


def test_the_murk_colour_is_tuned_only_when_named():
    assert "water_colour" not in [k.name for k in choose_knobs("absorption")]
    assert [k.name for k in choose_knobs("absorption", ["water_colour"])] == ["water_colour"]


@pytest.mark.parametrize("arguments, message", [
    (["--effect", "geometry"], "effect 'geometry' has no knobs"),
    (["--effect", "absorption", "--knobs", "shadow_bias"], "belongs to shadows"),
    (["--effect", "shadows", "--knobs", "bias"], "unknown knob 'bias'"),
    (["--effect", "wobble"], "unknown effect 'wobble'"),
])
def test_tune_command_refuses_bad_knobs_in_one_line(arguments, message, capsys, tmp_path):
    status = main(["tune", "--scene", "flat", "--out", str(tmp_path / "t"), *arguments])
    err = capsys.readouterr().err
    assert status == 2
    assert message in err and err.count("\n") == 1
    assert not (tmp_path / "t").exists()  # refused before rendering anything


def test_tune_command_refuses_a_bad_scene_in_one_line(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[camera]\nfov_deg = -3\n")
    assert main(["tune", "--scene", str(bad), "--effect", "shadows",
                 "--out", str(tmp_path / "t")]) == 2
    assert capsys.readouterr().err.count("\n") == 1


@pytest.mark.parametrize("extra, key", [
    ({"tune": ["fresnel"]}, "tune[0]"),
    ({"tune": ["caustics"]}, "tune[0]"),  # not among the study's effects
    ({"tune": ["shadows"], "tune_on": "ocean"}, "tune_on"),
    ({"tune_on": "pool"}, "tune_on"),
    ({"tune": ["shadows"], "tune_evaluations": 0}, "tune_evaluations"),
    ({"tune": "shadows"}, "tune"),
])
def test_study_tune_keys_are_checked(extra, key):
    data = {"scenes": ["pool"], "effects": ["fresnel", "shadows"], **extra}
    with pytest.raises(StudyError) as error:
        study_from_dict(data, "s.toml")
    assert error.value.key == key


def test_study_tune_keys_are_read():
    study = study_from_dict({"scenes": ["pool", "flat"], "effects": ["shadows", "absorption"],
                             "tune": ["shadows"], "tune_on": "pool", "tune_evaluations": 7},
                            "s.toml")
    assert (study.tune, study.tune_on, study.tune_evaluations) == (("shadows",), "pool", 7)
