"""Two renders of the same scene are bit-identical, and the render directory follows the
contract (names, shapes, meta)."""

from __future__ import annotations

import numpy as np
import pytest

from scene import load_scene
from scene.files import read_json
from scene.images import read_exr

pytestmark = pytest.mark.gl

SCALARS = ("water_mask", "fresnel", "caustics", "caustic_mask", "shadows", "solid_mask")
COLOURS = ("final", "reflection", "refraction", "absorption", "position", "normal")


def test_two_renders_are_bit_identical(gl):
    from realtime.render import render_buffers

    scene = load_scene("pool")
    first, _ = render_buffers(scene, size=(80, 64), geometry="grid")
    second, _ = render_buffers(scene, size=(80, 64), geometry="grid")
    assert set(first) == set(SCALARS + COLOURS)
    for name in first:
        assert first[name].tobytes() == second[name].tobytes(), name


def test_render_directory_contract(gl, tmp_path):
    from realtime import render_realtime
    from realtime.context import is_software

    meta = render_realtime(load_scene("pond"), tmp_path, size=(48, 32),
                           variants={"fresnel": "exact"})
    for name in SCALARS:
        assert read_exr(tmp_path / f"{name}.exr").shape == (32, 48), name
    for name in COLOURS:
        image = read_exr(tmp_path / f"{name}.exr")
        assert image.shape == (32, 48, 3) and image.dtype == np.float32, name
    assert (tmp_path / "final.png").stat().st_size > 100
    on_disk = read_json(tmp_path / "meta.json")
    assert on_disk["renderer"] == meta["renderer"] == "realtime"
    assert on_disk["scene"] == "pond" and on_disk["size"] == [48, 32]
    assert on_disk["variants"]["fresnel"] == "exact" and on_disk["variants"]["shadows"] == "seed"
    assert on_disk["gl"]["renderer"] and on_disk["gl"]["version"]
    # geometry="auto": the grid on software rasterisers, tessellation on GPUs.
    assert on_disk["geometry"] == ("grid" if is_software(gl) else "tessellation")
    assert on_disk["timing_method"] == ("cpu_after_finish" if is_software(gl)
                                        else "gl_timer_query")
    passes = {"water_surface", "shadow_map", "caustic_map", "reflection", "refraction",
              "water_depth", "final"}
    assert set(on_disk["timings"]) == passes
    assert on_disk["total_ms"] >= max(on_disk["timings"].values()) > 0.0
    # Masks are 0/1 and the water mask and solid mask cover the lower part of the image.
    for name in ("water_mask", "caustic_mask", "solid_mask"):
        assert set(np.unique(read_exr(tmp_path / f"{name}.exr"))) <= {0.0, 1.0}
    assert read_exr(tmp_path / "water_mask.exr").mean() > 0.2


def test_passes_are_wired_in_order():
    from realtime.passes.base import Pass
    from realtime.pipeline import PASSES, check_order

    passes = [cls() for cls in PASSES]
    check_order(passes)
    assert [p.name for p in passes][-1] == "final"

    class Early(Pass):
        name, reads, writes = "early", ("final_colour",), ()

    with pytest.raises(RuntimeError, match="early reads"):
        check_order([Early(), *passes])


def test_nan_in_a_buffer_is_a_user_error():
    from realtime.errors import RenderError
    from realtime.render import check_finite
    from scene.errors import UserError

    good = {"final": np.ones((4, 4, 3), np.float32)}
    check_finite("pool", good)
    bad = {**good, "fresnel": np.array([[0.5, np.nan], [np.inf, 0.0]], np.float32)}
    with pytest.raises(RenderError, match="2 NaN or infinite values in its fresnel") as caught:
        check_finite("pool", bad)
    assert isinstance(caught.value, UserError)


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_forked_child_gets_a_context_error_instead_of_hanging(gl):
    import os
    import time

    from realtime.context import get_context
    from realtime.errors import ContextError

    pid = os.fork()
    if pid == 0:  # the child: must fail fast, never touch the parent's EGL state
        try:
            get_context()
        except ContextError:
            os._exit(3)
        os._exit(4)
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            assert os.waitstatus_to_exitcode(status) == 3
            break
        time.sleep(0.05)
    else:
        os.kill(pid, 9)
        pytest.fail("the forked child hung")
    assert get_context() is gl  # the parent keeps its context
