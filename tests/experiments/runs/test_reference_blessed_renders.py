"""The shipped blessed files keep the reference from regressing: a new seed of the current code
passes ``check`` for every shipped scene, and the pool fails with its sun 3% brighter or with
the Fresnel reflectance 0.02 too high (in the view, the light tracer and the terms alike).

Each test renders one seed at the blessed size and quality (32x24 preview)."""

from __future__ import annotations

import numpy as np
import pytest

import reference
from experiments.runs.blessed import read_blessed, resolve_blessed
from experiments.runs.reference_check import check_render, report_lines
from experiments.runs.reproduce import record_scene
from scene.loading import load_scene, shipped_scenes, with_overrides

pytestmark = pytest.mark.mitsuba

NEW_SEED = 0  # the default seed of `render reference`, never a blessed one


def render_and_check(rendered, recorded, out):
    """Render ``rendered`` at the blessed settings of ``recorded``'s scene, record it as a
    render of ``recorded`` (a regression of the code, not a change of the scene) and check."""
    path = resolve_blessed(recorded.name)
    meta = read_blessed(path).meta
    size = tuple(meta["size"])
    reference.render_reference(rendered, out, size=size, quality=meta["quality"],
                               seed=NEW_SEED)
    record_scene(out, recorded, size, {"quality": meta["quality"], "seed": NEW_SEED})
    report = check_render(out, path)
    return report, "\n".join(report_lines(report))


# scenes whose receiver textures (their area at the preview quality's texel density, not the
# image size) make one render take well over the time of a test in `make test`
SLOW_SCENES = {"ocean"}


@pytest.mark.parametrize("name", [pytest.param(name, marks=pytest.mark.slow)
                                  if name in SLOW_SCENES else name
                                  for name in sorted(shipped_scenes())])
def test_a_new_seed_passes_the_shipped_blessed_file(name, tmp_path):
    scene = load_scene(name)
    report, lines = render_and_check(scene, scene, tmp_path / name)
    assert report.passed, lines


def test_the_pool_with_a_sun_three_percent_brighter_fails(tmp_path):
    pool = load_scene("pool")
    brighter = with_overrides(pool, {"sun.irradiance": [1.03 * e for e in pool.sun.irradiance]})
    report, lines = render_and_check(brighter, pool, tmp_path / "pool")
    assert not report.passed, lines
    assert not next(b for b in report.buffers if b.name == "final").passed, lines


def test_the_pool_with_the_fresnel_term_off_by_two_hundredths_fails(tmp_path, monkeypatch):
    from reference.backend import activate

    activate()  # Dr.Jit and the Mitsuba modules below load after the backend is chosen
    import drjit as dr

    from reference import photon_kernel, terms, water_path

    def reflect_more(interface):
        def shifted(*args, **kwargs):
            face = interface(*args, **kwargs)
            face.fresnel = dr.clip(face.fresnel + 0.02, 0.0, 1.0)
            return face
        return shifted

    for module in (water_path, photon_kernel, terms):
        monkeypatch.setattr(module, "interface", reflect_more(module.interface))
    exact = terms.fresnel_dielectric
    monkeypatch.setattr(terms, "fresnel_dielectric",
                        lambda *args: np.clip(exact(*args) + 0.02, 0.0, 1.0))
    pool = load_scene("pool")
    report, lines = render_and_check(pool, pool, tmp_path / "pool")
    assert not report.passed, lines
    fresnel = next(b for b in report.buffers if b.name == "fresnel")
    assert fresnel.pixel.method == "exact" and not fresnel.passed, lines
