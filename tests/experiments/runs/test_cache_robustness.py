"""Locks, damaged cache folders, render claims, overrides and refusals before rendering."""

from __future__ import annotations

import subprocess
import sys
import threading
import time

import pytest

from experiments.runs import cache, lock
from experiments.study.plan import make_plan
from experiments.study.runner import run_study
from experiments.study.study_file import study_from_dict
from realtime.texture_memory import TextureMemoryError, check_fits
from scene.errors import SceneError, UserError
from scene.loading import load_scene, with_overrides
from tests.experiments.study_fixtures import STUDY, VARIANTS
from waterbench.cli import main
from waterbench.overrides import apply_sets, parse_sets


def _study():
    return study_from_dict(dict(STUDY), "synthetic.toml", known_variants=VARIANTS)


def test_second_run_on_a_locked_folder_exits_2_naming_the_lock(study_out, capsys):
    study, _plan, out = study_out
    owner = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        out.mkdir(parents=True, exist_ok=True)
        (out / ".lock").write_text(f'{{"pid": {owner.pid}, "host": "{lock.socket.gethostname()}"'
                                   ', "started": 0, "what": "study run"}')
        with pytest.raises(lock.LockedError, match=rf"\.lock.*pid {owner.pid}"):
            run_study(study, out, workers=0, show_progress=False, variants=VARIANTS)
        assert not (out / "results.parquet").exists()
    finally:
        owner.kill()
        owner.wait()
    summary = run_study(study, out, workers=0, show_progress=False, variants=VARIANTS)
    assert len(summary.table) and not (out / ".lock").exists()  # the stale lock recovered


def test_cli_names_the_lock(study_out, capsys, monkeypatch):
    _study_, _plan, out = study_out
    out.mkdir(parents=True, exist_ok=True)
    with lock.StudyLock(out):
        assert main(["study", "run", "smoke", "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"{out / '.lock'}" in err and "pid" in err, err


def test_damaged_cache_folders_are_reported_and_rendered_again(study_out, capsys):
    study, plan, out = study_out
    specs = list(plan.renders.values())
    cache_dir = out / "renders"
    truncated, unparsable = specs[0], specs[1]
    exr = cache.render_dir(cache_dir, truncated) / "final.exr"
    meta = cache.render_dir(cache_dir, truncated) / "meta.json"
    meta.write_text(meta.read_text().replace('"renderer"', '"files": {"final.exr": '
                                             f'{exr.stat().st_size}}}, "renderer"'))
    exr.write_bytes(exr.read_bytes()[:100])
    (cache.render_dir(cache_dir, unparsable) / "meta.json").write_text('{"renderer": ')
    assert not cache.is_cached(cache_dir, truncated)
    assert not cache.is_cached(cache_dir, unparsable)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "final.exr: 100 bytes" in err[0] and "meta.json" in err[1], err
    assert not cache.render_dir(cache_dir, truncated).exists()
    assert cache.is_cached(cache_dir, specs[2])


def test_two_workers_never_make_the_same_render(tmp_path, monkeypatch):
    import realtime

    made = []

    def slow_render(scene, work, **_options):
        made.append(work)
        time.sleep(0.5)
        (work / "final.exr").write_bytes(b"x")
        return {"renderer": "realtime", "size": [16, 16]}

    monkeypatch.setattr(realtime, "render_realtime", slow_render)
    spec = next(s for s in make_plan(_study(), VARIANTS).renders.values()
                if s["renderer"] == "realtime")
    metas = []
    threads = [threading.Thread(target=lambda: metas.append(cache.execute_render(
        spec, str(tmp_path)))) for _ in range(3)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert len(made) == 1 and len(metas) == 3 and metas[0] == metas[1] == metas[2]
    assert not [p for p in (tmp_path / ".partial").iterdir()]


def test_a_stale_render_claim_is_taken_over(tmp_path):
    claim = tmp_path / ".partial" / ".claim-x"
    claim.parent.mkdir()
    claim.write_text(f'{{"pid": 999999999, "host": "{lock.socket.gethostname()}"}}')
    assert lock.claim(claim, "render x") and lock.read_owner(claim)["pid"] > 0
    lock.release(claim)
    assert not claim.exists()


def test_set_overrides_parse_toml_values_and_validate():
    assert parse_sets(["water.waves.0.amplitude=0.1", "camera.position=[0.0, 2.0, 5.0]",
                       "realtime.shadow_culling=front", "sky.radiance=[1, 1, 1]"]) == {
        "water.waves.0.amplitude": 0.1, "camera.position": [0.0, 2.0, 5.0],
        "realtime.shadow_culling": "front", "sky.radiance": [1, 1, 1]}
    pool = load_scene("pool")
    assert apply_sets(pool, ["camera.distance=12"]) == with_overrides(pool,
                                                                      {"camera.distance": 12})
    for bad, key in (("water.waves.0.amplitude=abc", "amplitude"), ("nothing", "KEY=VALUE"),
                     ("camera.nope=1", "camera.nope"), ("camera.fov_deg.x=1", "fov_deg"),
                     ("water.level=1e400", "water.level"), ("x..y=1", "x..y")):
        with pytest.raises(UserError, match=key):
            apply_sets(pool, [bad])


REFUSED = [  # pool: 8 m square, floor -1.6 m, deck at 0.15 m 4 m wide, ball r 0.6 at x -1.2
    ({"water.waves.0.amplitude": 1e6}, "water.waves", "amplitudes"),
    ({"camera.position.1": -50.0}, "camera.position", "below pool.floor"),
    ({"camera.position": [0.5, -0.5, 2.0]}, "camera.position", "under water"),
    ({"camera.position": [0.5, 0.0, 2.0]}, "camera.position", "under water"),  # in the waves
    ({"camera.position": [6.0, 0.0, 0.0]}, "camera.position", "ground block"),
    ({"camera.position": [0.0, -1.8, 6.0]}, "camera.position", "below pool.floor"),
    ({"camera.position": [-1.2, 0.4, 0.5]}, "camera.position", r"inside objects\[0\]"),
    ({"sun.direction": [0.0, -1.0, 0.2]}, "sun.direction", "horizon"),
]


@pytest.mark.parametrize("override, key, reason", REFUSED)
def test_values_that_cannot_render_are_refused_when_loaded(override, key, reason):
    with pytest.raises(SceneError, match=reason) as error:
        with_overrides(load_scene("pool"), override, "--set")
    assert error.value.key == key


@pytest.mark.parametrize("position", [[0.5, 0.5, 2.0], [6.0, 0.3, 0.0], [0.0, 1.0, 20.0],
                                      [-1.2, 1.0, 0.5]])
def test_cameras_just_clear_of_water_and_solids_are_accepted(position):
    scene = with_overrides(load_scene("pool"), {"camera.position": position})
    assert list(scene.camera.position) == position


@pytest.mark.parametrize("renderer", ["realtime", "reference"])
def test_a_camera_under_water_is_one_line_naming_the_key(renderer, tmp_path, capsys):
    code = main(["render", renderer, "--scene", "pool", "--out", str(tmp_path / "out"),
                 "--size", "16x16", "--set", "camera.position=[0.5, -0.5, 2.0]"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "camera.position" in err[0], err
    assert not (tmp_path / "out" / "meta.json").exists()


def test_texture_memory_estimate_refuses_naming_the_knob(monkeypatch):
    scene = with_overrides(load_scene("pool"), {"realtime.caustic_map_size": 8192})
    monkeypatch.setenv("WATERBENCH_TEXTURE_MEMORY_MB", "1024")
    with pytest.raises(TextureMemoryError, match="realtime.caustic_map_size"):
        check_fits(scene, (64, 64))
    assert check_fits(load_scene("pool"), (64, 64)) < 1024 * 1024 * 1024
    code = main(["render", "realtime", "--scene", "pool", "--out", "/nonexistent/x",
                 "--set", "realtime.caustic_map_size=8192", "--size", "16x16"])
    assert code == 2
