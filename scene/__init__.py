"""One scene description both renderers read (pure numpy; imports no renderer)."""

from scene.errors import SceneError, UserError
from scene.loading import (
    dump_toml,
    load_scene,
    scene_from_dict,
    shipped_scenes,
    to_dict,
    with_overrides,
)
from scene.model import (
    Camera,
    Material,
    Pattern,
    Pool,
    Realtime,
    Scene,
    SceneObject,
    Sky,
    Sun,
    Water,
    Wave,
)

__all__ = [
    "Camera", "Material", "Pattern", "Pool", "Realtime", "Scene", "SceneError", "SceneObject",
    "Sky", "Sun", "UserError", "Water", "Wave", "dump_toml", "load_scene", "scene_from_dict",
    "shipped_scenes", "to_dict", "with_overrides",
]
