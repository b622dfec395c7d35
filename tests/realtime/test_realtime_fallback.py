"""Reflection and refraction `raymarch_fallback`: the screen-space march per pixel, and where
it must fail, the fallback; reflection `planar_reentry`: the planar texture, and the water where
the mirror ray meets it again.

Constructed cases whose answer is known in closed form:
- reflection: a pool whose walls rise 2.5 m, seen from low with the camera tilted up, so that
  the mirror rays of the near water meet the far wall high up, where its mirror image lies
  below the screen: the march cannot see those hits, and the result is the planar texture's
  (the seed's lookup), not the sky that `raymarch` gives; where the wall's mirror image is on
  screen, well inside it and on the wall's face, the march is kept;
- reflection: a mirror ray that points below the horizon (the pond's ripples) meets the water
  again and carries the water's radiance, darker than the sky;
- reflection `planar_reentry`: on still water, and wherever the mirror ray climbs more steeply
  than the waves' steepest slope (sum A_i k_i kappa_i m_i), it is the planar lookup; where it
  points below the horizon, the water met again, as `raymarch_fallback` has it;
- refraction: through calm water the exact Snell ray of the water next to the near rim meets
  the floor under the deck, which the camera cannot see: the lookup is the solid straight
  behind the pixel (on calm water the seed's lookup), never the deck or the rim; where the
  camera sees the floor point the ray meets, the march is kept.
"""

from __future__ import annotations

import numpy as np
import pytest

from scene import load_scene
from scene.loading import with_overrides
from scene.optics import refract

pytestmark = pytest.mark.gl

FALLBACK = {"reflection": "raymarch_fallback", "refraction": "raymarch_fallback"}
CALM = {f"water.waves.{i}.amplitude": 0.0 for i in range(3)}
# The pool's walls 2.5 m high, the camera 0.5 m above the water looking up towards them.
HIGH_WALLS = {"pool.rim": 2.5, "camera.position": [0.0, 0.5, 3.0],
              "camera.target": [0.0, 1.2, -4.0]}
SIZE = 96


def render(scene, size, variants):
    from realtime.render import render_buffers

    return render_buffers(scene, size=(size, size), variants=variants, geometry="grid",
                          warm_frames=1)[0]


def apart(a, b):
    return np.abs(a - b).max(axis=-1)


def view_rays(scene, position):
    eye = np.asarray(scene.camera.position, np.float64)
    view = position.astype(np.float64) - eye
    return view / np.linalg.norm(view, axis=-1, keepdims=True)


def mirror_rays(scene, buffers):
    """Per pixel, the surface point and the mirror ray of the view ray at its normal."""
    p, n = buffers["position"].astype(np.float64), buffers["normal"].astype(np.float64)
    view = view_rays(scene, p)
    return p, view - 2.0 * np.sum(view * n, -1, keepdims=True) * n


@pytest.mark.parametrize("name", ["flat", "ocean", "pond", "pool"])
def test_fallbacks_are_finite_and_deterministic_on_every_shipped_scene(gl, name):
    from realtime.presets import resolve_preset

    scene = load_scene(name)
    variants = resolve_preset("best", FALLBACK)
    first, second = render(scene, 48, variants), render(scene, 48, variants)
    for buffer in first:
        assert np.all(np.isfinite(first[buffer])), buffer
        assert first[buffer].tobytes() == second[buffer].tobytes(), buffer


@pytest.mark.parametrize("reflection", ["raymarch_fallback", "planar_reentry"])
def test_the_reflection_does_not_change_the_refracted_absorption(gl, reflection):
    # The water met again by a mirror ray is shaded with the absorption variant, which keeps
    # this pixel's own refracted ray: that must come back untouched.
    scene = load_scene("pond")
    chosen = {"refraction": "raymarch", "absorption": "beer_lambert_refracted"}
    alone = render(scene, 48, {**chosen, "reflection": "raymarch"})
    both = render(scene, 48, {**chosen, "reflection": reflection})
    np.testing.assert_array_equal(alone["absorption"], both["absorption"])
    np.testing.assert_array_equal(alone["refraction"], both["refraction"])


@pytest.mark.parametrize("reflection", ["raymarch_fallback", "planar_reentry"])
def test_on_still_water_the_reflection_is_the_planar_one(gl, reflection):
    scene = with_overrides(load_scene("pool"), CALM)
    seed = render(scene, SIZE, None)
    other = render(scene, SIZE, {**FALLBACK, "reflection": reflection})
    water = seed["water_mask"] > 0.5
    assert np.abs(other["reflection"][water] - seed["reflection"][water]).max() < 1e-3


@pytest.fixture(scope="module")
def high_walls(gl):
    """The high-walled pool with each reflection variant, and per water pixel where its mirror
    ray meets the far wall, and where the camera sees that point's mirror image."""
    from realtime.transforms import look_at, mirror_y, perspective

    scene = with_overrides(load_scene("pool"), HIGH_WALLS)
    out = {v: render(scene, SIZE, {"reflection": v})
           for v in ("seed", "raymarch", "raymarch_fallback")}
    b = out["raymarch_fallback"]
    p, r = mirror_rays(scene, b)
    half = np.array(scene.pool.size) / 2.0
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (-half[1] - p[..., 2]) / r[..., 2]
    hit = p + r * s[..., None]
    on_wall = ((r[..., 2] < 0.0) & (hit[..., 1] > 0.05) & (hit[..., 1] < scene.pool.rim)
               & (np.abs(hit[..., 0]) < half[0] - 0.2))
    # clear of the sphere (x = -1.2) and the pole (x = 1.5), which the rays run past
    clear = ((b["water_mask"] > 0.5) & (np.abs(p[..., 0] + 1.2) > 1.0)
             & (np.abs(p[..., 0] - 1.5) > 0.5) & on_wall)
    cam = scene.camera
    vp = perspective(cam.fov, 1.0, 0.1, 100.0) @ look_at(cam.position, cam.target, cam.up)
    vp = vp @ mirror_y(scene.water.level)

    def screen(x):
        c = np.concatenate([x, np.ones(x.shape[:-1] + (1,))], -1) @ vp.T
        with np.errstate(divide="ignore", invalid="ignore"):
            return c[..., :2] / c[..., 3:4], c[..., 3]

    ndc, w = screen(hit)
    own, _ = screen(p)
    off_screen = (w <= 0.0) | np.any(np.abs(ndc) > 1.0, -1)
    reach_px = np.linalg.norm((ndc - own) * SIZE / 2.0, axis=-1)
    on_screen = (np.all(np.abs(ndc) < 0.8, -1) & (hit[..., 1] > 0.3)
                 & (hit[..., 1] < scene.pool.rim - 0.5) & (reach_px > 4.0))
    return {"scene": scene, "out": out, "off": clear & off_screen, "on": clear & on_screen}


def test_a_mirror_ray_whose_hit_is_off_screen_takes_the_planar_reflection(high_walls):
    out, off = high_walls["out"], high_walls["off"]
    sky = np.asarray(high_walls["scene"].sky.radiance)
    fallback, planar = out["raymarch_fallback"]["reflection"], out["seed"]["reflection"]
    assert off.sum() > 50
    assert np.all(apart(fallback, planar)[off] < 1e-5)
    # the planar texture shows the wall there, where the march alone finds nothing (the sky)
    assert np.all(apart(planar, sky)[off] > 0.02)
    assert np.mean(apart(out["raymarch"]["reflection"], sky)[off] < 1e-5) > 0.9


def test_a_mirror_ray_whose_hit_is_on_screen_keeps_the_march(high_walls):
    out, on = high_walls["out"], high_walls["on"]
    fallback, planar = out["raymarch_fallback"]["reflection"], out["seed"]["reflection"]
    marched = out["raymarch"]["reflection"]
    differs = on & (apart(marched, planar) > 0.05)
    assert differs.sum() > 50
    assert np.mean((apart(fallback, marched) < apart(fallback, planar))[differs]) > 0.9


def steepest_slope(water) -> float:
    """The most the summed waves can slope, sum A_i k_i kappa_i m_i(t) (scene/waves.py: the
    gradient of 2 A (crest^k - 1/2) m is A k kappa crest^(k-1) cos(theta) m)."""
    return sum(abs(w.amplitude) * w.peak_power * 2.0 * np.pi / w.wavelength
               * (np.cos(w.phase_speed * water.time + w.phase_offset) + 3.0) / 4.0
               for w in water.waves)


@pytest.fixture(scope="module")
def pond_reflections(gl):
    """The pond with each reflection variant, and per pixel the mirror ray (the geometry is
    the same whatever the reflection)."""
    scene = load_scene("pond")
    out = {v: render(scene, SIZE, {"reflection": v})
           for v in ("seed", "raymarch", "planar_reentry", "raymarch_fallback")}
    _, r = mirror_rays(scene, out["planar_reentry"])
    return {"scene": scene, "out": out, "r": r, "water": out["seed"]["water_mask"] > 0.5}


def test_a_mirror_ray_below_the_horizon_meets_the_water(pond_reflections):
    out, r = pond_reflections["out"], pond_reflections["r"]
    down = pond_reflections["water"] & (r[..., 1] < -0.02)
    assert down.sum() > 20
    sky = np.asarray(pond_reflections["scene"].sky.radiance)
    assert np.all(apart(out["raymarch"]["reflection"], sky)[down] < 1e-5)
    darker = out["raymarch_fallback"]["reflection"].mean(-1) < 0.8 * sky.mean()
    assert darker[down].mean() > 0.95


def test_a_mirror_ray_steeper_than_every_wave_takes_the_planar_reflection(pond_reflections):
    out, r = pond_reflections["out"], pond_reflections["r"]
    slope = steepest_slope(pond_reflections["scene"].water)
    assert slope > 0.0
    steep = pond_reflections["water"] & (r[..., 1] > 1.01 * slope * np.linalg.norm(
        r[..., [0, 2]], axis=-1))
    assert steep.sum() > 1000
    assert np.all(apart(out["planar_reentry"]["reflection"], out["seed"]["reflection"])[steep]
                  < 1e-6)


def test_a_mirror_ray_below_the_horizon_takes_the_water_met_again(pond_reflections):
    out, r = pond_reflections["out"], pond_reflections["r"]
    down = pond_reflections["water"] & (r[..., 1] < -0.02)
    assert down.sum() > 20
    reentry = out["planar_reentry"]["reflection"]
    # the same water the fallback finds there (its march meets no nearer solid on the pond)
    assert np.mean(apart(reentry, out["raymarch_fallback"]["reflection"])[down] < 1e-5) > 0.95
    assert np.mean(apart(reentry, out["seed"]["reflection"])[down] > 0.02) > 0.9
    sky = np.asarray(pond_reflections["scene"].sky.radiance)
    assert np.mean(reentry.mean(-1)[down] < 0.8 * sky.mean()) > 0.95


@pytest.fixture(scope="module")
def calm_pool(gl):
    """The calm pool with each refraction variant, and per water pixel where the exact Snell
    ray meets the floor: hidden from the camera by the deck, or seen clear of everything."""
    scene = with_overrides(load_scene("pool"), CALM)
    out = {v: render(scene, SIZE, {"refraction": v})
           for v in ("seed", "raymarch", "raymarch_fallback")}
    b = out["raymarch_fallback"]
    water = b["water_mask"] > 0.5
    p = b["position"].astype(np.float64)
    eye = np.asarray(scene.camera.position, np.float64)
    t, _ = refract(view_rays(scene, p), np.array([0.0, 1.0, 0.0]), scene.water.ior)
    q = p + t * ((scene.water.level - scene.pool.floor) / -t[..., 1])[..., None]
    # where the camera's straight ray to q crosses the rim's height
    rim = eye + (q - eye) * ((eye[1] - scene.pool.rim) / (eye[1] - q[..., 1]))[..., None]
    half = np.array(scene.pool.size) / 2.0
    hidden = (water & np.all(np.abs(q[..., [0, 2]]) < half - 0.05, -1)
              & np.any(np.abs(rim[..., [0, 2]]) > half, -1))
    clear = (water & np.all(np.abs(q[..., [0, 2]]) < half - 0.3, -1)
             & np.all(np.abs(rim[..., [0, 2]]) < half - 0.3, -1))
    for centre, radius in (((-1.2, 0.5), 1.2), ((1.5, -1.0), 0.5)):  # the sphere, the pole
        for x in (p, q):
            clear &= np.linalg.norm(x[..., [0, 2]] - np.array(centre), axis=-1) > radius
    return {"out": out, "hidden": hidden, "clear": clear}


def test_a_refracted_ray_to_a_hidden_floor_looks_up_the_solid_behind_the_pixel(calm_pool):
    out, hidden = calm_pool["out"], calm_pool["hidden"]
    assert hidden.sum() > 300
    # on calm water the seed looks up exactly the texel of the solid behind the pixel
    behind = out["seed"]["refraction"]
    assert np.all(apart(out["raymarch_fallback"]["refraction"], behind)[hidden] < 1e-5)
    # the march alone clamps to whatever lies in front of the hidden floor, often elsewhere
    assert np.mean(apart(out["raymarch"]["refraction"], behind)[hidden] > 0.02) > 0.3


def test_a_refracted_ray_to_a_visible_floor_keeps_the_march(calm_pool):
    out, clear = calm_pool["out"], calm_pool["clear"]
    assert clear.sum() > 1000
    same = apart(out["raymarch_fallback"]["refraction"], out["raymarch"]["refraction"]) < 1e-6
    assert same[clear].mean() > 0.98
