"""Render the hybrid reference and Mitsuba's plain ``volpath`` (intersectable sun) in batches.

The plain render uses the same geometry, textures and water, no light tracer, and a far sphere
of the sun's angular radius (radiance E_sun / (pi sin^2 alpha)) that paths can hit through the
dielectric; at high sample counts it is the ground truth, but a noisy one. Each renderer makes
independent batches of the same image, so that a test can compare their means with the
batch-to-batch spread as the noise:

- the hybrid: ``seeds`` ordinary ``render_reference`` runs (seeds ``seed`` .. ``seed + K - 1``),
  each kept under ``out_dir/hybrid/seed<k>``;
- the plain volpath: ``batches`` renders of ``plain_spp / batches`` samples per pixel each
  (rounded up to a whole multijitter grid), each with a seed of its own, so that the total
  sample count stays ``plain_spp`` or a little more.

``out_dir`` also receives the mean images ``hybrid.exr`` and ``plain.exr`` and their per-pixel
standard errors ``hybrid_sigma.exr`` and ``plain_sigma.exr``. Radiance is in the renders' linear
units. This module renders and returns arrays; the test of the batches is
``experiments.measure.validation_tests``. Example::

    renders = render_validation(load_scene("flat"), "out/val", size=(48, 48), plain_spp=4096)
    renders.hybrid.shape, renders.plain.shape     # (4, 48, 48, 3), (8, 48, 48, 3)
    renders.regions()["water"].sum()              # water pixels
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from reference.backend import activate
from reference.mitsuba_scene import build_scene, multijitter_count
from reference.parts import TexelGrid, albedo_texture, has_pattern, receiver_parts
from reference.quality import preset
from reference.render import render_reference
from scene.images import read_exr, write_exr
from scene.model import Scene

# the plain render's seeds start far from the hybrid's view seeds (2 seed + k) so that the two
# renderers never draw the same sample sequence
PLAIN_SEED_BASE = 10_007


@dataclass(frozen=True)
class ValidationRenders:
    """The batches of both renderers and what the hybrid says of the image."""

    hybrid: np.ndarray  # (seeds, h, w, 3), one final image per seed
    plain: np.ndarray  # (batches, h, w, 3), one image per batch
    water: np.ndarray  # (h, w) bool, the hybrid's water mask
    hybrid_spp: int  # view samples per pixel of each hybrid seed
    photons: int  # photons of each hybrid seed
    plain_spp: int  # samples per pixel of all plain batches together

    def regions(self) -> dict[str, np.ndarray]:
        """The pixels compared: all of them, the water's, the rest."""
        return {"all": np.ones(self.water.shape, bool), "water": self.water,
                "other": ~self.water}


def batch_samples(spp: int, batches: int) -> int:
    """Samples per pixel of each of ``batches`` plain renders that share ``spp``: ``spp /
    batches`` rounded up, then up to a whole multijitter grid."""
    return multijitter_count(-(-max(1, int(spp)) // max(1, int(batches))))


def render_plain_batches(scene: Scene, size, spp: int, batches: int, seed: int = 0,
                         quality: str = "preview") -> np.ndarray:
    """Mitsuba's volpath alone with a sphere sun, ``batches`` independent renders of
    ``batch_samples(spp, batches)`` samples each; returns (batches, h, w, 3)."""
    mi = activate()
    q = preset(quality)
    parts = receiver_parts(scene)
    albedos = {p.name: albedo_texture(scene, p, TexelGrid.for_part(
        p, q.albedo_texels_per_metre, q.max_texture_side)) for p in parts if has_pattern(scene, p)}
    per_batch = batch_samples(spp, batches)
    handles = build_scene(scene, parts, "plain", size=size, spp=per_batch,
                          max_depth=q.max_depth + q.max_bounces,
                          water_resolution=q.water_resolution,
                          albedo_textures=albedos)
    # seeds batches * seed + b are distinct for every (seed, b) with b < batches
    return np.stack([np.array(mi.render(handles.scene, spp=per_batch,
                                        seed=PLAIN_SEED_BASE + batches * seed + b),
                              np.float64)[..., :3] for b in range(batches)])


def _write_mean_and_sigma(out_dir: Path, name: str, batches: np.ndarray) -> None:
    sigma = batches.std(axis=0, ddof=1) / np.sqrt(batches.shape[0])
    write_exr(out_dir / f"{name}.exr", batches.mean(axis=0).astype(np.float32))
    write_exr(out_dir / f"{name}_sigma.exr", sigma.astype(np.float32))


def render_validation(scene: Scene, out_dir, *, size=(64, 64), plain_spp: int = 4096,
                      seeds: int = 4, batches: int = 8, quality: str = "preview",
                      seed: int = 0) -> ValidationRenders:
    """Render ``seeds`` hybrid references and ``batches`` plain volpath batches of ``scene``
    into ``out_dir``; both counts are 2 or more (a spread needs two values)."""
    if seeds < 2 or batches < 2:
        raise ValueError(f"the spread needs 2 seeds and 2 batches or more, not {seeds} and "
                         f"{batches}")
    out_dir = Path(out_dir)
    finals, meta = [], {}
    for k in range(seeds):
        seed_dir = out_dir / "hybrid" / f"seed{k}"
        meta = render_reference(scene, seed_dir, size=size, quality=quality, seed=seed + k)
        finals.append(read_exr(seed_dir / "final.exr").astype(np.float64)[..., :3])
    hybrid = np.stack(finals)
    water = read_exr(out_dir / "hybrid" / "seed0" / "water_mask.exr") > 0.5
    plain = render_plain_batches(scene, size, plain_spp, batches, seed, quality)
    _write_mean_and_sigma(out_dir, "hybrid", hybrid)
    _write_mean_and_sigma(out_dir, "plain", plain)
    return ValidationRenders(hybrid=hybrid, plain=plain, water=water,
                             hybrid_spp=int(meta["spp"]), photons=int(meta["photons"]),
                             plain_spp=batches * batch_samples(plain_spp, batches))
