"""Units and conventions, written once for the whole project.

- Lengths in metres, times in seconds, angles in radians inside the code (scene files give
  the field of view and the sun's angular radius in degrees, named ``*_deg``).
- Right-handed, **y up**. The water plane is horizontal: ``y = water.level``. Horizontal
  positions are ``(x, z)``; wave directions and centres are given in that plane.
- ``sun.direction`` points *from the scene towards the sun* (so a high sun has a large +y).
- Colours are linear RGB with Rec. 709 primaries. Irradiance (sun, perpendicular to its
  direction) and radiance (sky) share one arbitrary radiometric unit; a diffuse surface of
  albedo ``a`` lit by sun and a constant sky has outgoing radiance
  ``a / pi * E_sun * cos(theta) + a * L_sky``.
- Images are row-major arrays of shape ``(height, width, channels)``, row 0 at the top.
- Normals are unit length and point out of solids; the water normal points up (+y side, into
  the air).
- Angles of a direction (``direction_from_angles``, ``angles_of``), in degrees: the
  *elevation* is its angle above the horizontal plane (90 straight up, negative below); the
  *azimuth* is the angle of its horizontal part measured from +x towards +z (90 points along
  +z), so the unit vector at elevation ``e`` and azimuth ``a`` is
  ``(cos e cos a, sin e, cos e sin a)``. A vertical direction has azimuth 0. The sun's angles
  (``sun.elevation_deg``, ``sun.azimuth_deg``) are those of ``sun.direction``, towards the sun;
  the camera's (``camera.elevation_deg``, ``camera.azimuth_deg``) are those of the line from
  its target to its eye, so a positive elevation looks down on the target.
"""

from __future__ import annotations

import math

UP = (0.0, 1.0, 0.0)


def direction_from_angles(elevation_deg: float, azimuth_deg: float) -> tuple[float, float, float]:
    """The unit vector at ``elevation_deg`` above the horizontal plane and ``azimuth_deg``
    from +x towards +z."""
    elevation, azimuth = math.radians(elevation_deg), math.radians(azimuth_deg)
    return (math.cos(elevation) * math.cos(azimuth), math.sin(elevation),
            math.cos(elevation) * math.sin(azimuth))


def angles_of(vector) -> tuple[float, float]:
    """(elevation, azimuth) in degrees of a non-zero vector, the azimuth in (-180, 180]."""
    x, y, z = (float(v) for v in vector)
    return (math.degrees(math.atan2(y, math.hypot(x, z))), math.degrees(math.atan2(z, x)))
