"""Calm clear water with the sun 30 degrees above the horizon: the scene with closed forms.

An 8 m pool 1 m deep, still water (no waves), no absorption, the sun at 60 degrees incidence
from +x and the camera 3 m above the middle of the floor looking straight down, so that every
pixel sees open floor far from the walls and their shadows. Through a flat surface the floor
receives E / E_sun = cos(theta_i) (1 - F(theta_i)) = 0.4702; the real-time shading lights it
with cos(theta_i) times a caustic factor of 1, E / E_sun = 0.500.

Import it from any test (the repository root is on the path)::

    from tests.calm_water import calm_clear_scene, REALTIME_E_OVER_E_SUN
    scene = calm_clear_scene(size=32)
"""

from __future__ import annotations

import math

from scene.loading import load_scene, scene_from_dict, to_dict
from scene.optics import fresnel_dielectric

INCIDENCE = math.radians(60.0)
IOR = 1.333
REALTIME_E_OVER_E_SUN = math.cos(INCIDENCE)
REFERENCE_E_OVER_E_SUN = math.cos(INCIDENCE) * (
    1.0 - float(fresnel_dielectric(math.cos(INCIDENCE), IOR)))


def calm_clear_data(size: int = 32) -> dict:
    """The scene as a TOML-ready dict (write it with ``tomli_w.dumps`` for a study file)."""
    data = to_dict(load_scene("flat"))
    data.pop("description", None)
    data["name"] = "calm_clear"
    data["sun"]["direction"] = [math.sin(INCIDENCE), math.cos(INCIDENCE), 0.0]
    data["camera"].update(position=[0.0, 3.0, 0.0], target=[0.0, -1.0, 0.0],
                          up=[0.0, 0.0, -1.0], fov_deg=30.0, resolution=[size, size])
    data["pool"].update(size=[8.0, 8.0], floor=-1.0, rim=0.1, deck_width=1.0)
    data["water"].update(ior=IOR, absorption=[0.0, 0.0, 0.0], waves=[])
    return data


def calm_clear_scene(size: int = 32):
    """The validated ``Scene``."""
    return scene_from_dict(calm_clear_data(size), "calm_clear")


def render_variants(effect: str, names, size: int = 32):
    """The calm scene and its buffers per variant of ``effect``: (scene, {name: buffers})
    (needs a GL context: use it from a fixture that takes ``gl``)."""
    from realtime.render import render_buffers

    scene = calm_clear_scene(size)
    return scene, {name: render_buffers(scene, size=(size, size), variants={effect: name})[0]
                   for name in names}
