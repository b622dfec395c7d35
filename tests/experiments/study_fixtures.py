"""Helpers of the harness tests: render directories written from known arrays.

``synthetic_buffers`` builds every buffer of the render-directory contract for a small image
(a smooth base pattern, optionally plus a known offset and seeded noise), so that metrics,
effects, the runner's caching, results and figures are tested on inputs whose scores are known.
"""

from __future__ import annotations

import numpy as np

from experiments.runs.cache import render_dir
from scene.files import write_json
from scene.images import write_exr, write_png

H, W = 40, 48

VARIANTS = {"geometry": ["seed", "normal_map"], "fresnel": ["seed", "exact", "schlick"],
            "reflection": ["seed"], "refraction": ["seed"], "absorption": ["seed"],
            "caustics": ["seed"], "shadows": ["seed"], "trapping": ["seed"],
            "composite": ["seed"]}
STUDY = {"name": "synthetic", "scenes": ["pool"], "size": [W, H], "quality": "preview",
         "variants": {"geometry": ["seed", "normal_map"]},
         "sweeps": [{"parameter": "realtime.caustic_map_size", "values": [64],
                     "effects": ["caustics"]}]}


def synthetic_buffers(offset: float = 0.0, noise: float = 0.0, seed: int = 0,
                      shape=(H, W)) -> dict[str, np.ndarray]:
    h, w = shape
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:h, 0:w] / np.array([h, w])[:, None, None]
    base = 0.5 + 0.3 * np.sin(6 * x) * np.cos(5 * y)
    rgb = np.stack([base, 0.8 * base, 0.6 * base + 0.1], -1)

    def vary(a):
        return a + offset + noise * rng.standard_normal(a.shape)

    water = (y > 0.4).astype(np.float32)
    solid = np.ones((h, w), np.float32)
    solid[:3] = 0.0
    normal = np.stack([0.05 * np.sin(9 * x), np.ones_like(x), 0.05 * np.cos(7 * y)], -1)
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    shadows = (x + 0.2 * y < 0.6).astype(np.float32)
    return {
        "final": np.clip(vary(rgb), 0, None), "reflection": np.clip(vary(0.7 * rgb), 0, None),
        "refraction": np.clip(vary(rgb[..., ::-1]), 0, None),
        "fresnel": np.clip(vary(0.1 + 0.2 * y), 0, 1),
        "absorption": np.repeat(np.clip(vary(0.9 - 0.3 * y), 0, 1)[..., None], 3, -1),
        "caustics": np.clip(vary(1.0 + 0.8 * np.sin(20 * x) ** 2), 0, None) * water,
        "caustic_mask": water, "water_mask": water, "solid_mask": solid,
        "shadows": shadows, "position": np.stack([x, vary(0 * x), y], -1),
        "normal": normal,
    }


def write_render_dir(path, buffers: dict[str, np.ndarray], renderer: str = "realtime",
                     total_ms: float = 12.5) -> None:
    path.mkdir(parents=True, exist_ok=True)
    for stem, image in buffers.items():
        write_exr(path / f"{stem}.exr", image.astype(np.float32))
    write_png(path / "final.png", buffers["final"])
    h, w = buffers["final"].shape[:2]
    meta = {"renderer": renderer, "scene": "synthetic", "size": [w, h], "settings": {},
            "timings": {}, "total_ms": total_ms}
    if renderer == "realtime":  # a warm median and a cold first frame ten times slower
        meta.update(warm_ms=total_ms, cold_ms=10.0 * total_ms)
    write_json(path / "meta.json", meta)


def fill_cache(plan, cache_dir):
    """Write a known render directory at every render's cache key."""
    for key, spec in plan.renders.items():
        if spec["renderer"] == "reference":
            seed = spec["options"]["seed"]
            buffers = synthetic_buffers(noise=0.002 * seed, seed=seed)
        else:
            buffers = synthetic_buffers(offset=0.05, noise=0.01, seed=int(key[:6], 16))
        total_ms = 2000.0 if spec["renderer"] == "reference" else 12.5
        write_render_dir(render_dir(cache_dir, spec), buffers, spec["renderer"], total_ms)
