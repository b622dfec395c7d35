"""The area_ratio caustics under a sine wave, before, at and past its focus: the floor keeps
the sun's transmitted energy, and the caustic's shape is that of exact geometric optics.

The focal depth in closed form. The surface is h(x) = A sin(kx) and the sun is overhead. For
small slopes the surface tilts by h'(x) and the refracted ray by h'(x) / n (Snell's law,
sin θ ≈ θ), so the ray leaves the vertical by (1 - 1/n) h'(x) towards the wave's crest, and at
depth d it lands at

    X(x) = x + d (1 - 1/n) h'(x),   dX/dx = 1 + d (1 - 1/n) h''(x) = 1 - d (1 - 1/n) A k² sin(kx).

A strip dx of sunlight lands on dX, so the floor's irradiance is (1 - F) / |dX/dx|, summed
over every x that lands there. It first becomes infinite under the crest (sin(kx) = 1) at the
focal depth

    f = 1 / (A k² (1 - 1/n)),

1.62 m for A = 1 cm, a wavelength of 0.4 m and n = 1.333. Past f, dX/dx changes sign around
the crest: the refracted grid folds, and each floor point between the two caustic lines gets
light from three places. Whatever the depth, X(x + λ) = X(x) + λ, so over a whole number of
periods the floor receives exactly what entered the water: its mean E / E_sun is 1 - F (F the
Fresnel reflectance at the sun's incidence, here normal, 0.0204), at every depth.

The camera looks straight down at a floor view exactly four periods wide, through straight
rays (the caustics buffer is that of the receiver the straight ray meets), so the mean over the
pixels is the mean over whole periods. The exact irradiance each pixel column should see comes
from tracing the exact surface (``scene.waves``, ``scene.optics``) and averaging over the
column's width.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from scene.loading import scene_from_dict
from scene.optics import fresnel_dielectric, refract
from scene.waves import surface_height, surface_normal
from tests.calm_water import calm_clear_data

pytestmark = pytest.mark.gl

AMPLITUDE, WAVELENGTH, IOR = 0.01, 0.4, 1.333
K = 2.0 * math.pi / WAVELENGTH
FOCAL_DEPTH = 1.0 / (AMPLITUDE * K**2 * (1.0 - 1.0 / IOR))
PERIODS = 4  # the floor's view is this many periods wide
SIZE = 128   # pixels per side
EYE_HEIGHT = 3.0  # m above the water
FACTORS = (0.5, 1.0, 1.25)  # depths, in focal depths


def sine_scene(depth: float):
    data = calm_clear_data(SIZE)
    data["sun"]["direction"] = [0.0, 1.0, 0.0]
    data["pool"]["floor"] = -depth
    half_view = PERIODS * WAVELENGTH / 2.0
    data["camera"].update(position=[0.0, EYE_HEIGHT, 0.0], target=[0.0, -depth, 0.0],
                          fov_deg=2.0 * math.degrees(math.atan(half_view
                                                               / (EYE_HEIGHT + depth))))
    data["water"]["waves"] = [{"kind": "directional", "amplitude": AMPLITUDE,
                               "wavelength": WAVELENGTH, "speed": 0.0, "peak_power": 1.0,
                               "phase_speed": 0.0, "phase_offset": 0.0,
                               "direction": [1.0, 0.0]}]
    return scene_from_dict(data, "sine_focus")


def transmitted_share() -> float:
    return 1.0 - float(fresnel_dielectric(1.0, IOR))


def exact_columns(scene, depth: float, columns: int, samples: int = 200_000) -> np.ndarray:
    """E / E_sun of exact geometric optics (a point sun) averaged over each pixel column of
    the view, [-PERIODS λ / 2, PERIODS λ / 2] split into ``columns``."""
    width = PERIODS * WAVELENGTH
    x = (np.arange(samples * PERIODS) + 0.5) / samples * WAVELENGTH - width / 2.0
    z = np.zeros_like(x)
    h = surface_height(scene.water, x, z)
    normal = surface_normal(scene.water, x, z)
    sun = np.broadcast_to(-np.asarray(scene.sun.direction, np.float64), normal.shape)
    t, _ = refract(sun, normal, IOR)
    transmitted = 1.0 - fresnel_dielectric(np.sum(-sun * normal, axis=-1), IOR)
    landed = x + t[:, 0] * (h - scene.pool.floor) / -t[:, 1]
    landed = np.mod(landed + width / 2.0, width) - width / 2.0  # the view repeats
    edges = np.linspace(-width / 2.0, width / 2.0, columns + 1)
    flux, _ = np.histogram(landed, edges, weights=transmitted * WAVELENGTH / samples)
    return flux / np.diff(edges)


@pytest.fixture(scope="module", params=FACTORS, ids=[f"{f}f" for f in FACTORS])
def focus_render(request, gl):
    from realtime.render import render_buffers
    from tests.realtime.straight_rays import receivers

    depth = request.param * FOCAL_DEPTH
    scene = sine_scene(depth)
    buffers, _ = render_buffers(scene, size=(SIZE, SIZE), variants={"caustics": "area_ratio"},
                                geometry="grid", warm_frames=1)
    hit, _, _, clear = receivers(scene, buffers["position"])
    return scene, depth, buffers, hit, clear


def test_the_focal_depth_is_where_the_refracted_grid_first_folds():
    # Exact refraction (no small-slope approximation): dX/dx under the crest crosses zero
    # within 2% of the closed form, and nowhere before.
    scene = sine_scene(FOCAL_DEPTH)
    x = np.linspace(-WAVELENGTH / 2.0, WAVELENGTH / 2.0, 20_001)
    normal = surface_normal(scene.water, x, np.zeros_like(x))
    t, _ = refract(np.broadcast_to([0.0, -1.0, 0.0], normal.shape), normal, IOR)
    h = surface_height(scene.water, x, np.zeros_like(x))
    for factor, folded in ((0.98, False), (1.02, True)):
        landed = x + t[:, 0] * (h + factor * FOCAL_DEPTH) / -t[:, 1]
        assert bool(np.any(np.diff(landed) < 0.0)) == folded, factor
    assert FOCAL_DEPTH == pytest.approx(1.62, abs=0.005)


def test_the_view_is_whole_periods_of_open_floor(focus_render):
    _, depth, buffers, hit, clear = focus_render
    assert clear.all() and (buffers["caustic_mask"] > 0.5).all()
    assert np.allclose(hit[..., 1], -depth)
    width = PERIODS * WAVELENGTH
    centres = -width / 2.0 + (np.arange(SIZE) + 0.5) * width / SIZE
    assert np.abs(hit[..., 0] - centres[None, :]).max() < 1e-4  # columns run along the wave


def test_the_floor_keeps_the_transmitted_share_of_the_sun(focus_render):
    _, _, buffers, _, _ = focus_render
    assert buffers["caustics"].mean() / transmitted_share() == pytest.approx(1.0, abs=0.02)


def test_the_caustic_has_the_shape_and_the_peak_of_geometric_optics(focus_render):
    scene, depth, buffers, _, _ = focus_render
    measured = buffers["caustics"].mean(axis=0)  # per pixel column, along the crests
    exact = exact_columns(scene, depth, SIZE)
    assert exact.mean() / transmitted_share() == pytest.approx(1.0, abs=1e-3)
    assert np.corrcoef(measured, exact)[0, 1] > 0.98
    assert measured.max() / exact.max() == pytest.approx(1.0, abs=0.1)
