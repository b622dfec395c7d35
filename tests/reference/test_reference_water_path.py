"""The water in Dr.Jit: the interface's optics equal ``scene.optics``; the view integrator gives
Mitsuba's ``volpath`` image with less noise on the water; the grid's point location and its
steepness certificate; the sun disk's normalisation."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from scene.loading import load_scene
from scene.optics import fresnel_dielectric, reflect, refract, sun_disk_mean_cosine
from tests.reference.reference_scenes import small_pool

pytestmark = pytest.mark.mitsuba


def unit(a: np.ndarray) -> np.ndarray:
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def to_np(v) -> np.ndarray:
    return np.stack([np.asarray(v.x), np.asarray(v.y), np.asarray(v.z)], -1).astype(float)


def test_interface_is_scene_optics_on_both_sides_and_past_the_critical_angle():
    from reference.backend import activate

    mi = activate()
    from reference.dielectric import interface

    rng = np.random.default_rng(7)
    normal = unit(rng.normal(size=(20000, 3)) * [0.3, 1.0, 0.3] + [0.0, 0.5, 0.0])
    d = unit(rng.normal(size=(20000, 3)))
    ior = 1.333
    face = interface(mi.Vector3f(*d.T.astype(np.float32)),
                     mi.Vector3f(*normal.T.astype(np.float32)), ior)
    cos = -np.sum(d * normal, -1)
    entering = cos > 0.0
    eta = np.where(entering, ior, 1.0 / ior)  # n_t / n_i
    expected, total = refract(d, normal, eta)
    assert total.any() and (~entering).any() and entering.any()
    np.testing.assert_allclose(np.asarray(face.fresnel), fresnel_dielectric(cos, eta), atol=2e-5)
    np.testing.assert_allclose(to_np(face.reflected), reflect(d, normal), atol=2e-5)
    crossing = ~total & (np.abs(cos) > 1e-3)
    np.testing.assert_allclose(to_np(face.refracted)[crossing], expected[crossing], atol=1e-4)
    np.testing.assert_allclose(np.asarray(face.radiance_scale), 1.0 / eta**2, rtol=1e-6)
    np.testing.assert_array_equal(np.asarray(face.entering), entering)


@pytest.mark.slow
def test_water_path_renders_the_volpath_image_with_less_noise_on_the_water(wavy_hybrid,
                                                                            preview_quality):
    from reference.backend import activate

    mi = activate()
    from reference.water_path import WaterPathIntegrator

    scene, hybrid, water = wavy_hybrid
    assert 60 < water.sum() < 200
    integrators = {"volpath": None,
                   "water_path": WaterPathIntegrator(hybrid.water, scene.water,
                                                     max_depth=preview_quality.max_depth)}
    stats = {}
    for name, integrator in integrators.items():
        extra = {} if integrator is None else {"integrator": integrator}
        images = np.array([np.array(mi.render(hybrid.scene, spp=256, seed=50 + k, **extra))
                           [..., :3] for k in range(4)], np.float64)
        stats[name] = images.mean(0), images.std(0, ddof=1) / 2.0  # mean, its standard error
    (a, sa), (b, sb) = stats["volpath"], stats["water_path"]
    for region in (water, ~water):
        se = np.sqrt(np.sum(sa[region] ** 2 + sb[region] ** 2)) / sa[region].size
        assert abs(b[region].mean() - a[region].mean()) < 4.0 * se
        assert np.sqrt(np.mean((b - a)[region] ** 2)) < 1.5 * np.sqrt(np.mean(
            (sa**2 + sb**2)[region]))
    # both branches at the surface and no free-flight coin flips: far less noise on the water
    assert np.sqrt(np.mean(sb[water] ** 2)) < 0.8 * np.sqrt(np.mean(sa[water] ** 2))


def test_locate_is_the_vertical_hit_and_steep_rays_never_meet_the_water_again():
    from reference.backend import activate

    mi = activate()
    from reference.mitsuba_scene import build_scene
    from reference.parts import receiver_parts

    scene = small_pool(waves=True)
    tracer = build_scene(scene, receiver_parts(scene), "tracer", size=(8, 8), spp=1,
                         max_depth=2, water_resolution=48, albedo_textures={})
    grid = tracer.water_grid
    wave = scene.water.waves[0]
    analytic = 2.0 * np.pi * wave.amplitude / wave.wavelength  # the sine's steepest slope
    assert 0.7 * analytic < grid.slope < 1.2 * analytic
    rng = np.random.default_rng(2)
    n = 5000
    x = rng.uniform(grid.lo[0], grid.hi[0], n).astype(np.float32)
    z = rng.uniform(grid.lo[2], grid.hi[2], n).astype(np.float32)
    face, bary, point, normal = grid.locate(mi.Float(x), mi.Float(z), mi.Bool(True))
    down = mi.Ray3f(mi.Point3f(mi.Float(x), 5.0, mi.Float(z)), mi.Vector3f(0.0, -1.0, 0.0))
    t, hit_face, hit_bary, hit = grid.intersect(down, mi.Bool(True))
    assert np.all(np.asarray(hit))
    np.testing.assert_allclose(5.0 - np.asarray(t), np.asarray(point.y), atol=2e-5)
    inside = (np.asarray(bary.x) > 1e-3) & (np.asarray(bary.y) > 1e-3) & (
        np.asarray(bary.x) + np.asarray(bary.y) < 0.999)
    assert np.mean(np.asarray(face)[inside] == np.asarray(hit_face)[inside]) == 1.0
    assert np.all(to_np(normal)[:, 1] > 0.9)
    # the slope is the steepest face's |grad h|, as the faces' own normals give it
    params = mi.traverse(tracer.water)
    tri = np.asarray(params["vertex_positions"], np.float64).reshape(-1, 3)[
        np.asarray(params["faces"], np.int64).reshape(-1, 3)]
    up = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    steepest = np.max(np.hypot(up[:, 0], up[:, 2]) / np.abs(up[:, 1]))
    assert grid.slope == pytest.approx(steepest * 1.01 + 1e-4, rel=1e-9)
    # directions just steeper than the steepest face, up and down, leave for good; shallower
    # ones come back often
    azimuth = rng.uniform(0.0, 2.0 * np.pi, n)
    for factor, must_miss in ((1.02, True), (0.2, False)):
        rise = factor * grid.slope
        d = unit(np.stack([np.cos(azimuth), rise * np.sign(rng.uniform(-1, 1, n)),
                           np.sin(azimuth)], -1)).astype(np.float32)
        direction = mi.Vector3f(*d.T)
        ray = mi.Interaction3f(0.0, 0.0, mi.Color0f(), point, normal).spawn_ray(direction)
        again = np.asarray(grid.intersect(ray, mi.Bool(True))[3])
        steep = np.asarray(grid.steep(direction))
        if must_miss:
            assert steep.all() and not again.any()
        else:
            assert not steep.any() and again.mean() > 0.05


def test_a_large_sun_delivers_its_irradiance_to_open_ground_and_to_the_water():
    from reference.backend import activate

    activate()
    from reference.direct_light import direct_irradiance
    from reference.light_tracer import trace_caustics
    from reference.mitsuba_scene import build_scene
    from reference.parts import TexelGrid, receiver_parts

    # uniform directions on a 6-degree disk have a mean cosine of 0.99726: without dividing
    # by it both would come out 0.27 % dark
    assert sun_disk_mean_cosine(np.radians(6.0)) == pytest.approx(0.997261, abs=1e-6)
    flat = load_scene("flat")
    results = {}
    for radius in (0.267, 6.0):
        scene = dataclasses.replace(flat, sun=dataclasses.replace(flat.sun,
                                                                   angular_radius_deg=radius))
        parts = receiver_parts(scene)
        tracer = build_scene(scene, parts, "tracer", size=(8, 8), spp=1, max_depth=2,
                             water_resolution=16, albedo_textures={})
        deck = next(p for p in parts if p.name == "deck_north")
        e = direct_irradiance(scene, tracer, deck, TexelGrid.for_part(deck, 8.0), rays=64)
        assert abs(e.mean() - scene.sun.direction[1]) < 6e-4
        grids = {p.name: TexelGrid.for_part(p, 4.0) for p in parts}
        results[radius] = trace_caustics(scene, tracer, parts, grids, photons=1 << 22)
    ratio = np.array(results[6.0].tallies["incident"]) / results[0.267].tallies["incident"]
    np.testing.assert_allclose(ratio, 1.0, atol=1e-3)


def test_roulette_keeps_paths_that_still_carry_light_and_changes_no_mean(wavy_hybrid):
    """Russian roulette with survival min(max(weight) / rr_weight, 0.95): the same mean as
    roulette on the bare weight (both unbiased), and less noise, because a path under the
    water that keeps a fair share of its pixel's radiance is no longer killed and re-weighted
    by its own small weight."""
    from reference.backend import activate

    mi = activate()
    import drjit as dr

    from reference.water_path import WaterPathIntegrator

    scene, hybrid, water = wavy_hybrid
    stats = {}
    for rr_weight in (1.0, 0.1):
        # roulette from the second vertex on, so that it decides most paths' length
        view = WaterPathIntegrator(hybrid.water, scene.water, max_depth=8, rr_depth=2,
                                   rr_weight=rr_weight)
        images = np.array([np.array(mi.render(hybrid.scene, integrator=view, spp=64,
                                              seed=dr.opaque(mi.UInt32, 70 + k)))[..., :3]
                           for k in range(6)], np.float64)
        stats[rr_weight] = images.mean(0), images.std(0, ddof=1) / np.sqrt(6)
    (a, sa), (b, sb) = stats[1.0], stats[0.1]
    se = np.sqrt(np.sum(sa[water] ** 2 + sb[water] ** 2)) / sa[water].size
    assert abs(b[water].mean() - a[water].mean()) < 4.0 * se
    assert np.sqrt(np.mean(sb[water] ** 2)) < 0.8 * np.sqrt(np.mean(sa[water] ** 2))
