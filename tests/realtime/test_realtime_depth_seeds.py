"""The report's depth-buffer techniques, read literally, and the variants in metres.

Refraction: seed offset = strength (1 - z^p) grad W, z the water's raw [0, 1] depth-buffer
value; water_depth offset = depth_strength depth_m^power grad W. Murk: seed d = scale
(z_behind^q - z_water^q); linear_depth d = (depth difference / murk_depth)^power. The variant
functions are checked against these closed forms directly; the rendered murk against the same
formulas on the still pool's known geometry, at camera distances where the seed's murk per
metre of water fades (the report's failure) and linear_depth's does not.
"""

from __future__ import annotations

import numpy as np
import pytest

from scene import load_scene
from scene.geometry import solid_meshes
from scene.loading import with_overrides
from tests.realtime.glsl_probe import transform
from tests.realtime.straight_rays import receivers

pytestmark = pytest.mark.gl

CALM = {f"water.waves.{i}.amplitude": 0.0 for i in range(3)}
PROBE = """#version 450 core
#include "lib/optics.glsl"
uniform float water_ior;
#include <variant:refraction>
#include <variant:absorption>
in vec2 in_uv;
in vec2 in_gradient;
in vec2 in_raw;
in vec2 in_metres;
out vec2 out_uv;
out vec3 out_transmittance;
void main() {
    vec3 n = vec3(0.0, 1.0, 0.0);
    out_uv = refraction_uv(in_uv, in_gradient, in_raw, in_metres.x, in_metres.y, vec3(0.0), n, n);
    out_transmittance = water_transmittance(in_raw, in_metres.x, in_metres.y, vec3(0.0), n,
                                            n);
}
"""


def probe(ctx, variants: dict, uniforms: dict, inputs: np.ndarray):
    """(uv, transmittance) of the chosen variants at rows (uv, gradient, raw depths, metres)."""
    data = transform(ctx, PROBE, variants, uniforms, inputs, "2f 2f 2f 2f",
                     ("in_uv", "in_gradient", "in_raw", "in_metres"),
                     ("out_uv", "out_transmittance"), floats=5, skip_errors=True)
    return data[:, :2], data[:, 2:]


def random_inputs(rng, count=2000):
    uv = rng.uniform(0.0, 1.0, (count, 2))
    gradient = rng.normal(0.0, 0.2, (count, 2))
    # Perspective depth values of a 0.01 m near plane: water at 1-40 m, the bottom behind it.
    near, far = 0.01, 60.0
    e_water = rng.uniform(1.0, 40.0, count)
    e_behind = e_water + rng.uniform(0.0, 8.0, count)
    raw = np.stack([(1 / near - 1 / e) / (1 / near - 1 / far) for e in (e_water, e_behind)], -1)
    metres = np.stack([e_behind - e_water, 1.3 * (e_behind - e_water)], -1)
    # As the GPU reads them: the closed forms below take the same float32 values.
    return np.hstack([uv, gradient, raw, metres]).astype(np.float32).astype(np.float64)


def test_refraction_variants_compute_their_formula(gl):
    from realtime.gpu_scene import scene_uniforms

    rng = np.random.default_rng(5)
    x = random_inputs(rng)
    uv, gradient, raw, depth = x[:, :2], x[:, 2:4], x[:, 4:6], x[:, 6]
    scene = with_overrides(load_scene("pool"), {"realtime.refraction_strength": 0.3,
                                                "realtime.refraction_depth_strength": 0.05,
                                                "realtime.refraction_depth_power": 1.5})
    rt = scene.realtime
    uniforms = scene_uniforms(scene, sorted(scene.materials))
    seed, _ = probe(gl, {"refraction": "seed", "absorption": "seed"}, uniforms, x)
    falloff = 1.0 - raw[:, :1] ** rt.refraction_z_power
    assert np.max(np.abs(seed - (uv - rt.refraction_strength * falloff * gradient))) < 2e-4
    # The factor weakens with the camera distance: 1 close by, small far away.
    assert falloff[x[:, 4] < raw[:, 0].min() + 1e-4].min() > 0.9
    by_distance = np.argsort(raw[:, 0])
    assert falloff[by_distance[-100:]].max() < 0.5 * falloff[by_distance[:100]].min()
    deep, _ = probe(gl, {"refraction": "water_depth", "absorption": "seed"}, uniforms, x)
    scale = rt.refraction_depth_strength * depth[:, None] ** rt.refraction_depth_power
    assert np.max(np.abs(deep - (uv - scale * gradient))) < 2e-4


def test_absorption_variants_compute_their_formula(gl):
    from realtime.gpu_scene import scene_uniforms

    rng = np.random.default_rng(6)
    x = random_inputs(rng)
    raw, depth, path = x[:, 4:6], x[:, 6], x[:, 7]
    scene = with_overrides(load_scene("pool"), {"realtime.murk_z_scale": 6.0,
                                                "realtime.murk_power": 0.7})
    rt = scene.realtime
    uniforms = scene_uniforms(scene, sorted(scene.materials))
    results = {name: probe(gl, {"refraction": "seed", "absorption": name}, uniforms, x)[1]
               for name in ("seed", "linear_depth", "beer_lambert")}
    q = rt.murk_z_power
    d_seed = np.clip(rt.murk_z_scale * (raw[:, 1] ** q - raw[:, 0] ** q), 0.0, 1.0)
    d_linear = np.clip(depth / rt.murk_depth, 0.0, 1.0) ** rt.murk_power
    assert np.max(np.abs(results["seed"] - (1.0 - d_seed)[:, None])) < 3e-3
    assert np.max(np.abs(results["linear_depth"] - (1.0 - d_linear)[:, None])) < 1e-4
    want = np.exp(-np.asarray(scene.water.absorption) * path[:, None])
    assert np.max(np.abs(results["beer_lambert"] - want)) < 1e-4
    assert 0.1 < np.mean(d_seed) < 0.9 and np.std(d_seed) > 0.1  # not saturated either way


def raw_depth(scene, size, points):
    """The [0, 1] depth-buffer values the pipeline's camera gives ``points`` (..., 3)."""
    from realtime.pipeline import frame_matrices

    solids = np.concatenate([mesh.positions for mesh in solid_meshes(scene)])
    view_proj = frame_matrices(scene, size, solids)["camera_view_proj"]
    clip = np.concatenate([points, np.ones(points.shape[:-1] + (1,))], -1) @ view_proj.T
    return 0.5 * clip[..., 2] / clip[..., 3] + 0.5


@pytest.fixture(scope="module")
def distances(gl):
    """Still pool, camera 3, 7.5 and 15 m from the pool's centre along z: for each, the
    rendered murk of both variants and the water depth along the camera axis behind each
    clear water pixel."""
    from realtime.render import render_buffers

    result = {}
    for z in (3.0, 7.5, 15.0):
        scene = with_overrides(load_scene("pool"), {**CALM, "camera.position.2": z,
                                                    "realtime.murk_power": 1.0,
                                                    "realtime.murk_depth": 40.0})
        seed, _ = render_buffers(scene, size=(64, 64))
        linear, _ = render_buffers(scene, size=(64, 64), variants={"absorption": "linear_depth"})
        p = seed["position"].astype(np.float64)
        hit, _, _, clear = receivers(scene, p)
        mask = clear & (seed["water_mask"] > 0.5)
        eye = np.asarray(scene.camera.position)
        forward = np.asarray(scene.camera.target) - eye
        forward /= np.linalg.norm(forward)
        raw = np.stack([raw_depth(scene, (64, 64), p[mask]), raw_depth(scene, (64, 64),
                                                                         hit[mask])], -1)
        result[z] = {"scene": scene, "seed": 1.0 - seed["absorption"][mask, 0],
                     "linear": 1.0 - linear["absorption"][mask, 0], "raw": raw,
                     "depth": (hit[mask] - p[mask]) @ forward}
    return result


def test_rendered_murks_follow_their_formulas_at_every_distance(distances):
    for z, r in distances.items():
        rt = r["scene"].realtime
        assert len(r["depth"]) > 150, z
        q = rt.murk_z_power
        want = np.clip(rt.murk_z_scale * (r["raw"][:, 1] ** q - r["raw"][:, 0] ** q), 0, 1)
        assert np.max(np.abs(r["seed"] - want)) < 5e-3, z
        assert np.max(np.abs(r["linear"] - r["depth"] / rt.murk_depth)) < 2e-3, z


def test_seed_murk_per_metre_fades_with_distance_and_linear_depth_does_not(distances):
    # The same metre of water gives the seed ever less murk as the camera moves away (the two
    # raw depths crowd towards 1): the report's failure. linear_depth's murk per metre is the
    # same at every distance.
    per_metre = {z: (np.median(r["seed"] / r["depth"]), np.median(r["linear"] / r["depth"]))
                 for z, r in distances.items()}
    assert per_metre[15.0][0] < 0.5 * per_metre[7.5][0]
    assert per_metre[15.0][0] < 0.5 * per_metre[3.0][0]
    linear = [value[1] for value in per_metre.values()]
    assert np.ptp(linear) < 0.01 * np.mean(linear)
