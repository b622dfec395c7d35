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
"""

UP = (0.0, 1.0, 0.0)
