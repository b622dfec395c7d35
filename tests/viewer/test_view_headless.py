"""The headless viewer (``waterbench view --headless``): frames with the HUD, scripted keys
that change the image or leave it alone, the camera key's TOML, and one-line errors."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
from PIL import Image

from scene.loading import load_scene, scene_from_dict, to_dict
from viewer.headless import play
from viewer.live import LiveView
from viewer.session import ViewerSession
from waterbench.cli import main

pytestmark = pytest.mark.gl
SIZE = (96, 96)


@pytest.fixture(scope="module")
def session_factory(gl):
    made = []

    def make(show_hud=False, echo=None):
        scene = load_scene("pool")
        session = ViewerSession(LiveView(gl, scene, SIZE, None, "grid"), scene,
                                show_hud=show_hud, echo=echo)
        made.append(session)
        return session

    yield make
    for session in made:
        session.close()


def frames_of(session, keys, count, folder):
    shown = []
    play(session, count, folder, keys, on_frame=lambda i, image: shown.append(image))
    return shown


def test_headless_command_writes_frames_with_the_hud(gl, tmp_path, capsys):
    args = ["view", "pool", "--headless", "--frames", "2", "--size", "96x96", "--keys", "f"]
    assert main(args + ["--out", str(tmp_path / "hud")]) == 0
    assert main(args + ["--out", str(tmp_path / "plain"), "--no-hud"]) == 0
    assert "mean frame time" in capsys.readouterr().out
    for index in range(2):
        name = f"frame_{index:04d}.png"
        with_hud = np.asarray(Image.open(tmp_path / "hud" / name), np.int16)
        plain = np.asarray(Image.open(tmp_path / "plain" / name), np.int16)
        assert with_hud.shape == plain.shape == (96, 96, 3)
        changed = np.abs(with_hud - plain).max(-1) > 0
        assert changed.sum() > 200  # the text and its band
        rows, cols = np.nonzero(changed)
        assert rows.min() < 10 and cols.min() < 10  # the band starts at the top-left corner
        assert not changed[-20:].any()  # the bottom of the frame is the same image
    assert not (tmp_path / "hud" / "frame_0002.png").exists()


def test_variant_key_changes_the_image_and_no_op_keys_do_not(session_factory, tmp_path):
    plain = frames_of(session_factory(), [], 2, tmp_path / "a")
    no_ops = frames_of(session_factory(), ["f", "x"], 2, tmp_path / "b")  # final, no comparison
    fresnel = session_factory()
    changed = frames_of(fresnel, ["4"], 2, tmp_path / "c")
    assert fresnel.live.variants["fresnel"] != "seed"
    for a, b in zip(plain, no_ops, strict=True):
        np.testing.assert_array_equal(a, b)
    for a, b in zip(plain, changed, strict=True):
        assert np.abs(a - b).max() > 0.02
    paused = session_factory()
    paused.press("space")
    paused.press("space")  # pausing twice is no pause
    paused_frames = frames_of(paused, [], 2, tmp_path / "d")
    for a, b in zip(plain, paused_frames, strict=True):
        np.testing.assert_array_equal(a, b)
    # and the clock does move: the second frame is not the first
    assert np.abs(plain[0] - plain[1]).max() > 0.0


def test_camera_key_prints_toml_that_loads_back(session_factory):
    printed = []
    session = session_factory(echo=printed.append)
    for name in ("left", "up", "w", "=", "tab", "d", "c"):
        session.press(name)
    assert len(printed) == 1 and printed[0].startswith("[camera]\n")
    table = tomllib.loads(printed[0])["camera"]
    assert sorted(table) == ["fov_deg", "position", "resolution", "target", "up"]
    data = to_dict(session.base_scene)
    data["camera"] = table
    loaded = scene_from_dict(data, "printed camera").camera
    assert loaded == session.camera()
    assert loaded != session.base_scene.camera  # the keys moved it


def test_unknown_key_and_missing_display_are_one_line_errors(tmp_path, capsys, monkeypatch):
    code = main(["view", "pool", "--headless", "--frames", "2", "--out", str(tmp_path),
                 "--keys", "f,nope"])
    error = capsys.readouterr().err.strip()
    assert code == 2 and "unknown key 'nope'" in error and len(error.splitlines()) == 1
    assert not list(tmp_path.iterdir())  # checked before any frame is drawn
    monkeypatch.delenv("DISPLAY", raising=False)
    code = main(["view", "pool", "--frames", "1"])
    error = capsys.readouterr().err.strip()
    assert code == 2 and "--headless" in error and len(error.splitlines()) == 1
