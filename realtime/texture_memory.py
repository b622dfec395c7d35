"""How much texture memory the real-time pipeline needs, and a refusal before it is spent.

The pipeline allocates, per frame size W x H, about 16 RGBA32F targets (16 bytes a texel:
reflection, refraction with its straight-ray buffers, water depth and position, the final
pass's outputs) and 3 depth buffers (4 bytes); two RGBA32F caustic maps and a depth buffer of
``realtime.caustic_map_size``²; one depth shadow map of ``realtime.shadow_map_size``²; and the
water grid's vertices and indices (``realtime.grid_resolution``²). On llvmpipe all of it lives
in main memory. The estimate errs high.

The budget is ``WATERBENCH_TEXTURE_MEMORY_MB`` when set, else half of the memory the kernel
reports available (``/proc/meminfo``), else 4 GiB. A render above it is refused before it
starts with one line naming the largest contributor's knob.

Example::

    >>> estimate(scene, (512, 512))["realtime.caustic_map_size"]
    9437184
    >>> check_fits(scene, (512, 512))   # raises TextureMemoryError when it would not fit
"""

from __future__ import annotations

from scene.errors import UserError
from scene.loading import scene_from_dict
from scene.memory_budget import MIB, memory_budget, within_budget

ENV = "WATERBENCH_TEXTURE_MEMORY_MB"
SCREEN_TARGETS = 16
SCREEN_DEPTHS = 3


class TextureMemoryError(UserError):
    """A render whose textures would not fit the memory budget."""


def estimate(scene, size) -> dict[str, int]:
    """Bytes per knob: ``size`` (the frame), the caustic and shadow maps, the water grid."""
    rt = scene.realtime
    w, h = size
    grid = rt.grid_resolution
    return {
        "--size": w * h * (16 * SCREEN_TARGETS + 4 * SCREEN_DEPTHS),
        "realtime.caustic_map_size": rt.caustic_map_size ** 2 * (2 * 16 + 4),
        "realtime.shadow_map_size": rt.shadow_map_size ** 2 * 4,
        "realtime.grid_resolution": (grid + 1) ** 2 * 8 + 6 * grid ** 2 * 4,
    }


def budget_bytes() -> int:
    return memory_budget(ENV, 0.5, 4096, TextureMemoryError)


def check_fits(scene, size, budget: int | None = None) -> int:
    """The estimate in bytes; ``TextureMemoryError`` naming the knob when above budget."""
    budget = budget_bytes() if budget is None else budget

    def refuse(total: int, knob: str, largest: int) -> TextureMemoryError:
        return TextureMemoryError(
            f"{knob}: the real-time textures would need about {total / MIB:.0f} MiB "
            f"({largest / MIB:.0f} MiB for {knob}), above the budget of {budget / MIB:.0f} MiB "
            f"(half the available memory, or {ENV}); lower {knob}")

    return within_budget(estimate(scene, size), budget, refuse)


def check_spec_fits(spec: dict) -> int:
    """``check_fits`` for a render spec of ``experiments.runs.cache`` (a study's render)."""
    scene = scene_from_dict(spec["scene"], spec.get("label", spec["key"]))
    return check_fits(scene, tuple(spec["size"]))
