"""Speed of the reference: light-tracer photon paths per second and per-stage render times.

The light tracer is run once to compile its kernel and then timed; the render is a normal
``render_reference`` call whose ``meta.json`` timings are returned. Example::

    rate = photon_throughput(load_scene("pool"), photons=2**24)     # paths / s
"""

from __future__ import annotations

from reference.backend import activate
from reference.mitsuba_scene import build_scene
from reference.parts import TexelGrid, receiver_parts
from reference.quality import preset
from scene.model import Scene


def photon_throughput(scene: Scene, *, photons: int = 1 << 24, quality: str = "standard",
                      seed: int = 0) -> dict:
    activate()
    from reference.light_tracer import trace_caustics  # heavy: Dr.Jit
    q = preset(quality)
    parts = receiver_parts(scene)
    grids = {p.name: TexelGrid.for_part(p, q.caustic_texels_per_metre, q.max_texture_side)
             for p in parts}
    tracer = build_scene(scene, parts, "tracer", size=(8, 8), spp=1, max_depth=q.max_depth,
                         water_resolution=q.water_resolution, albedo_textures={})
    # warm-up: compile the kernels and fill the allocator with batches of the timed size
    warm = trace_caustics(scene, tracer, parts, grids, photons=1 << 23, seed=seed + 1)
    run = trace_caustics(scene, tracer, parts, grids, photons=photons, seed=seed)
    return {"photons": run.photons, "seconds": run.seconds,
            "paths_per_second": run.paths_per_second, "warm_up_seconds": warm.seconds,
            "water_triangles": 2 * q.water_resolution**2}
