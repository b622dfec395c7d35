"""Exact Fresnel, Schlick, the report's factor, reflection, refraction, Beer-Lambert."""

import numpy as np
import pytest

from scene.optics import (
    beer_lambert,
    fresnel_dielectric,
    fresnel_dot_product,
    fresnel_schlick,
    reflect,
    refract,
)

N_WATER = 1.333


def test_normal_incidence_air_to_water():
    assert fresnel_dielectric(1.0, N_WATER) == pytest.approx(0.0204, abs=5e-5)
    assert fresnel_dielectric(1.0, N_WATER) == pytest.approx(((N_WATER - 1) / (N_WATER + 1)) ** 2)


def test_total_internal_reflection_from_inside():
    critical = np.degrees(np.arcsin(1.0 / N_WATER))
    assert critical == pytest.approx(48.6, abs=0.05)
    below = np.cos(np.radians(critical - 0.5))
    beyond = np.cos(np.radians(np.linspace(critical + 0.01, 89.9, 50)))
    assert fresnel_dielectric(below, 1.0 / N_WATER) < 1.0
    np.testing.assert_array_equal(fresnel_dielectric(beyond, 1.0 / N_WATER), 1.0)
    assert fresnel_schlick(beyond[0], 1.0 / N_WATER) == 1.0


def test_grazing_incidence_past_the_critical_angle_reflects_everything_without_dividing_0_by_0():
    # cos_i = 0 with eta <= 1 (water of index 1, or from inside the water): cos_t is 0 too;
    # numpy's warning of a 0 / 0 is an error under pytest's settings
    np.testing.assert_array_equal(fresnel_dielectric(0.0, np.array([1.0, 1.0 / N_WATER])), 1.0)
    assert fresnel_dielectric(0.0, N_WATER) == 1.0


def test_reflectance_plus_transmittance_is_one():
    cos = np.cos(np.radians(np.linspace(0, 89.9, 200)))
    r = fresnel_dielectric(cos, N_WATER)
    # Transmittance from the Fresnel amplitude coefficients, independently of R.
    cos_t = np.sqrt(1 - (1 - cos**2) / N_WATER**2)
    t_s = 2 * cos / (cos + N_WATER * cos_t)
    t_p = 2 * cos / (N_WATER * cos + cos_t)
    t = 0.5 * (t_s**2 + t_p**2) * (N_WATER * cos_t / cos)
    np.testing.assert_allclose(r + t, 1.0, atol=1e-12)
    assert np.all(np.diff(r) > 0)  # reflectance grows towards grazing


def test_schlick_close_to_exact_below_70_degrees():
    cos = np.cos(np.radians(np.linspace(0, 70, 141)))
    assert np.max(np.abs(fresnel_schlick(cos, N_WATER) - fresnel_dielectric(cos, N_WATER))) < 0.05


def test_dot_product_factor():
    view = np.array([[0, 1, 0], [np.sin(0.5), np.cos(0.5), 0], [1, 0, 0], [0, -1, 0]])
    normal = np.array([0.0, 1.0, 0.0])
    np.testing.assert_allclose(fresnel_dot_product(view, normal), [1, np.cos(0.5), 0, 0])


def test_reflect_and_refract_obey_snell():
    theta = np.radians(np.linspace(1, 85, 30))
    incident = np.stack([np.sin(theta), -np.cos(theta), np.zeros_like(theta)], -1)
    normal = np.array([0.0, 1.0, 0.0])
    mirrored = reflect(incident, normal)
    np.testing.assert_allclose(mirrored, incident * [1, -1, 1])
    out, total = refract(incident, normal, N_WATER)
    assert not total.any()
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1.0)
    np.testing.assert_allclose(out[:, 0], np.sin(theta) / N_WATER)  # sin t = sin i / n
    assert np.all(out[:, 1] < 0)
    up = np.stack([np.sin(theta), np.cos(theta), np.zeros_like(theta)], -1)
    leaving, total = refract(up, normal, 1.0 / N_WATER)
    np.testing.assert_array_equal(total, np.sin(theta) > 1.0 / N_WATER)
    np.testing.assert_allclose(leaving[total], reflect(up[total], normal))


def test_beer_lambert():
    sigma = np.array([0.5, 0.1, 0.0])
    t = beer_lambert(sigma, np.array([0.0, 2.0]))
    np.testing.assert_allclose(t, [[1, 1, 1], [np.exp(-1), np.exp(-0.2), 1]])
