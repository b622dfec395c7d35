"""``waterbench reference check``: exit 0 on a pass, 1 on a failure (with its images), and one
``error:`` line with exit 2 for a missing file or a size mismatch; ``render reference --seeds
K`` and ``reference bless`` write their folders (with a stand-in for the Mitsuba render)."""

from __future__ import annotations

from experiments.runs import seed_renders
from experiments.runs.blessed import FIRST_SEED, bless_dirs, read_blessed, write_blessed
from scene.files import read_json
from tests.experiments.runs.blessed_fixtures import write_render
from waterbench.cli import main


def blessed_file(tmp_path):
    seeds = range(FIRST_SEED, FIRST_SEED + 6)
    dirs = [write_render(tmp_path / "blessed" / str(s), s) for s in seeds]
    return write_blessed(tmp_path / "flat.npz", bless_dirs(dirs, seeds))


def test_check_exits_0_on_a_pass_and_1_on_a_failure(tmp_path, capsys):
    against = str(blessed_file(tmp_path))
    render = write_render(tmp_path / "new", 0)
    assert main(["reference", "check", str(render), "--against", against]) == 0
    out = capsys.readouterr().out
    assert out.count(" pixel ") == out.count(" tile ") == 3
    assert f"{render}: pass (3 buffers, seeds 0)" in out
    assert read_json(render / "check" / "check.json")["passed"] is True
    brighter = write_render(tmp_path / "brighter", 0, scale=1.05)
    assert main(["reference", "check", str(brighter), "--against", against,
                 "--out", str(tmp_path / "out")]) == 1
    assert f"{brighter}: FAIL (final)" in capsys.readouterr().out
    assert (tmp_path / "out" / "final" / "error_mask.png").is_file()


def test_a_missing_file_and_a_size_mismatch_are_one_error_line(tmp_path, capsys):
    against = blessed_file(tmp_path)
    render = write_render(tmp_path / "new", 0)
    assert main(["reference", "check", str(render), "--against",
                 str(tmp_path / "missing.npz")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "missing.npz: no such blessed file" in err
    assert main(["reference", "check", str(tmp_path / "nothing"), "--against",
                 str(against)]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    small = write_render(tmp_path / "small", 0, size=(16, 12))
    assert main(["reference", "check", str(small), "--against", str(against)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "size 16x12, but" in err and "blessed with size 32x24" in err
    assert "Traceback" not in err


def fake_render_reference(scene, out, *, size, quality, seed):
    """Writes what ``reference.render_reference`` writes, without Mitsuba: a hand-made render."""
    return read_json(write_render(out, seed, size=size, quality=quality, scene=scene) /
                     "meta.json")


def test_render_seeds_and_bless_write_their_folders(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(seed_renders.reference, "render_reference", fake_render_reference)
    out = tmp_path / "seeds"
    assert main(["render", "reference", "--scene", "flat", "--out", str(out), "--size",
                 "32x24", "--quality", "preview", "--seed", "5", "--seeds", "3"]) == 0
    listing = read_json(out / "seeds.json")
    assert listing == {"seeds": [5, 6, 7], "renders": ["seed-5", "seed-6", "seed-7"],
                       "quality": "preview", "size": [32, 24], "scene": "flat"}
    assert [seed for seed, _ in seed_renders.seed_dirs(out)] == [5, 6, 7]
    assert read_json(out / "seed-6" / "meta.json")["render_options"]["seed"] == 6
    assert main(["reference", "bless", "--scene", "flat", "--seeds", "3", "--out",
                 str(tmp_path / "blessed")]) == 0
    assert "flat: 3 seeds, 32x24 preview ->" in capsys.readouterr().out
    blessed = read_blessed(tmp_path / "blessed" / "flat.npz")
    assert blessed.meta["seeds"] == [FIRST_SEED, FIRST_SEED + 1, FIRST_SEED + 2]
    assert main(["reference", "check", str(out), "--against",
                 str(tmp_path / "blessed" / "flat.npz")]) == 0
