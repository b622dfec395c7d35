"""Blessed files and the check of a render against them, on hand-made render directories: the
file holds every buffer's moments and tile means and reads back; a new seed passes, a brighter
image or a shifted analytic buffer fails and writes its images; a mismatch is refused."""

import dataclasses

import numpy as np
import pytest

from experiments.runs import blessed as blessed_module
from experiments.runs.blessed import (
    FIRST_SEED,
    NoBlessedFileError,
    bless_dirs,
    read_blessed,
    resolve_blessed,
    write_blessed,
)
from experiments.runs.reference_check import CheckRefused, check_render, write_outputs
from experiments.runs.seed_renders import NotARenderError
from scene.files import UnreadableFileError, read_json, write_json
from scene.images import read_exr
from scene.loading import load_scene
from tests.experiments.runs.blessed_fixtures import SCENE, H, W, write_render, write_seed_set

SEEDS = range(FIRST_SEED, FIRST_SEED + 8)


@pytest.fixture
def blessed_file(tmp_path):
    dirs = [write_render(tmp_path / "blessed" / str(s), s) for s in SEEDS]
    return write_blessed(tmp_path / "flat.npz", bless_dirs(dirs, SEEDS, tile=8))


def test_the_blessed_file_holds_every_buffers_moments_and_tiles(blessed_file):
    blessed = read_blessed(blessed_file)
    assert blessed.meta["buffers"] == ["final", "fresnel", "water_mask"]  # no _sigma maps
    assert blessed.meta["seeds"] == list(SEEDS) and blessed.meta["tile"] == 8
    assert blessed.meta["size"] == [W, H] and blessed.meta["scene"] == SCENE.name
    final = blessed.buffers["final"]
    assert final.mean.shape == final.variance.shape == (H, W, 3) and final.count == len(SEEDS)
    assert final.tiles.shape == (len(SEEDS), 3, 4, 3)
    assert (final.variance > 0).all()
    assert not blessed.buffers["fresnel"].variance.any()
    assert blessed.buffers["fresnel"].mean.shape == (H, W, 1)
    assert list(blessed_file.parent.glob(".*.part")) == []


def test_a_new_seed_and_a_new_seed_set_pass(blessed_file, tmp_path):
    single = check_render(write_render(tmp_path / "new", 0), blessed_file)
    assert single.passed and single.seeds == [0] and single.notes == []
    assert {b.tile.method for b in single.buffers} == {"pooled", "exact"}
    seeds = check_render(write_seed_set(tmp_path / "set", [0, 1, 2]), blessed_file)
    assert seeds.passed and seeds.seeds == [0, 1, 2]
    assert [b.tile.method for b in seeds.buffers] == ["welch", "exact", "exact"]


def test_a_brighter_render_fails_and_writes_its_images(blessed_file, tmp_path):
    report = check_render(write_render(tmp_path / "new", 0, scale=1.03), blessed_file)
    failing = {b.name: b for b in report.buffers if not b.passed}
    assert list(failing) == ["final"] and not failing["final"].tile.passed
    summary = read_json(write_outputs(report, tmp_path / "check"))
    assert summary["passed"] is False and summary["buffers"]["fresnel"]["files"] == []
    folder = tmp_path / "check" / "final"
    assert sorted(p.name for p in folder.iterdir()) == sorted(
        ["error_mask.png", "p_values.exr", "tile_p_values.exr", "render.exr",
         "blessed_mean.exr", "blessed_variance.exr"])
    assert read_exr(folder / "p_values.exr").shape == (H, W, 3)
    np.testing.assert_allclose(read_exr(folder / "blessed_mean.exr"),
                               read_blessed(blessed_file).buffers["final"].mean)
    from PIL import Image

    with Image.open(folder / "error_mask.png") as mask:
        assert mask.size == (W * 8, H * 8)
        assert np.asarray(mask)[..., 0].max() > 0  # the failing tiles show
    assert summary["buffers"]["final"]["tile"]["failed"] >= 1


def test_a_shifted_analytic_buffer_fails_exactly(blessed_file, tmp_path):
    report = check_render(write_render(tmp_path / "new", 0, fresnel_shift=0.02), blessed_file)
    fresnel = next(b for b in report.buffers if b.name == "fresnel")
    assert fresnel.pixel.method == "exact" and not fresnel.pixel.passed
    assert fresnel.pixel.worst_p == 0.0 and not report.passed


def test_every_image_is_written_on_request_and_stale_ones_go(blessed_file, tmp_path):
    failing = check_render(write_render(tmp_path / "old", 0, scale=1.03), blessed_file)
    write_outputs(failing, tmp_path / "check")
    assert (tmp_path / "check" / "final" / "error_mask.png").is_file()
    report = check_render(write_render(tmp_path / "new", 0), blessed_file)
    theirs = tmp_path / "check" / "final" / "notes.txt"  # not a file the check writes
    theirs.write_text("")
    write_outputs(report, tmp_path / "check")
    assert sorted(p.name for p in (tmp_path / "check" / "final").iterdir()) == ["notes.txt"]
    write_outputs(report, tmp_path / "check", every=True)
    assert len(list((tmp_path / "check").glob("*/error_mask.png"))) == 3


@pytest.mark.parametrize(("options", "message"), [
    ({"size": (16, 12)}, "size 16x12, but"),
    ({"quality": "standard"}, "quality standard, but"),
    ({"scene": load_scene("pool")}, "scene pool, but"),
])
def test_a_mismatch_is_refused_in_one_line(blessed_file, tmp_path, options, message):
    with pytest.raises(CheckRefused, match=message) as refused:
        check_render(write_render(tmp_path / "new", 0, **options), blessed_file)
    assert "\n" not in str(refused.value)


def test_a_changed_scene_or_a_blessed_seed_is_refused(blessed_file, tmp_path):
    changed = dataclasses.replace(SCENE, description="no pixel changes")
    assert check_render(write_render(tmp_path / "same", 0, scene=changed), blessed_file).passed
    render = write_render(tmp_path / "new", 0)
    meta = read_json(render / "meta.json")
    meta["resolved_scene"]["water"]["ior"] = 1.4
    write_json(render / "meta.json", meta)
    with pytest.raises(CheckRefused, match="re-bless"):
        check_render(render, blessed_file)
    with pytest.raises(CheckRefused, match=f"seed {FIRST_SEED} is one of the blessed"):
        check_render(write_render(tmp_path / "old", FIRST_SEED), blessed_file)


def test_unreadable_inputs_are_one_line_errors(blessed_file, tmp_path):
    render = write_render(tmp_path / "new", 0)
    with pytest.raises(NoBlessedFileError, match="no such blessed file"):
        check_render(render, tmp_path / "missing.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(UnreadableFileError, match="not a blessed file"):
        check_render(render, tmp_path / "junk.npz")
    (render / "fresnel.exr").unlink()
    with pytest.raises(CheckRefused, match="no fresnel.exr"):
        check_render(render, blessed_file)
    with pytest.raises(NotARenderError, match="not a reference render directory"):
        check_render(tmp_path, blessed_file)


def test_another_code_version_is_a_note_not_a_failure(blessed_file, tmp_path):
    blessed = read_blessed(blessed_file)
    blessed.meta["code_version"] = "0000000000000000"
    write_blessed(blessed_file, blessed)
    report = check_render(write_render(tmp_path / "new", 0), blessed_file)
    assert report.passed and "0000000000000000" in report.notes[0]


def test_a_shipped_scene_name_finds_its_blessed_file(tmp_path, monkeypatch):
    monkeypatch.setattr(blessed_module, "BLESSED_DIR", tmp_path)
    with pytest.raises(NoBlessedFileError, match="reference bless --scene flat"):
        resolve_blessed("flat")
    (tmp_path / "flat.npz").write_bytes(b"")
    assert resolve_blessed("flat") == tmp_path / "flat.npz"
    assert resolve_blessed(tmp_path / "x.npz") == tmp_path / "x.npz"  # a path stays one
