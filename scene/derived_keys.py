"""Override keys that are no field of the scene but set several fields consistently.

``scene.loading.with_overrides`` looks each dotted key up in ``DERIVED_KEYS`` first; each
setter changes the plain dict of a scene (``scene.loading.to_dict``) in place, and the result is
then checked like a scene file. The angles follow ``scene.conventions`` (degrees; elevation
above the horizontal plane, azimuth from +x towards +z):

- ``camera.distance`` (m): move the eye along its line of sight, ``value`` metres from the
  target (the view direction, and so every angle of the view, is kept);
- ``camera.elevation_deg``: put the eye at that elevation seen from the target, keeping its
  distance to the target and its azimuth (above -90 and below 90: a vertical view has no up);
- ``camera.azimuth_deg``: turn the eye about the vertical through the target, keeping its
  distance and elevation;
- ``sun.elevation_deg``: the sun at that elevation (above 0, at most 90), keeping its azimuth;
- ``sun.azimuth_deg``: the sun at that azimuth, keeping its elevation.

Example::

    >>> sun = with_overrides(load_scene("pool"), {"sun.elevation_deg": 30.0}).sun
    >>> round(sun.direction[1], 12)     # sin 30 degrees
    0.5
"""

from __future__ import annotations

import math
import reprlib

from scene.conventions import angles_of, direction_from_angles
from scene.errors import SceneError


def _number(value, source: str, key: str, what: str, accept) -> float:
    """``value`` as a float when it is a finite real number that ``accept`` takes."""
    try:
        number = None if isinstance(value, bool) else float(value)
    except (TypeError, ValueError, OverflowError):
        number = None
    if number is None or not isinstance(value, int | float) or not math.isfinite(number) \
            or not accept(number):
        raise SceneError(source, key, f"expected {what}, got {reprlib.repr(value)}")
    return number


def _vector(data: dict, section: str, field: str, source: str, key: str) -> list[float]:
    """The scene's ``section.field`` as three finite numbers."""
    table = data.get(section)
    vector = table.get(field) if isinstance(table, dict) else None
    if not isinstance(vector, list) or len(vector) != 3 or not all(
            isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
            for v in vector):
        raise SceneError(source, key, f"needs {section}.{field} as three numbers")
    return [float(v) for v in vector]


def _eye_and_target(data: dict, source: str, key: str) -> tuple[list[float], list[float]]:
    position = _vector(data, "camera", "position", source, key)
    target = _vector(data, "camera", "target", source, key)
    if position == target:
        raise SceneError(source, key, "the eye sits on its target: no line of sight to keep")
    return position, target


def _place_eye(data: dict, source: str, key: str, elevation=None, azimuth=None) -> None:
    """Move the camera's eye about its target to the angles given, keeping its distance and
    the angle not given."""
    position, target = _eye_and_target(data, source, key)
    old_elevation, old_azimuth = angles_of([p - t for p, t in zip(position, target)])
    unit = direction_from_angles(old_elevation if elevation is None else elevation,
                                 old_azimuth if azimuth is None else azimuth)
    length = math.dist(position, target)
    data["camera"]["position"] = [t + length * u for t, u in zip(target, unit)]


def _set_camera_distance(data: dict, value, source: str, key: str) -> None:
    distance = _number(value, source, key, "a positive distance in metres", lambda v: v > 0)
    position, target = _eye_and_target(data, source, key)
    scale = distance / math.dist(position, target)
    moved = [t + (p - t) * scale for p, t in zip(position, target)]
    if not all(math.isfinite(v) for v in moved):
        raise SceneError(source, key, f"{value!r} m puts the camera out of range")
    data["camera"]["position"] = moved


def _set_camera_elevation(data: dict, value, source: str, key: str) -> None:
    elevation = _number(value, source, key, "degrees above -90 and below 90",
                        lambda v: -90.0 < v < 90.0)
    _place_eye(data, source, key, elevation=elevation)


def _set_camera_azimuth(data: dict, value, source: str, key: str) -> None:
    _place_eye(data, source, key,
               azimuth=_number(value, source, key, "degrees", lambda v: True))


def _set_sun_angles(data: dict, source: str, key: str, elevation=None, azimuth=None) -> None:
    direction = _vector(data, "sun", "direction", source, key)
    if not any(direction):
        raise SceneError(source, key, "needs sun.direction, which is the zero vector")
    old_elevation, old_azimuth = angles_of(direction)
    data["sun"]["direction"] = list(direction_from_angles(
        old_elevation if elevation is None else elevation,
        old_azimuth if azimuth is None else azimuth))


def _set_sun_elevation(data: dict, value, source: str, key: str) -> None:
    elevation = _number(value, source, key, "degrees above 0 (the horizon) and at most 90",
                        lambda v: 0.0 < v <= 90.0)
    _set_sun_angles(data, source, key, elevation=elevation)


def _set_sun_azimuth(data: dict, value, source: str, key: str) -> None:
    _set_sun_angles(data, source, key,
                    azimuth=_number(value, source, key, "degrees", lambda v: True))


DERIVED_KEYS = {
    "camera.distance": _set_camera_distance,
    "camera.elevation_deg": _set_camera_elevation,
    "camera.azimuth_deg": _set_camera_azimuth,
    "sun.elevation_deg": _set_sun_elevation,
    "sun.azimuth_deg": _set_sun_azimuth,
}
