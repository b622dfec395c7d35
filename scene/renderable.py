"""Scenes whose values pass their own ranges but cannot make a right picture: refused on load.

Both renderers assume an eye in the air above the water and light from a sun above the
horizon. ``check_renderable(scene, source)`` raises one ``SceneError`` naming the key when

- the wave amplitudes add up to the pool's depth or more (``water.waves``): |W_i| <= A_i, so
  the troughs would cut through the floor;
- the camera is at or below the pool's floor (``camera.position``): inside the ground;
- the camera is inside the pool's ground block (between its bottom and the deck, outside the
  cavity) or inside one of the objects (``camera.position``): every ray starts in a solid;
- the camera is over the water and not above the highest crest the waves can reach, level +
  sum A_i (``camera.position``): an eye under water is modelled by neither renderer. Both
  would still finish, with wrong pictures that disagree: the real-time pipeline mirrors its
  reflection about the water plane and murks with depth-buffer values of a surface seen from
  below; the reference follows rays from the eye as if in air and applies no absorption before
  the first crossing.

The sun below the horizon is refused where the scene is built (``scene.loading``).

Example::

    >>> check_renderable(load_scene("pool"), "pool.toml")   # returns None, or raises
"""

from __future__ import annotations

import math

from scene.errors import SceneError
from scene.geometry import pool_extent
from scene.model import Scene, SceneObject


def check_renderable(scene: Scene, source: str) -> None:
    pool, water = scene.pool, scene.water
    swing = sum(w.amplitude for w in water.waves)  # |W_i| <= A_i
    if water.waves and water.level - swing <= pool.floor:
        raise SceneError(source, "water.waves", f"the amplitudes add up to {swing:.6g} m, so "
                         f"the troughs reach the pool's floor ({pool.floor:.6g} m below a "
                         f"level of {water.level:.6g} m); use smaller amplitudes")
    x, y, z = scene.camera.position
    where = f"the camera ({x:.6g}, {y:.6g}, {z:.6g}) m"
    if y <= pool.floor:
        raise SceneError(source, "camera.position", f"{where} is at or below pool.floor "
                         f"({pool.floor:.6g} m), inside the ground; it would see nothing")
    over_water = abs(x) < pool.size[0] / 2.0 and abs(z) < pool.size[1] / 2.0
    crest = water.level + swing
    if over_water and y <= crest:
        raise SceneError(source, "camera.position", f"{where} is over the water and not above "
                         f"its highest crest (y = {crest:.6g} m: level plus the amplitudes); "
                         "neither renderer models an eye under water")
    ox, oz, bottom = pool_extent(pool)
    if not over_water and abs(x) <= ox and abs(z) <= oz and bottom <= y <= pool.rim:
        raise SceneError(source, "camera.position", f"{where} is inside the pool's ground "
                         f"block (below the deck at y = {pool.rim:.6g} m); raise it above the "
                         "deck or move it outside the block")
    for index, solid in enumerate(scene.objects):
        if _inside(solid, (x, y, z)):
            raise SceneError(source, "camera.position", f"{where} is inside objects[{index}] "
                             f"(a {solid.kind}); every ray would start in a solid")


def _inside(solid: SceneObject, point) -> bool:
    """Whether ``point`` is in the closed solid (its surface included)."""
    d = [p - c for p, c in zip(point, solid.center)]
    if solid.kind == "sphere":
        return math.hypot(*d) <= solid.radius
    if solid.kind == "cylinder":  # centre of its base, along +y
        return math.hypot(d[0], d[2]) <= solid.radius and 0.0 <= d[1] <= solid.height
    return all(abs(v) <= s / 2.0 for v, s in zip(d, solid.size))
