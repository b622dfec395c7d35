"""Real renders through the cache and the executors (local processes, a dask LocalCluster)."""

import numpy as np
import pytest

from experiments.runs.cache import RenderFailed, execute_render, render_dir, render_spec
from experiments.runs.executors import ExecutorError, run_renders
from scene.images import read_exr
from scene.loading import load_scene

SIZE = (48, 40)
CONTRACT = ("final", "water_mask", "reflection", "refraction", "fresnel", "absorption",
            "caustics", "caustic_mask", "shadows", "solid_mask", "position", "normal")


def realtime_specs():
    import realtime

    variants = {effect: "seed" for effect in realtime.effect_variants()}
    scene = load_scene("pool")
    return [render_spec("realtime", scene, SIZE, {"variants": dict(variants, **extra),
                                                  "geometry": "auto"})
            for extra in ({}, {"fresnel": "schlick"})]


@pytest.mark.gl
def test_execute_render_fills_the_cache_once(tmp_path):
    spec = realtime_specs()[0]
    meta = execute_render(spec, str(tmp_path))
    final = render_dir(tmp_path, spec)
    for stem in CONTRACT:
        image = read_exr(final / f"{stem}.exr")
        assert image.shape[:2] == (SIZE[1], SIZE[0]), stem
        assert np.isfinite(image).all(), stem
    assert (final / "spec.json").is_file() and meta["renderer"] == "realtime"
    stamp = (final / "final.exr").stat().st_mtime_ns
    assert execute_render(spec, str(tmp_path)) == meta
    assert (final / "final.exr").stat().st_mtime_ns == stamp
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([".partial", final.name])
    assert not list((tmp_path / ".partial").iterdir())


@pytest.mark.gl
@pytest.mark.slow
def test_dask_cluster_gives_the_same_renders_as_local_workers(tmp_path):
    specs = realtime_specs()
    events = {"local": [], "dask": []}
    run_renders("local", specs, tmp_path / "local", workers=2,
                on_start=lambda key: events["local"].append(("start", key)),
                on_done=lambda key, meta: events["local"].append(("done", key)))
    run_renders("dask", specs, tmp_path / "dask", workers=2,
                on_start=lambda key: events["dask"].append(("start", key)),
                on_done=lambda key, meta: events["dask"].append(("done", key)))
    for kind in events:
        assert sorted(k for e, k in events[kind] if e == "done") == sorted(s["key"] for s in specs)
    for spec in specs:
        for stem in CONTRACT:
            a = read_exr(render_dir(tmp_path / "local", spec) / f"{stem}.exr")
            b = read_exr(render_dir(tmp_path / "dask", spec) / f"{stem}.exr")
            np.testing.assert_allclose(a, b, atol=1e-5, err_msg=stem)
    # the Schlick variant changes the Fresnel weight only where there is water
    seed, schlick = (read_exr(render_dir(tmp_path / "local", s) / "fresnel.exr") for s in specs)
    assert not np.allclose(seed, schlick)


def test_bad_executor_settings_are_user_errors(tmp_path):
    with pytest.raises(ExecutorError):
        run_renders("local", [], tmp_path, workers=-1, on_start=print, on_done=print)
    with pytest.raises(ExecutorError):
        run_renders("slurm", [], tmp_path, on_start=print, on_done=print)


@pytest.mark.parametrize("workers", [0, 1])
def test_a_refused_render_comes_back_as_one_user_error(tmp_path, workers):
    spec = render_spec("reference", load_scene("pool"), SIZE, {"quality": "preview", "seed": 0})
    spec["scene"]["camera"]["fov_deg"] = 500.0
    with pytest.raises(RenderFailed, match="camera.fov_deg"):
        run_renders("local", [spec], tmp_path, workers=workers, on_start=print, on_done=print)
    assert not render_dir(tmp_path, spec).exists()
    assert not list((tmp_path / ".partial").iterdir())
