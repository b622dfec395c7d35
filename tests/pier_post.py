"""The shipped pool with a square pier post through its wavy water: a user scene both renderers
must render finite.

The post is a box standing on (and sunk into) the pool's floor and rising out of the water.
Its west face is turned away from the sun, so it gets no direct sunlight, and under the water
only the few photons that a steep wave bends towards it: with the tests' photon counts it is
lit in one photon half of the reference and not in the other, which leaves the reference an
emitter whose texture is all zero in that half.

Import it from any test (the repository root is on the path)::

    from tests.pier_post import pier_post_scene
    scene = pier_post_scene()
"""

from __future__ import annotations

from scene.loading import load_scene, scene_from_dict, to_dict
from scene.model import Scene

PIER_POST = {"kind": "box", "center": [1.8, -0.4, -1.2], "size": [0.5, 2.6, 0.5],
             "material": "pole"}


def pier_post_scene() -> Scene:
    """The pool scene with ``PIER_POST`` before its other objects."""
    data = to_dict(load_scene("pool"))
    data["name"] = "pier_post"
    data["objects"] = [dict(PIER_POST), *data["objects"]]
    return scene_from_dict(data, "pier_post")
