"""``render_reference``: the full physically based reference of one scene, written to a folder.

Stages (each timed in ``meta.json``): receiver parts and textures; the light tracer (sun paths
through or off the water onto every receiver, two independent halves); the direct sunlight on
every receiver texel (shadow rays against the scene with its water, ``reference.direct_light``,
two independent halves too);
the hybrid Mitsuba scene (all first-diffuse-hit sunlight as emission albedo / pi * E, the sky,
the dielectric water with its absorbing medium; the sun itself is not an emitter there, so no
sun path is counted twice) rendered by ``reference.water_path`` (Mitsuba's path tracing with
both branches at the first water crossing and analytic transmittance; the sun's glint, camera
-> water mirror -> sun disk, is its mirror branch) in two halves of ``spp / 2`` stratified
samples (rounded up to a count the stratified sampler takes whole), each half with its own
photon and shadow-ray half; the decomposed terms at pixel centres (``reference.terms``).

Every output ``X.exr`` gets ``X.noise.json`` (RMS standard error of the mean over the output's
mask, estimated from the half difference; 0 for deterministic outputs) and, when stochastic,
``X_sigma.exr`` (per-pixel standard error). A NaN or infinity in any output raises
``NonFiniteOutputError``. Example::

    meta = render_reference(load_scene("pool"), "out/ref", size=(128, 128), quality="preview")
"""

from __future__ import annotations

import gc
import math
import time
from pathlib import Path

import numpy as np

from reference import adaptive
from reference.arrays import tensor
from reference.backend import activate
from reference.emission import emission_textures
from reference.errors import NonFiniteOutputError
from reference.memory import check_fits as check_memory_fits
from reference.mitsuba_scene import build_scene, half_samples, sensor_dict
from reference.parts import TexelGrid, albedo_texture, has_pattern, receiver_parts
from reference.quality import Quality, preset
from scene.files import write_json
from scene.geometry import water_mesh
from scene.images import write_exr, write_png
from scene.model import Scene

MASKS = {"final": None, "reflection": "water_mask", "refraction": "water_mask",
         "refraction_exiting": "water_mask", "fresnel": "water_mask",
         "absorption": "water_mask", "caustics": "caustic_mask", "shadows": "solid_mask",
         "position": None, "normal": None, "depth": None, "water_mask": None,
         "caustic_mask": None, "solid_mask": None, "shape_id": None}


def check_finite(name: str, image: np.ndarray) -> None:
    bad = ~np.isfinite(np.asarray(image))
    if bad.any():
        raise NonFiniteOutputError(f"reference output {name} has {int(bad.sum())} NaN or "
                                   f"infinite values")


def render_reference(scene: Scene, out_dir, *, size=None, quality="standard", seed: int = 0,
                     backend: str | None = None) -> dict:
    """Render the reference of ``scene`` into ``out_dir`` on the Mitsuba ``backend`` (default:
    ``reference.backend``'s choice); returns the meta dict."""
    q = quality if isinstance(quality, Quality) else preset(quality)
    size = tuple(int(s) for s in (size or scene.camera.resolution))
    check_memory_fits(scene, size, q)  # refuse what would not fit before any work
    mi = activate(backend)
    # heavy: these load Dr.Jit and define Mitsuba plugins, once the backend is set
    from reference import light_tracer, terms  # heavy
    from reference.direct_light import direct_irradiance_halves  # heavy
    from reference.water_path import WaterPathIntegrator  # heavy

    out_dir = Path(out_dir)
    timings: dict[str, float] = {}
    clock = time.perf_counter()
    t0 = clock

    def lap(stage: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        timings[stage] = round((now - clock) * 1000.0, 1)
        clock = now

    parts = receiver_parts(scene)
    cgrids = {p.name: TexelGrid.for_part(p, q.caustic_texels_per_metre, q.max_texture_side)
             for p in parts}
    egrids = {p.name: TexelGrid.for_part(p, q.albedo_texels_per_metre, q.max_texture_side)
             for p in parts}
    albedos = {p.name: albedo_texture(scene, p, egrids[p.name]) for p in parts
               if has_pattern(scene, p)}
    common = dict(size=size, spp=half_samples(q.spp), max_depth=q.max_depth,
                  water_resolution=q.water_resolution, albedo_textures=albedos,
                  water_geometry=water_mesh(scene.water, scene.pool, q.water_resolution))
    tracer = build_scene(scene, parts, "tracer", **common)
    lap("scene_build")
    caustics = light_tracer.trace_caustics(scene, tracer, parts, cgrids, photons=q.photons,
                                           seed=seed, max_bounces=q.max_bounces)
    lap("light_tracing")
    # two independent halves of the shadow rays, one per photon half, so that the half
    # difference of every output holds the direct light's noise too
    pairs = {p.name: direct_irradiance_halves(scene, tracer, p, egrids[p.name],
                                              rays=max(1, q.shadow_rays // 2), seed=seed)
             for p in parts}
    direct = [{name: pair[k] for name, pair in pairs.items()} for k in range(2)]
    del tracer
    # Dr.Jit compiles a call for every live instance of a Mitsuba class into the kernels: free
    # the tracer's objects now, so the view's kernels hold only the hybrid scene's (the solids
    # scene is built after the view for the same reason)
    gc.collect()
    lap("direct_light")
    emit = [emission_textures(scene, parts, cgrids, egrids, albedos, half, direct[k])
            for k, half in enumerate(caustics.halves)]
    for name in set(emit[0]) | set(emit[1]):  # a part lit in one half only gets both
        shape = (emit[0].get(name) if name in emit[0] else emit[1][name]).shape
        for half in emit:
            half.setdefault(name, np.zeros(shape))
    hybrid = build_scene(scene, parts, "hybrid", emission_textures=emit[0], **common)
    del common["water_geometry"]  # built once for both flavours; Mitsuba holds its own copy
    params = mi.traverse(hybrid.scene)
    # each half's emission as Dr.Jit tensors once, for the many passes that swap them in
    textures = [{name: tensor(texture) for name, texture in half.items()} for half in emit]
    del emit

    def use_half(k: int) -> None:
        for name, texture in textures[k].items():
            params[f"{name}.emitter.radiance.data"] = texture
        params.update()

    view = WaterPathIntegrator(hybrid.water, scene.water, max_depth=q.max_depth, sun=scene.sun)
    lap("hybrid_build")
    halves = view_halves(mi, hybrid, view, use_half, spp=q.spp, seed=seed)
    lap("view_render")
    region = None
    if q.adaptive_spp >= 2:
        region = refine_noisiest(mi, scene, size, hybrid, view, use_half, halves, spp=q.spp,
                                 extra_spp=q.adaptive_spp, seed=seed)
        lap("view_refine")
    solids = build_scene(scene, parts, "solids", **common)
    images = terms.pixel_terms(scene, hybrid, solids, parts, cgrids, caustics, size,
                               spp=q.term_spp,
                               shadow_rays=q.shadow_rays, max_depth=q.max_depth, seed=seed,
                               use_half=use_half)
    lap("decomposed_terms")
    images["final"] = (halves[0] + halves[1]) / 2.0
    images["final.noise"] = np.abs(halves[0] - halves[1]) / 2.0
    bad_samples = int(images.pop("non_finite_samples")[0])
    noise = write_outputs(out_dir, images)
    lap("write")
    total_ms = round((time.perf_counter() - t0) * 1000.0, 1)
    meta = {
        "renderer": "reference", "scene": scene.name, "size": list(size),
        "backend": mi.variant(), "quality": q.name, "seed": seed,
        "spp": 2 * half_samples(q.spp),
        "term_spp": q.term_spp,
        "refined": ({"region": list(region), "spp": 2 * half_samples(q.adaptive_spp)}
                    if region is not None else None),
        "photons": caustics.photons, "photon_paths_per_second": round(caustics.paths_per_second),
        "photon_tallies": caustics.tallies, "settings": q.as_dict(),
        "timings": timings, "total_ms": total_ms, "noise": noise,
        "non_finite_samples_dropped": bad_samples,
        "caustic_noise_rms": caustic_noise_rms(caustics),
        "versions": versions(),
    }
    write_json(out_dir / "meta.json", meta)
    return meta


def view_halves(mi, hybrid, view, use_half, *, spp: int, seed: int, salt: int = 0,
                sensor=None) -> list[np.ndarray]:
    """The view (glint included) in two independent halves of ``half_samples(spp)`` samples,
    each with its own photon and shadow-ray half; (h, w, 3) each. A pass that must not draw
    these samples again passes a ``salt`` of its own (its seeds are (2 seed + k) ^ salt); a
    ``sensor`` of the same camera renders only its film's crop."""
    halves = []
    for k in range(2):
        use_half(k)
        extra = {} if sensor is None else {"sensor": sensor}
        image = mi.render(hybrid.scene, integrator=view, spp=half_samples(spp),
                          seed=(2 * seed + k) ^ salt, **extra)
        halves.append(np.array(image, np.float64)[..., :3])
    return halves


def refine_noisiest(mi, scene, size, hybrid, view, use_half, halves, *, spp: int,
                    extra_spp: int, seed: int):
    """Add ``extra_spp`` samples per pixel (half to each half, each with its own photon half)
    where the view is noisiest (``reference.adaptive``), in place. The rectangle is chosen
    from a pilot: two renders of ``PILOT_SPP`` samples of their own, one per photon half, so
    it is independent of every sample it re-weights. Returns the rectangle, or None."""
    pilot = view_halves(mi, hybrid, view, use_half, spp=2 * adaptive.PILOT_SPP, seed=seed,
                        salt=0x3C6EF372)
    region = adaptive.noisiest_region(*pilot)
    if region is None:
        return None
    per_half = half_samples(extra_spp)
    sensor = mi.load_dict(sensor_dict(scene, size, per_half, crop=region))
    second = view_halves(mi, hybrid, view, use_half, spp=2 * per_half, seed=seed,
                         salt=0x5BD1E995, sensor=sensor)
    for k in range(2):
        halves[k] = adaptive.merge(halves[k], half_samples(spp), second[k], per_half, region)
    return region


def write_outputs(out_dir: Path, images: dict[str, np.ndarray]) -> dict[str, float]:
    """Write every image, its sigma map and noise JSON; returns name -> RMS noise."""
    for name, image in images.items():
        check_finite(name, image)
    noise = {}
    for name, image in images.items():
        if name.endswith(".noise"):
            continue
        write_exr(out_dir / f"{name}.exr", image.astype(np.float32))
        sigma = images.get(f"{name}.noise")
        mask_name = MASKS.get(name)
        mask = images[mask_name] > 0.5 if mask_name else np.ones(image.shape[:2], bool)
        if sigma is not None:
            write_exr(out_dir / f"{name}_sigma.exr", sigma.astype(np.float32))
            rms = float(np.sqrt(np.mean(sigma[mask] ** 2))) if mask.any() else 0.0
            scale = float(np.mean(np.abs(image[mask]))) if mask.any() else 0.0
            info = {"method": "half difference |A - B| / 2 of two independent halves",
                    "rms": rms, "relative_rms": rms / scale if scale > 0 else 0.0,
                    "mask": mask_name or "all", "sigma_map": f"{name}_sigma.exr"}
        else:
            rms = 0.0
            info = {"method": "deterministic (pixel-centre ray)", "rms": 0.0,
                    "mask": mask_name or "all"}
        noise[name] = rms
        write_json(out_dir / f"{name}.noise.json", info)
    write_png(out_dir / "final.png", images["final"])
    return noise


def caustic_noise_rms(caustics) -> float:
    """RMS relative standard error of the traced irradiance over lit texels."""
    num, den = 0.0, 0.0
    for name, e in caustics.relative.items():
        lit = e.mean(-1) > 1e-6
        num += float((caustics.noise(name)[lit] ** 2).sum())
        den += float((e[lit] ** 2).sum())
    return math.sqrt(num / den) if den > 0 else 0.0


def versions() -> dict[str, str]:
    import drjit
    import mitsuba

    return {"mitsuba": mitsuba.__version__, "drjit": drjit.__version__,
            "numpy": np.__version__}
