"""Hand-made reference render directories for the blessed-file and check tests: a noisy RGB
``final``, an analytic scalar ``fresnel`` and a ``water_mask``, with the ``meta.json`` that
``waterbench render reference`` writes (its scene recorded), at 32x24 pixels."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from experiments.runs.reproduce import scene_record
from scene.files import write_json
from scene.images import write_exr
from scene.loading import load_scene

SIZE = (32, 24)
W, H = SIZE
SCENE = load_scene("flat")


def images(seed: int, scale: float = 1.0, fresnel_shift: float = 0.0) -> dict:
    """One render's buffers: ``final`` noisy by seed, the rest the same for every seed."""
    rng = np.random.default_rng(seed)
    ramp = np.linspace(0.2, 1.0, W)[None, :, None] * np.array([1.0, 0.9, 0.7])
    final = scale * ramp * (1.0 + 0.05 * rng.standard_normal((H, W, 3)))
    water = np.zeros((H, W))
    water[H // 3:] = 1.0
    fresnel = water * (np.linspace(0.02, 0.3, H)[:, None] + fresnel_shift)
    return {"final": final, "fresnel": fresnel, "water_mask": water}


def write_render(path, seed: int, *, size=SIZE, quality="preview", scene=SCENE,
                 **image_options) -> Path:
    path = Path(path)
    for name, image in images(seed, **image_options).items():
        if tuple(size) != SIZE:
            image = np.resize(image, (size[1], size[0], *image.shape[2:]))
        write_exr(path / f"{name}.exr", image)
    write_exr(path / "final_sigma.exr", np.full((size[1], size[0], 3), 0.01))
    meta = {"renderer": "reference", "scene": scene.name, "size": list(size),
            "quality": quality, "seed": seed, "total_ms": 1.0,
            **scene_record(scene, size, {"quality": quality, "seed": seed})}
    write_json(path / "meta.json", meta)
    return path


def write_seed_set(path, seeds, **options) -> Path:
    """A ``render reference --seeds K`` folder of hand-made renders."""
    path = Path(path)
    names = [f"seed-{s}" for s in seeds]
    for seed, name in zip(seeds, names):
        write_render(path / name, seed, **options)
    write_json(path / "seeds.json", {"seeds": list(seeds), "renders": names,
                                     "quality": "preview", "size": list(SIZE),
                                     "scene": SCENE.name})
    return path
