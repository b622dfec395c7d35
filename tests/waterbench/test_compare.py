"""`waterbench compare`: known scores of two hand-made render directories, JSON, and one-line
errors with exit status 2."""

import json

import numpy as np
import pytest

from scene.images import write_exr
from waterbench.cli import main

H, W = 24, 32


def write_dir(path, fresnel: float, final: float, extra=()):
    """A render directory of constant buffers: fresnel under a half-image water mask, and a
    final image (plus any ``extra`` stems, as zeros)."""
    path.mkdir(parents=True)
    mask = np.zeros((H, W), np.float32)
    mask[H // 2:] = 1.0
    fresnel_map = np.where(mask > 0, fresnel, 0.9).astype(np.float32)  # 0.9 outside: masked
    write_exr(path / "water_mask.exr", mask)
    write_exr(path / "fresnel.exr", fresnel_map)
    write_exr(path / "final.exr", np.full((H, W, 3), final, np.float32))
    for stem in extra:
        write_exr(path / f"{stem}.exr", np.zeros((H, W), np.float32))
    return path


@pytest.fixture
def dirs(tmp_path):
    return {"rt": write_dir(tmp_path / "rt", 0.25, 0.5, extra=("caustics", "caustic_mask")),
            "ref": write_dir(tmp_path / "ref", 0.20, 0.5),
            "ref1": write_dir(tmp_path / "ref1", 0.21, 0.5)}


def test_table_holds_every_effect_both_dirs_hold(dirs, capsys):
    assert main(["compare", str(dirs["rt"]), str(dirs["ref"])]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["effect", "metric", "score", "noise", "floor", "resolved",
                                "better"]
    rows = [line.split() for line in lines[1:]]
    assert {r[0] for r in rows} == {"fresnel", "composite"}  # caustics: not in ref
    mae = next(r for r in rows if r[:2] == ["fresnel", "mae"])
    assert mae[2:] == ["0.0500", "-", "-", "lower"]
    score_end = lines[0].index("score") + len("score")  # numbers right-aligned under it
    assert all(line[score_end - 1] != " " and line[score_end] == " " for line in lines)


def test_json_with_noise_floor(dirs, capsys):
    assert main(["compare", str(dirs["rt"]), str(dirs["ref"]), "--noise", str(dirs["ref1"]),
                 "--effect", "fresnel", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["reference"] == str(dirs["ref"]) and data["noise"] == str(dirs["ref1"])
    scores = {(s["effect"], s["metric"]): s for s in data["scores"]}
    assert set(scores) == {("fresnel", "mae"), ("fresnel", "rmse"), ("fresnel", "ssim")}
    mae = scores[("fresnel", "mae")]
    assert mae["score"] == pytest.approx(0.05, abs=1e-6)
    assert mae["noise_floor"] == pytest.approx(0.01, abs=1e-6)
    assert mae["resolved"] is True and mae["higher_is_better"] is False


def test_identical_images_give_an_infinite_psnr_in_json(dirs, capsys):
    assert main(["compare", str(dirs["rt"]), str(dirs["ref"]), "--effect", "composite",
                 "--json"]) == 0
    scores = {s["metric"]: s for s in json.loads(capsys.readouterr().out)["scores"]}
    assert scores["psnr"]["score"] == "inf" and scores["psnr"]["noise_floor"] is None


@pytest.mark.parametrize("args, words", [
    (["{tmp}/nowhere", "{ref}"], "no such directory"),
    (["{tmp}", "{ref}"], "not a render directory"),
    (["{rt}", "{ref}", "--effect", "caustics"], "caustics.exr"),
    (["{rt}", "{ref}", "--effect", "wobble"], "unknown effect 'wobble'"),
    (["{rt}", "{ref}", "--noise", "{tmp}/nowhere"], "--noise"),
])
def test_errors_are_one_line_with_exit_2(dirs, tmp_path, capsys, args, words):
    empty = tmp_path / "empty"
    empty.mkdir()
    argv = [a.format(tmp=empty, rt=dirs["rt"], ref=dirs["ref"]) for a in args]
    assert main(["compare", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err, err


def test_different_sizes_are_one_line_errors(dirs, tmp_path, capsys):
    small = tmp_path / "small"
    small.mkdir()
    write_exr(small / "final.exr", np.zeros((8, 8, 3), np.float32))
    assert main(["compare", str(small), str(dirs["ref"])]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "composite: cannot compare" in err, err
