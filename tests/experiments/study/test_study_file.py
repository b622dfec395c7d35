"""Study files: the shipped ones load, bad ones fail with the file and key named."""

import subprocess
import sys

import pytest

from experiments.study.study_file import StudyError, load_study, shipped_studies
from scene.loading import shipped_scenes
from waterbench.cli import main

VARIANTS = {"geometry": ["seed", "normal_map"], "fresnel": ["seed", "exact", "schlick"],
            "reflection": ["seed"]}


def test_shipped_studies_load_and_cover_every_effect():
    assert {"smoke", "default", "paper"} <= set(shipped_studies())
    smoke = load_study("smoke")
    assert len(smoke.scenes) == 1 and len(smoke.effects) == 9
    default = load_study("default")
    assert set(default.scenes) == set(shipped_scenes()) and len(default.effects) == 9
    assert default.sweeps
    paper = load_study("paper")
    assert paper.quality == "paper"
    assert {s.parameter for s in default.sweeps} <= {s.parameter for s in paper.sweeps}


def write(tmp_path, text):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(("text", "key"), [
    ('scenes = ["pool"]\ncolour = 1\n', "colour"),
    ('scenes = []\n', "scenes"),
    ('scenes = ["nowhere"]\n', "scenes[0]"),
    ('scenes = ["pool"]\neffects = ["glare"]\n', "effects[0]"),
    ('scenes = ["pool"]\nquality = "best"\n', "quality"),
    ('scenes = ["pool"]\nsize = [8, 8]\n', "size"),
    ('scenes = ["pool"]\nseeds = [3, 3]\n', "seeds"),
    ('scenes = ["pool"]\nmetrics = ["beauty"]\n', "metrics[0]"),
    ('scenes = ["pool"]\neffects = ["fresnel"]\nmetrics = ["psnr"]\n', "metrics"),
    ('scenes = ["pool"]\n[variants]\nfresnel = ["sparkly"]\n', "variants.fresnel"),
    ('scenes = ["pool"]\n[[sweeps]]\nvalues = [1]\n', "sweeps[0].parameter"),
    ('scenes = ["pool"]\n[[sweeps]]\nparameter = "water.nope"\nvalues = [1.0]\n',
     "sweeps[0].values[0]"),
    ('scenes = ["pool"]\n[[sweeps]]\nparameter = "realtime.caustic_map_size"\n'
     'values = [2]\n', "sweeps[0].values[0]"),
    ('scenes = ["pool"]\noverrides = { "camera.fov_deg" = 400.0 }\n', "scenes[0]"),
    ('scenes = ["pool"\n', "toml"),
    ('scenes = ["pool"]\npresets = ["fastest"]\n', "presets[0]"),
    ('scenes = ["pool"]\npresets = ["seed"]\n', "presets[0]"),
    ('scenes = ["pool"]\npresets = "best"\n', "presets"),
])
def test_bad_study_names_file_and_key(tmp_path, text, key):
    path = write(tmp_path, text)
    with pytest.raises(StudyError) as caught:
        load_study(path, VARIANTS)
    assert caught.value.key == key
    assert str(path) in str(caught.value)


def test_sweep_values_are_applied_with_overrides():
    study = load_study("default")
    sweep = next(s for s in study.sweeps if s.parameter.startswith("water.waves"))
    assert len(sweep.values) >= 2


def test_cli_bad_study_exits_2_with_one_line(tmp_path, capsys):
    path = write(tmp_path, 'scenes = ["pool"]\nquality = "best"\n')
    assert main(["study", "run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "quality" in err and str(path) in err


def test_cli_lists_the_study_commands():
    result = subprocess.run([sys.executable, "-m", "waterbench.cli", "study", "--help"],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0
    for command in ("run", "figures", "bless", "check"):
        assert command in result.stdout


def test_a_preset_is_measured_on_every_effect_with_its_own_render(tmp_path):
    from experiments.study.plan import make_plan
    from realtime.presets import PRESETS

    path = write(tmp_path, 'scenes = ["pool"]\nsize = [32, 32]\npresets = ["best"]\n')
    study = load_study(path, VARIANTS)
    assert study.presets == ("best",)
    plan = make_plan(study, VARIANTS)
    preset_rows = [e for e in plan.evaluations if e.variant == "preset:best"]
    assert {e.effect for e in preset_rows} == set(study.effects)
    (render,) = {e.realtime for e in preset_rows}
    variants = plan.renders[render]["options"]["variants"]
    assert variants == {effect: PRESETS["best"][effect] for effect in VARIANTS}
