"""Check the hybrid reference against Mitsuba's plain ``volpath`` with an intersectable sun.

The plain render uses the same geometry, textures and water, no light tracer, and a far sphere
of the sun's angular radius (radiance E_sun / (pi sin^2 alpha)) that paths can hit through the
dielectric; at high sample counts it is the ground truth, but a noisy one. Both renders come in
two independent halves, so each has a per-pixel standard error; the comparison reports, per
region (all pixels, water pixels, the rest), the RMS difference, the RMS combined noise and
their ratio (about 1 when the two agree within noise), and the difference of the mean radiance
in units of its standard error. Example::

    report = validate(load_scene("flat"), "out/val", size=(48, 48), plain_spp=4096)
    report["regions"]["water"]["ratio"]      # ~1
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from reference.backend import activate
from reference.mitsuba_scene import build_scene, half_samples
from reference.parts import TexelGrid, albedo_texture, has_pattern, receiver_parts
from reference.quality import preset
from reference.render import render_reference
from scene.files import write_json
from scene.images import read_exr, write_exr
from scene.model import Scene


def render_plain(scene: Scene, size, spp: int, seed: int, quality: str = "preview"):
    """Mitsuba's volpath alone with a sphere sun; returns (mean, per-pixel sigma), (h, w, 3)."""
    mi = activate()
    q = preset(quality)
    parts = receiver_parts(scene)
    albedos = {p.name: albedo_texture(scene, p, TexelGrid.for_part(
        p, q.albedo_texels_per_metre, q.max_texture_side)) for p in parts if has_pattern(scene, p)}
    per_half = half_samples(spp)
    handles = build_scene(scene, parts, "plain", size=size, spp=per_half,
                          max_depth=q.max_depth + q.max_bounces,
                          water_resolution=q.water_resolution,
                          albedo_textures=albedos)
    halves = [np.array(mi.render(handles.scene, spp=per_half, seed=10_007 + 2 * seed + k),
                       np.float64)[..., :3] for k in range(2)]
    return (halves[0] + halves[1]) / 2.0, np.abs(halves[0] - halves[1]) / 2.0


def compare(hybrid, hybrid_sigma, plain, plain_sigma, regions: dict[str, np.ndarray]) -> dict:
    out = {}
    for name, mask in regions.items():
        if not mask.any():
            continue
        d = (hybrid - plain)[mask]
        noise2 = (hybrid_sigma**2 + plain_sigma**2)[mask]
        rms_diff = float(np.sqrt(np.mean(d**2)))
        rms_noise = float(np.sqrt(np.mean(noise2)))
        se_mean = float(np.sqrt(noise2.sum()) / d.size)
        out[name] = {"pixels": int(mask.sum()), "mean_hybrid": float(hybrid[mask].mean()),
                     "mean_plain": float(plain[mask].mean()), "rms_difference": rms_diff,
                     "rms_noise": rms_noise, "ratio": rms_diff / max(rms_noise, 1e-12),
                     "rms_noise_plain": float(np.sqrt(np.mean(plain_sigma[mask] ** 2))),
                     "rms_noise_hybrid": float(np.sqrt(np.mean(hybrid_sigma[mask] ** 2))),
                     "mean_difference_in_sigma": float(d.mean()) / max(se_mean, 1e-12)}
    return out


def validate(scene: Scene, out_dir, *, size=(64, 64), plain_spp: int = 4096,
             quality: str = "preview", seed: int = 0) -> dict:
    out_dir = Path(out_dir)
    meta = render_reference(scene, out_dir / "hybrid", size=size, quality=quality, seed=seed)
    hybrid = read_exr(out_dir / "hybrid" / "final.exr").astype(np.float64)
    hybrid_sigma = read_exr(out_dir / "hybrid" / "final_sigma.exr").astype(np.float64)
    water = read_exr(out_dir / "hybrid" / "water_mask.exr") > 0.5
    plain, plain_sigma = render_plain(scene, size, plain_spp, seed, quality)
    write_exr(out_dir / "plain.exr", plain.astype(np.float32))
    write_exr(out_dir / "plain_sigma.exr", plain_sigma.astype(np.float32))
    regions = {"all": np.ones(water.shape, bool), "water": water, "other": ~water}
    report = {"scene": scene.name, "size": list(size), "plain_spp": 2 * half_samples(plain_spp),
              "hybrid_spp": meta["spp"], "photons": meta["photons"],
              "regions": compare(hybrid, hybrid_sigma, plain, plain_sigma, regions)}
    write_json(out_dir / "validation.json", report)
    return report
