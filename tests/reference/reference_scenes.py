"""Small scenes built in code for the reference tests."""

from __future__ import annotations

from scene.loading import load_scene, scene_from_dict, to_dict


def small_pool(waves: bool = True, absorption=(0.0, 0.0, 0.0), sun_radius_deg: float = 0.267):
    """A 2 m pool, 0.6 m deep, seen from close by; one gentle wave when ``waves``."""
    data = to_dict(load_scene("flat"))
    data["name"] = "small_pool"
    data["pool"].update(size=[2.0, 2.0], floor=-0.6, rim=0.1, deck_width=0.6)
    data["camera"].update(position=[0.0, 1.6, 2.2], target=[0.0, -0.4, 0.0], fov_deg=50.0,
                          resolution=[32, 32])
    data["sun"]["angular_radius_deg"] = sun_radius_deg
    data["water"]["absorption"] = list(absorption)
    data["water"]["waves"] = [{"kind": "directional", "amplitude": 0.02, "wavelength": 0.7,
                               "speed": 0.5, "direction": [1.0, 0.4]}] if waves else []
    return scene_from_dict(data, "small_pool")
