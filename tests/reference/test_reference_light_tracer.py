"""The light tracer against closed forms: flat-water floor irradiance, energy conservation and
noise that falls as 1/sqrt(N)."""

from __future__ import annotations

import numpy as np
import pytest

from scene.loading import load_scene
from scene.optics import fresnel_dielectric
from tests.reference.reference_scenes import small_pool

pytestmark = pytest.mark.mitsuba


def trace(scene, photons, seed=0, texels_per_metre=8.0):
    from reference.backend import activate

    activate()
    from reference.light_tracer import trace_caustics
    from reference.mitsuba_scene import build_scene
    from reference.parts import TexelGrid, receiver_parts

    parts = receiver_parts(scene)
    grids = {p.name: TexelGrid.for_part(p, texels_per_metre) for p in parts}
    tracer = build_scene(scene, parts, "tracer", size=(8, 8), spp=1, max_depth=4,
                         water_resolution=64, albedo_textures={})
    return trace_caustics(scene, tracer, parts, grids, photons=photons, seed=seed), grids


@pytest.fixture(scope="module")
def flat_trace():
    return trace(load_scene("flat"), 1 << 22)


def test_flat_floor_irradiance_is_cos_times_fresnel_transmission(flat_trace):
    result, grids = flat_trace
    scene = load_scene("flat")
    cos_i = scene.sun.direction[1]
    expected = cos_i * (1.0 - fresnel_dielectric(cos_i, scene.water.ior))
    floor = result.relative["floor"][..., 1]
    grid = grids["floor"]
    u, v = grid.centres()
    # sunlit: away from the walls' shadows (the central 4 m of the 6 m floor)
    central = (np.abs(u - 3.0) < 2.0) & (np.abs(v - 3.0) < 2.0)
    assert abs(floor[central].mean() / expected - 1.0) < 0.02
    sigma = np.sqrt(np.mean(result.noise("floor")[..., 1][central] ** 2))
    assert sigma < 0.05 * expected
    assert np.mean(np.abs(floor[central] - expected) < 4.0 * sigma) > 0.99
    assert abs(np.median(floor[central]) / expected - 1.0) < 0.03


def test_flat_water_reflects_the_fresnel_fraction(flat_trace):
    result, _ = flat_trace
    scene = load_scene("flat")
    cos_i = scene.sun.direction[1]
    t = {k: np.asarray(v) for k, v in result.tallies.items()}
    reflected = (t["escaped"] + t["deposited_air"]) / t["incident"]
    f = fresnel_dielectric(cos_i, scene.water.ior)
    binomial = np.sqrt(f * (1 - f) / result.photons)
    assert np.all(np.abs(reflected - f) < 5 * binomial + 1e-3)
    assert np.all(t["absorbed"] == 0.0)


def test_energy_is_conserved_with_waves_and_absorption():
    scene = small_pool(waves=True, absorption=(0.9, 0.35, 0.1))
    result, _ = trace(scene, 1 << 20, seed=3)
    t = {k: np.asarray(v) for k, v in result.tallies.items()}
    out = t["deposited_water"] + t["deposited_air"] + t["absorbed"] + t["escaped"]
    out = out + t["truncated"]
    assert np.all(t["incident"] > 0)
    np.testing.assert_allclose(out, t["incident"], rtol=1e-4)
    assert np.all(t["absorbed"] > 0) and t["absorbed"][0] > t["absorbed"][2]
    assert np.all(t["truncated"] < 1e-3 * t["incident"])


def test_irradiance_maps_integrate_to_the_deposited_flux():
    scene = small_pool(waves=True, absorption=(0.3, 0.1, 0.05))
    result, grids = trace(scene, 1 << 20, seed=5)
    e_sun = np.asarray(scene.sun.irradiance)
    flux = sum((result.relative[name] * e_sun).sum((0, 1)) * grid.texel_area
               for name, grid in grids.items() if not name.startswith("object"))
    deposited = np.asarray(result.tallies["deposited_water"]) + np.asarray(
        result.tallies["deposited_air"])
    np.testing.assert_allclose(flux, deposited, rtol=1e-3)


def test_noise_falls_as_one_over_sqrt_n():
    scene = small_pool(waves=True)
    small, _ = trace(scene, 1 << 19, seed=11, texels_per_metre=16.0)
    large, _ = trace(scene, 1 << 21, seed=12, texels_per_metre=16.0)

    def rms(result):
        lit = result.relative["floor"][..., 1] > 0.05
        return np.sqrt(np.mean(result.noise("floor")[..., 1][lit] ** 2))

    ratio = rms(small) / rms(large)
    assert 1.6 < ratio < 2.5, ratio
