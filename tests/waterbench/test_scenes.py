"""The scene commands: list, check, show; a bad file exits 2 with one line and no traceback."""

import subprocess
import sys

from scene import load_scene
from scene.loading import dump_toml
from waterbench.cli import main


def run(*args):
    return subprocess.run([sys.executable, "-m", "waterbench.cli", *args],
                          capture_output=True, text=True, timeout=120)


def test_scenes_lists_the_four(capsys):
    assert main(["scenes"]) == 0
    names = [line.split()[0] for line in capsys.readouterr().out.splitlines()]
    assert names == ["flat", "ocean", "pond", "pool"]


def test_check_good_and_show(tmp_path, capsys):
    path = tmp_path / "mine.toml"
    path.write_text(dump_toml(load_scene("pond")))
    assert main(["scene", "check", str(path)]) == 0
    assert capsys.readouterr().out.startswith("ok: pond")
    assert main(["scene", "show", "ocean"]) == 0
    out = capsys.readouterr().out
    assert 'name = "ocean"' in out and "wall_thickness = 0.3" in out


def test_bad_file_exits_2_with_one_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(dump_toml(load_scene("flat")).replace("ior = 1.333", "ior = -1.333"))
    result = run("scene", "check", str(path))
    assert result.returncode == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "water.ior" in lines[0] and str(path) in lines[0]
    assert "Traceback" not in result.stderr


def test_unknown_scene_name_exits_2():
    result = run("scene", "show", "lagoon")
    assert result.returncode == 2 and "no such scene" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
