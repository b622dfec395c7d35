"""The analytic wave gradients equal finite differences of the heights."""

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from scene.model import Water, Wave
from scene.waves import surface_height, surface_normal, wave_gradient, wave_height

finite = dict(allow_nan=False, allow_infinity=False)


@st.composite
def waves(draw, kind=None):
    kind = kind or draw(st.sampled_from(["directional", "circular"]))
    angle = draw(st.floats(0.0, 2.0 * np.pi, **finite))
    return Wave(
        kind=kind,
        amplitude=draw(st.floats(0.0, 0.5, **finite)),
        wavelength=draw(st.floats(0.2, 20.0, **finite)),
        speed=draw(st.floats(-5.0, 5.0, **finite)),
        peak_power=draw(st.floats(1.0, 8.0, **finite)),
        phase_speed=draw(st.floats(-2.0, 2.0, **finite)),
        phase_offset=draw(st.floats(-np.pi, np.pi, **finite)),
        direction=(np.cos(angle), np.sin(angle)),
        center=(draw(st.floats(-5, 5, **finite)), draw(st.floats(-5, 5, **finite))),
    )


def central_difference(wave_list, x, z, t, h=1e-6):
    gx = (wave_height(wave_list, x + h, z, t) - wave_height(wave_list, x - h, z, t)) / (2 * h)
    gz = (wave_height(wave_list, x, z + h, t) - wave_height(wave_list, x, z - h, t)) / (2 * h)
    return gx, gz


def assert_gradient_matches(wave_list, x, z, t, h=1e-6):
    gx, gz = wave_gradient(wave_list, x, z, t)
    fx, fz = central_difference(wave_list, x, z, t, h)
    scale = sum(w.amplitude * w.peak_power * 2 * np.pi / w.wavelength for w in wave_list) + 1e-12
    # Relative to the largest slope the waves can have; the float64 difference quotient with
    # h = 1e-6 has a truncation error of order (kappa h)^2 and a rounding error of order 1e-10.
    err = max(np.max(np.abs(gx - fx)), np.max(np.abs(gz - fz))) / scale
    assert err < 1e-6, err


@settings(max_examples=200, deadline=None)
@given(st.lists(waves(), min_size=1, max_size=4),
       st.floats(-10, 10, **finite), st.floats(-10, 10, **finite), st.floats(0, 20, **finite))
def test_gradient_equals_central_differences(wave_list, x, z, t):
    # At a circular wave's centre |p - c| has a cone's tip, where no derivative exists; points
    # near it have their own test with a step scaled to the distance.
    assume(all(np.hypot(x - w.center[0], z - w.center[1]) > 1e-3
               for w in wave_list if w.kind == "circular"))
    assert_gradient_matches(wave_list, np.array([x]), np.array([z]), t)


@settings(max_examples=200, deadline=None)
@given(waves("circular"), st.floats(1e-4, 1e-2, **finite), st.floats(0, 2 * np.pi, **finite),
       st.floats(0, 20, **finite))
def test_gradient_near_circular_centre(wave, radius, angle, t):
    x = np.array([wave.center[0] + radius * np.cos(angle)])
    z = np.array([wave.center[1] + radius * np.sin(angle)])
    # |p - c| curves with radius r: the step must be small against r.
    assert_gradient_matches([wave], x, z, t, h=radius * 1e-4)


def test_gradient_at_circular_centre_is_zero():
    wave = Wave(kind="circular", amplitude=0.1, wavelength=1.0, center=(1.0, 2.0))
    gx, gz = wave_gradient([wave], np.array([1.0]), np.array([2.0]), 0.3)
    assert gx[0] == 0.0 and gz[0] == 0.0


def test_height_range_and_peak_power():
    wave = Wave(kind="directional", amplitude=0.2, wavelength=3.0, peak_power=1.0)
    x = np.linspace(0, 3.0, 10001)
    h = wave_height([wave], x, 0.0, 0.0)
    # m(0) = (cos 0 + 3) / 4 = 1, so a k = 1 wave is a sine of amplitude A.
    np.testing.assert_allclose([h.min(), h.max()], [-0.2, 0.2], atol=1e-6)
    sharp = wave_height([Wave(kind="directional", amplitude=0.2, wavelength=3.0,
                              peak_power=4.0)], x, 0.0, 0.0)
    # Larger k: crests stay at +A, troughs flatten towards -A and the mean drops.
    assert sharp.max() == h.max().round(12) or abs(sharp.max() - 0.2) < 1e-6
    assert sharp.mean() < h.mean() - 0.05


def test_modulation_fades_between_half_and_full():
    wave = Wave(kind="directional", amplitude=1.0, wavelength=1.0, phase_speed=1.0)
    x = np.array([0.25])  # sin(theta) = 1 at t where omega t is a multiple of 2 pi
    full = wave_height([wave], x, 0.0, 0.0)
    assert np.isclose(full[0], 1.0)
    half = wave_height([Wave(kind="directional", amplitude=1.0, wavelength=1.0, speed=0.0,
                             phase_speed=1.0)], x, 0.0, np.pi)
    assert np.isclose(half[0], 0.5)


def test_surface_normal_is_unit_and_up():
    water = Water(level=0.5, waves=(Wave(kind="circular", amplitude=0.1, wavelength=0.7),))
    x, z = np.meshgrid(np.linspace(-2, 2, 21), np.linspace(-2, 2, 21))
    n = surface_normal(water, x, z)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0)
    assert (n[..., 1] > 0).all()
    assert np.all(np.abs(surface_height(water, x, z) - 0.5) <= 0.1 + 1e-12)
