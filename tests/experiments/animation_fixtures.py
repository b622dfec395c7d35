"""Helpers of the animation tests: a tiny animated study and render directories whose temporal
error is known.

Every buffer is ``study_fixtures.synthetic_buffers`` shifted by a uniform offset that depends
on the frame: the reference by ``reference_offset(t)`` (the water "moves"), with seeded noise
of ``REFERENCE_NOISE``; the real-time ``seed`` render by the same motion plus a bias of 0.05
plus ``FLICKER`` x (-1)^i, which flips from frame to frame, and the ``schlick`` render by the
motion plus the bias alone. The seed's true temporal error is then 2 x ``FLICKER`` in every
element (the difference of consecutive frames' alternating offsets), the schlick's 0. The
seed's flicker scales as ``BASE_MAP`` / ``realtime.caustic_map_size`` (1 at the pool's own
size), as a caustic map of coarser texels would crawl more, so that an animated sweep of the
map size has a known answer.
"""

from __future__ import annotations

import math

from experiments.runs.cache import render_dir
from scene.loading import load_scene
from tests.experiments.study_fixtures import STUDY, synthetic_buffers, write_render_dir

FPS = 8.0
FLICKER = 0.01
REFERENCE_NOISE = 0.002
BIAS = 0.05
BASE_MAP = load_scene("pool").realtime.caustic_map_size
ANIMATED = {**STUDY, "effects": ["fresnel", "caustics"], "seeds": [0, 1, 2],
            "variants": {"fresnel": ["seed", "schlick"]}, "sweeps": [],
            "animation": {"seconds": 0.5, "fps": FPS, "effects": ["fresnel"]}}


def reference_offset(time: float) -> float:
    return 0.03 * math.sin(2.0 * math.pi * time)


def frame_sign(time: float) -> float:
    """(-1)^i of the frame at ``time`` (the pool's frames start at its own time, 1 s)."""
    return -1.0 if round(time * FPS) % 2 else 1.0


def animated_buffers(spec: dict):
    time = spec["scene"]["water"]["time"]
    if spec["renderer"] == "reference":
        seed = spec["options"]["seed"]
        return synthetic_buffers(offset=reference_offset(time), noise=REFERENCE_NOISE,
                                 seed=seed)
    flickers = spec["options"]["variants"].get("fresnel") == "seed"
    amplitude = FLICKER * BASE_MAP / spec["scene"]["realtime"]["caustic_map_size"]
    offset = reference_offset(time) + BIAS + (amplitude * frame_sign(time) if flickers else 0.0)
    return synthetic_buffers(offset=offset)


def fill_animated_cache(plan, cache_dir) -> None:
    """Write the known render directory of every render of ``plan``."""
    for spec in plan.renders.values():
        total_ms = 2000.0 if spec["renderer"] == "reference" else 12.5
        write_render_dir(render_dir(cache_dir, spec), animated_buffers(spec), spec["renderer"],
                         total_ms)
