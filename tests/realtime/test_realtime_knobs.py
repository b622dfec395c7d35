"""Each effect buffer responds to its knob, and each variant computes what it says."""

from __future__ import annotations

import numpy as np
import pytest

from scene import load_scene
from scene.optics import fresnel_dielectric, fresnel_schlick
from tests.realtime.straight_rays import receivers

pytestmark = pytest.mark.gl

CALM = {f"water.waves.{i}.amplitude": 0.0 for i in range(3)}


def water(buffers):
    return buffers["water_mask"] > 0.5


def test_larger_caustic_gaussian_smooths_the_caustic_factor(rendered):
    # On the level floor the buffer is the caustic factor times the sun's elevation sine.
    scene = load_scene("pool")
    sharp, _ = rendered("pool", 96, overrides={"realtime.caustic_sigma": 0.01})
    wide, _ = rendered("pool", 96, overrides={"realtime.caustic_sigma": 0.08})
    _, normal, _, clear = receivers(scene, sharp["position"])
    mask = ((sharp["caustic_mask"] > 0.5) & (sharp["shadows"] == 1.0) & clear
            & (sharp["water_mask"] > 0.5) & (normal[..., 1] == 1.0))
    assert mask.sum() > 1000
    sharp_factor = sharp["caustics"][mask] / scene.sun.direction[1]
    wide_factor = wide["caustics"][mask] / scene.sun.direction[1]
    assert np.std(wide_factor) < 0.7 * np.std(sharp_factor)
    assert np.max(sharp_factor) > 1.3  # focused light


def test_zero_amplitude_makes_dudv_vanish(rendered):
    calm, _ = rendered("pool", 96, overrides=CALM)
    still_mirror, _ = rendered("pool", 96, overrides={**CALM, "realtime.reflection_strength": 0.0,
                                                      "realtime.refraction_strength": 0.0})
    mask = water(calm)
    assert np.allclose(calm["normal"][mask], (0.0, 1.0, 0.0), atol=1e-6)
    assert np.array_equal(calm["reflection"], still_mirror["reflection"])
    assert np.array_equal(calm["refraction"], still_mirror["refraction"])
    wavy, _ = rendered("pool", 96)
    wavy_unperturbed, _ = rendered("pool", 96, overrides={"realtime.reflection_strength": 0.0})
    both = water(wavy) & water(wavy_unperturbed)
    assert np.mean(np.abs(wavy["reflection"][both] - wavy_unperturbed["reflection"][both])) > 1e-3


@pytest.mark.parametrize("variant, knob, clear_value, murky_value", [
    ("linear_depth", "realtime.murk_depth", 40.0, 2.0),
    ("seed", "realtime.murk_z_scale", 0.5, 8.0),
])
def test_murk_grows_with_its_knob(rendered, variant, knob, clear_value, murky_value):
    variants = {"absorption": variant}
    clear, _ = rendered("pool", 96, variants=variants, overrides={knob: clear_value})
    murky, _ = rendered("pool", 96, variants=variants, overrides={knob: murky_value})
    mask = water(clear) & water(murky)
    a, b = clear["absorption"][mask], murky["absorption"][mask]
    assert np.all((0.0 <= b) & (b <= a + 1e-6)) and np.mean(a - b) > 0.1
    assert np.array_equal(a[:, 0], a[:, 2])  # the report's murk is grey


def test_beer_lambert_variant_absorbs_red_most(rendered):
    buffers, _ = rendered("pool", 96, variants={"absorption": "beer_lambert"})
    t = buffers["absorption"][water(buffers)]
    assert np.all(t[:, 0] <= t[:, 1]) and np.all(t[:, 1] <= t[:, 2])
    assert np.mean(t[:, 2] - t[:, 0]) > 0.01


@pytest.mark.parametrize("variant", ["seed", "schlick", "exact"])
def test_fresnel_variants_compute_their_formula(rendered, variant):
    buffers, _ = rendered("pool", 96, variants={"fresnel": variant})
    scene = load_scene("pool")
    mask = water(buffers)
    p, n = buffers["position"][mask].astype(np.float64), buffers["normal"][mask]
    view = np.asarray(scene.camera.position) - p
    view /= np.linalg.norm(view, axis=-1, keepdims=True)
    cos = np.sum(view * n, axis=-1)
    want = {"seed": 1.0 - np.clip(cos, 0.0, 1.0),
            "schlick": fresnel_schlick(cos, scene.water.ior),
            "exact": fresnel_dielectric(cos, scene.water.ior)}[variant]
    assert np.max(np.abs(buffers["fresnel"][mask] - want)) < 2e-3
    if variant == "seed":
        final = buffers["final"][mask]
        r = buffers["fresnel"][mask][:, None]
        assert np.all(final >= 0.0) and r.mean() > 0.2  # the dot product over-reflects


def test_shadow_variants_and_bias(rendered):
    seed, _ = rendered("pool", 96)
    pcf, _ = rendered("pool", 96, variants={"shadows": "pcf"})
    biased, _ = rendered("pool", 96, overrides={"realtime.shadow_bias": 0.5})
    solid = seed["solid_mask"] > 0.5
    assert set(np.unique(seed["shadows"][solid])) <= {0.0, 1.0}
    assert 0.02 < np.mean(seed["shadows"][solid] == 0.0) < 0.5
    fractional = (pcf["shadows"] > 0.0) & (pcf["shadows"] < 1.0)
    assert fractional.sum() > 20
    assert abs(pcf["shadows"][solid].mean() - seed["shadows"][solid].mean()) < 0.05
    # half the depth range of bias lights every pixel the seed lights and most it shadows;
    # what stays dark is mostly faces turned away from the sun, which no bias changes
    assert np.all(biased["shadows"][solid] >= seed["shadows"][solid])
    assert np.mean(biased["shadows"][solid] == 0.0) < 0.6 * np.mean(seed["shadows"][solid] == 0)


def test_normal_map_variant_is_flat_with_wave_normals(rendered):
    buffers, _ = rendered("pool", 96, variants={"geometry": "normal_map"})
    mask = water(buffers)
    assert np.max(np.abs(buffers["position"][mask, 1] - 0.0)) < 1e-6
    assert np.mean(buffers["normal"][mask, 1] < 0.9999) > 0.5


def test_snell_refraction_variant_bends_the_lookup(rendered):
    calm_seed, _ = rendered("pool", 96, overrides=CALM)
    calm_snell, _ = rendered("pool", 96, overrides=CALM, variants={"refraction": "snell"})
    mask = water(calm_seed) & water(calm_snell)
    difference = np.abs(calm_snell["refraction"][mask] - calm_seed["refraction"][mask])
    # Still water: the seed has no offset at all, Snell's law still bends every ray.
    assert np.mean(difference) > 0.01
    assert np.array_equal(calm_seed["fresnel"], calm_snell["fresnel"])


def test_caustic_gain_scales_the_factor_and_refraction_strength_the_offset(rendered):
    base, _ = rendered("pool", 96)
    doubled, _ = rendered("pool", 96, overrides={"realtime.caustic_gain": 2.0})
    mask = base["caustic_mask"] > 0.5
    assert np.allclose(doubled["caustics"][mask], 2.0 * base["caustics"][mask], rtol=1e-5,
                       atol=1e-6)
    straight, _ = rendered("pool", 96, overrides={"realtime.refraction_strength": 0.0})
    both = water(base) & water(straight)
    assert np.mean(np.abs(base["refraction"][both] - straight["refraction"][both])) > 1e-3
    assert np.array_equal(base["reflection"], straight["reflection"])


def test_seed_refraction_offset_scales_with_one_minus_the_raw_depth_to_a_power(rendered):
    # The seed's factor 1 - z^p: p -> 0 makes z^p = 1 (no offset at all); p -> infinity makes
    # it 0 (the full strength everywhere), which is water_depth with depth^0 and the same
    # strength. The shipped power lies in between, weaker than the full strength.
    strength = load_scene("pool").realtime.refraction_strength
    straight, _ = rendered("pool", 96, overrides={"realtime.refraction_strength": 0.0})
    none, _ = rendered("pool", 96, overrides={"realtime.refraction_z_power": 1e-9})
    full, _ = rendered("pool", 96, overrides={"realtime.refraction_z_power": 1e9})
    base, _ = rendered("pool", 96)
    constant, _ = rendered("pool", 96, variants={"refraction": "water_depth"},
                           overrides={"realtime.refraction_depth_power": 0.0,
                                      "realtime.refraction_depth_strength": strength})
    unscaled, _ = rendered("pool", 96, variants={"refraction": "water_depth"},
                           overrides={"realtime.refraction_depth_strength": 0.0})
    mask = water(straight)
    assert np.max(np.abs(none["refraction"] - straight["refraction"])) < 1e-5
    assert np.array_equal(unscaled["refraction"], straight["refraction"])
    assert np.max(np.abs(full["refraction"][mask] - constant["refraction"][mask])) < 1e-5

    def shift(b):
        return np.mean(np.abs(b["refraction"][mask] - straight["refraction"][mask]))

    assert 1e-3 < shift(base) < shift(full)


def test_linear_murk_and_beer_lambert_use_the_true_depth_below_the_surface(rendered):
    # Still water: the straight view ray below the surface has a known length, and the two
    # depth buffers must give it (and its component along the view axis). The seed's murk on
    # the raw depth values is checked in test_realtime_depth_seeds.py.
    scene = load_scene("pool")
    linear, _ = rendered("pool", 96, overrides=CALM, variants={"absorption": "linear_depth"})
    beer, _ = rendered("pool", 96, overrides=CALM, variants={"absorption": "beer_lambert"})
    eye = np.asarray(scene.camera.position)
    forward = np.asarray(scene.camera.target) - eye
    forward /= np.linalg.norm(forward)
    p = linear["position"].astype(np.float64)
    hit, _, length, clear = receivers(scene, p)
    mask = water(linear) & clear
    assert mask.sum() > 300
    want = np.exp(-np.asarray(scene.water.absorption) * length[mask][:, None])
    assert np.max(np.abs(beer["absorption"][mask] - want)) < 2e-3
    rt = scene.realtime
    depth = ((hit - p) @ forward)[mask]
    d = np.clip(depth / rt.murk_depth, 0.0, 1.0) ** rt.murk_power
    assert np.max(np.abs(linear["absorption"][mask, 0] - (1.0 - d))) < 2e-3


def test_faces_turned_away_from_the_sun_see_no_sun(rendered):
    # The ocean's low sun shines from -z: the inner face of the north wall (normal +z) is turned
    # away from it, so its visibility is 0 as in the reference, whatever the shadow map says.
    # Raised walls show that face above the water, where the buffers see the wall itself.
    buffers, _ = rendered("ocean", 64, overrides={"pool.rim": 6.0})
    solid = buffers["solid_mask"] > 0.5
    sun = np.asarray(load_scene("ocean").sun.direction)
    away = solid & (buffers["normal"] @ sun < -0.05) & (buffers["water_mask"] < 0.5)
    facing = solid & (buffers["normal"] @ sun > 0.05) & (buffers["water_mask"] < 0.5)
    assert away.sum() > 50
    assert np.all(buffers["shadows"][away] == 0.0)
    assert np.all(buffers["shadows"][facing] == 1.0)


def test_caustic_irradiance_is_gated_by_the_shadow_map(rendered):
    buffers, _ = rendered("pool", 96)
    under = buffers["caustic_mask"] > 0.5
    shadowed = under & (buffers["shadows"] == 0.0)
    lit = under & (buffers["shadows"] == 1.0)
    assert shadowed.sum() > 20 and lit.sum() > 1000
    assert np.all(buffers["caustics"][shadowed] == 0.0)
    assert buffers["caustics"][lit].mean() > 0.3  # factor x cosine: ~1 x 0.92 on the floor
