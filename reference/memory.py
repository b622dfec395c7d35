"""How much memory a reference render needs, and a refusal before it is spent.

The reference's peak memory (resident set of the rendering process) is modelled as

    fixed      600 MiB: the interpreter, Mitsuba, Dr.Jit's LLVM back end and its kernels, and
               one light-tracing wavefront of 2^22 photons (``light_tracer``'s batch);
    water      600 B per quad of the heightfield mesh (``water_resolution``² quads, two
               triangles each: positions, normals and texture coordinates in float64 while
               built, the float32 Mitsuba meshes and their BVHs in the scenes alive at once);
    textures   100 B per caustic texel (two photon halves, RGB, float64, and their device
               copies) and 120 B per albedo/emission texel (albedo, two emission halves, two
               direct-light halves), counted part by part as ``reference.parts.TexelGrid``
               sizes them (texels per metre, capped at ``max_texture_side`` per side);
    view       128 B per camera sample of one half (W x H x spp / 2 lanes of the wavefront
               ``mi.render`` runs at once: sampler state, ray, throughput, film weights);
    pixels     1.5 KiB per pixel: the decomposed terms and every output in float64, their
               halves and sigma maps.

The constants are chosen so that the model errs high of the peak resident set, never low. The
budget is ``WATERBENCH_REFERENCE_MEMORY_MB`` when set, else 90 % of the memory the kernel
reports available (``/proc/meminfo``), else 8 GiB.

Example::

    >>> parts = estimate(load_scene("pool"), (512, 512), preset("standard"))
    >>> check_fits(load_scene("pool"), (512, 512), "standard")   # raises ReferenceMemoryError
"""

from __future__ import annotations

from reference.errors import ReferenceUserError
from reference.mitsuba_scene import half_samples
from reference.parts import TexelGrid, receiver_parts
from reference.quality import Quality, preset
from scene.loading import scene_from_dict
from scene.memory_budget import MIB, memory_budget, within_budget

ENV = "WATERBENCH_REFERENCE_MEMORY_MB"
FIXED_BYTES = 600 * MIB
BYTES_PER_WATER_QUAD = 600
BYTES_PER_CAUSTIC_TEXEL = 100
BYTES_PER_ALBEDO_TEXEL = 120
BYTES_PER_VIEW_SAMPLE = 128
BYTES_PER_PIXEL = 1536
# what to lower for each part of the estimate
KNOBS = {"fixed": "--quality", "water": "--quality (water_resolution)",
         "textures": "--quality (texels per metre)", "view": "--size or --quality (spp)",
         "pixels": "--size"}


class ReferenceMemoryError(ReferenceUserError):
    """A reference render that would not fit the memory budget."""


def estimate(scene, size, quality: Quality) -> dict[str, int]:
    """Bytes per part of the model: fixed, water, textures, view, pixels."""
    w, h = size
    texels = 0
    for part in receiver_parts(scene):
        caustic = TexelGrid.for_part(part, quality.caustic_texels_per_metre,
                                     quality.max_texture_side)
        albedo = TexelGrid.for_part(part, quality.albedo_texels_per_metre,
                                    quality.max_texture_side)
        texels += caustic.width * caustic.height * BYTES_PER_CAUSTIC_TEXEL
        texels += albedo.width * albedo.height * BYTES_PER_ALBEDO_TEXEL
    return {
        "fixed": FIXED_BYTES,
        "water": quality.water_resolution ** 2 * BYTES_PER_WATER_QUAD,
        "textures": texels,
        "view": w * h * half_samples(quality.spp) * BYTES_PER_VIEW_SAMPLE,
        "pixels": w * h * BYTES_PER_PIXEL,
    }


def budget_bytes() -> int:
    return memory_budget(ENV, 0.9, 8192, ReferenceMemoryError)


def check_fits(scene, size, quality, budget: int | None = None) -> int:
    """The estimate in bytes; ``ReferenceMemoryError`` naming what to lower when above
    budget. ``quality`` is a preset's name or a ``Quality``."""
    q = quality if isinstance(quality, Quality) else preset(quality)
    size = tuple(int(s) for s in size)
    budget = budget_bytes() if budget is None else budget

    def refuse(total: int, part: str, largest: int) -> ReferenceMemoryError:
        return ReferenceMemoryError(
            f"{KNOBS[part]}: the reference at {size[0]}x{size[1]}, {q.name} quality would "
            f"need about {total / MIB:.0f} MiB ({largest / MIB:.0f} MiB for the {part}), above "
            f"the budget of {budget / MIB:.0f} MiB (90 % of the available memory, or {ENV}); "
            f"lower {KNOBS[part]}")

    return within_budget(estimate(scene, size, q), budget, refuse)


def check_spec_fits(spec: dict) -> int:
    """``check_fits`` for a reference render spec of ``experiments.runs.cache`` (a study's)."""
    scene = scene_from_dict(spec["scene"], spec.get("label", spec["key"]))
    return check_fits(scene, tuple(spec["size"]), spec["options"]["quality"])
