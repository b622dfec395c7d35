"""The GLSL twins of scene/waves.py and scene/patterns.py equal numpy, evaluated at random
points by transform feedback; and the water surface both geometry paths draw lies on the
numpy surface."""

from __future__ import annotations

import numpy as np
import pytest

from scene import Material, Pattern, Water, Wave, load_scene
from scene.patterns import filtered_pattern_mask, pattern_mask
from scene.waves import surface_height, surface_normal
from tests.realtime.glsl_probe import transform

pytestmark = pytest.mark.gl

PROBE = """#version 450 core
#include "lib/waves.glsl"
#include "lib/patterns.glsl"
in vec2 in_xz;
out float out_height;
out vec3 out_normal;
out float out_pattern;
uniform int material;
void main() {
    out_height = water_level + wave_height(in_xz);
    out_normal = wave_normal(in_xz);
    out_pattern = pattern_mask(material, in_xz);
}
"""


def probe(ctx, scene_like_uniforms: dict, xz: np.ndarray, material: int = 0,
          constants: dict | None = None):
    """Heights, normals and pattern masks evaluated by the GLSL library at points ``xz``."""
    data = transform(ctx, PROBE, {}, {**scene_like_uniforms, "material": material}, xz, "2f",
                     ("in_xz",), ("out_height", "out_normal", "out_pattern"), floats=5,
                     constants=constants)
    return data[:, 0], data[:, 1:4], data[:, 4]


def random_waters(rng, count):
    for _ in range(count):
        waves = []
        for _ in range(rng.integers(1, 6)):
            direction = rng.normal(size=2)
            waves.append(Wave(
                kind=str(rng.choice(["directional", "circular"])),
                amplitude=float(rng.uniform(0.0, 0.2)), wavelength=float(rng.uniform(0.3, 8.0)),
                speed=float(rng.uniform(-2.0, 3.0)), peak_power=float(rng.uniform(1.0, 4.0)),
                phase_speed=float(rng.uniform(0.0, 1.0)),
                phase_offset=float(rng.uniform(0.0, 6.0)),
                direction=tuple(direction / np.linalg.norm(direction)),
                center=tuple(rng.uniform(-3.0, 3.0, 2))))
        yield Water(level=float(rng.uniform(-0.5, 0.5)), time=float(rng.uniform(0.0, 10.0)),
                    waves=tuple(waves))


@pytest.mark.parametrize("count_from", ["uniform", "constant"])
def test_glsl_waves_equal_numpy(gl, count_from):
    # a pipeline's programs take the number of waves as a constant (realtime.pipeline)
    from realtime.gpu_scene import wave_uniforms

    rng = np.random.default_rng(7)
    waters = [load_scene(n).water for n in ("pool", "pond", "ocean")]
    waters += list(random_waters(rng, 12))
    worst_h, worst_angle = 0.0, 0.0
    for water in waters:
        xz = rng.uniform(-5.0, 5.0, (2000, 2))
        xz[0] = water.waves[0].center if water.waves else (0.0, 0.0)  # a circular centre
        constants = {"WAVE_COUNT": len(water.waves)} if count_from == "constant" else None
        heights, normals, _ = probe(gl, wave_uniforms(water), xz, constants=constants)
        want_h = surface_height(water, xz[:, 0], xz[:, 1])
        want_n = surface_normal(water, xz[:, 0], xz[:, 1])
        cos = np.clip(np.sum(normals * want_n, -1) / np.linalg.norm(normals, axis=-1), -1, 1)
        worst_h = max(worst_h, float(np.max(np.abs(heights - want_h))))
        worst_angle = max(worst_angle, float(np.max(np.arccos(cos))))
    assert worst_h < 1e-5, worst_h
    assert worst_angle < 1e-3, worst_angle


PATTERNED = {
    "a": Material(pattern=Pattern(kind="tiles", tile_size=0.25, grout_width=0.02)),
    "b": Material(pattern=Pattern(kind="checker", tile_size=0.4)),
    "c": Material(),
}


def pattern_uniforms() -> tuple[list[str], dict]:
    """The material table of ``PATTERNED`` as the shaders read it, and its order."""
    from types import SimpleNamespace

    from realtime.gpu_scene import material_uniforms

    names = sorted(PATTERNED)
    return names, material_uniforms(SimpleNamespace(materials=PATTERNED), names)


def test_glsl_patterns_equal_numpy(gl):
    materials = PATTERNED
    names, uniforms = pattern_uniforms()
    rng = np.random.default_rng(3)
    uv = rng.uniform(-4.0, 4.0, (4000, 2))
    for index, name in enumerate(names):
        _, _, mask = probe(gl, {**uniforms, "wave_count": 0}, uv, index)
        want = pattern_mask(materials[name], uv[:, 0], uv[:, 1])
        # Points within float rounding of a tile edge may fall either way.
        assert np.mean(mask != want) < 2e-3, name
    assert 0.05 < np.mean(mask == 1.0) or names[-1] == "c"


FILTER_PROBE = """#version 450 core
#include "lib/patterns.glsl"
in vec4 in_uv_width;
out float out_filtered;
uniform int material;
void main() {
    out_filtered = filtered_pattern_mask(material, in_uv_width.xy, in_uv_width.zw);
}
"""


def test_glsl_filtered_patterns_equal_numpy(gl):
    # the box average over a pixel's footprint, as the solids' shading applies it
    materials = PATTERNED
    names, uniforms = pattern_uniforms()
    rng = np.random.default_rng(5)
    points = np.concatenate([rng.uniform(-4.0, 4.0, (4000, 2)),
                             10.0 ** rng.uniform(-3.5, 0.0, (4000, 2))], axis=1)
    for index, name in enumerate(names):
        got = transform(gl, FILTER_PROBE, {}, {**uniforms, "material": index},
                        points, "4f", ("in_uv_width",), ("out_filtered",), floats=1)[:, 0]
        want = filtered_pattern_mask(materials[name], *points.T)
        # float32 antiderivatives of coordinates up to 4 / 0.25 = 16 periods, over widths
        # down to the point threshold: a few 1e-4 of a period, divided by the width
        wide = np.min(points[:, 2:] / (materials[name].pattern.tile_size
                                       if materials[name].pattern else 1.0), axis=1) > 0.01
        assert np.max(np.abs(got - want)[wide]) < 2e-3, name
        assert np.mean(np.abs(got - want) > 1e-2) < 2e-3, name


@pytest.mark.parametrize("geometry", ["grid", "tessellation"])
def test_drawn_surface_lies_on_the_wave_model(rendered, geometry):
    overrides = {"realtime.tessellation_level": 8, "realtime.patches": 32}
    buffers, meta = rendered("pool", 96, overrides=overrides, geometry=geometry)
    assert meta["geometry"] == geometry
    water = buffers["water_mask"] > 0.5
    assert water.mean() > 0.2
    p = buffers["position"][water].astype(np.float64)
    scene = load_scene("pool")
    error = np.abs(p[:, 1] - surface_height(scene.water, p[:, 0], p[:, 2]))
    # Linear interpolation between vertices 3 cm apart: well under a millimetre.
    assert np.median(error) < 1e-4, np.median(error)
    assert np.percentile(error, 99) < 5e-4, np.percentile(error, 99)
    n = buffers["normal"][water].astype(np.float64)
    want = surface_normal(scene.water, p[:, 0], p[:, 2])
    assert np.max(np.arccos(np.clip(np.sum(n * want, -1), -1, 1))) < 2e-3


def test_grid_and_tessellation_agree(rendered):
    overrides = {"realtime.tessellation_level": 8, "realtime.patches": 32}
    grid, _ = rendered("pool", 96, overrides=overrides, geometry="grid")
    tess, _ = rendered("pool", 96, overrides=overrides, geometry="tessellation")
    both = (grid["water_mask"] > 0.5) & (tess["water_mask"] > 0.5)
    assert both.mean() > 0.2
    dy = np.abs(grid["position"][both, 1] - tess["position"][both, 1])
    assert np.percentile(dy, 99) < 5e-4
    assert np.mean(grid["water_mask"] != tess["water_mask"]) < 0.01
