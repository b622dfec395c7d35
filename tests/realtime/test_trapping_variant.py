"""The ``enclosure`` trapping variant shades receivers under water with the trapped light that
``realtime/trapping.py`` solves: the GLSL lookup is held to the numpy model, and ``seed`` adds
nothing."""

from __future__ import annotations

import numpy as np
import pytest

from realtime.trapping import trapped_light
from scene import load_scene
from tests.calm_water import render_variants

pytestmark = pytest.mark.gl

SIZE = 48


@pytest.fixture(scope="module")
def calm(gl):
    return render_variants("trapping", ("seed", "enclosure"), SIZE)


def _floor_points(scene, buffers):
    """Where the straight camera ray of each pixel meets the floor (still water: the
    refraction texture is read at the pixel itself)."""
    eye = np.asarray(scene.camera.position, np.float64)
    water = buffers["position"].astype(np.float64)
    t = (scene.pool.floor - eye[1]) / (water[..., 1] - eye[1])
    return eye + (water - eye) * t[..., None]


def _bilinear(values, half, x, z):
    rows, cols = values.shape[:2]
    u = np.clip((x + half[0]) / (2 * half[0]) * cols - 0.5, 0.0, cols - 1.0)
    v = np.clip((z + half[1]) / (2 * half[1]) * rows - 0.5, 0.0, rows - 1.0)
    i0, j0 = np.minimum(v.astype(int), rows - 2), np.minimum(u.astype(int), cols - 2)
    fv, fu = (v - i0)[..., None], (u - j0)[..., None]
    return ((1 - fv) * ((1 - fu) * values[i0, j0] + fu * values[i0, j0 + 1])
            + fv * ((1 - fu) * values[i0 + 1, j0] + fu * values[i0 + 1, j0 + 1]))


def test_enclosure_adds_the_models_trapped_light(calm):
    scene, rendered = calm
    seed, enclosure = rendered["seed"], rendered["enclosure"]
    light = trapped_light(scene)
    floor = _floor_points(scene, seed)
    centre = (seed["water_mask"] > 0.5) & (np.abs(floor[..., 0]) < 1.0) & (
        np.abs(floor[..., 2]) < 1.0)
    assert centre.sum() > 100
    e_sun, l_sky = np.asarray(scene.sun.irradiance), np.asarray(scene.sky.radiance)
    # the seed's floor: albedo / pi (E_sun E/E_sun + pi L_sky); the enclosure's replaces the
    # ambient pi L_sky by the model's indirect irradiance at the floor point
    sun = e_sun * seed["caustics"][centre][:, None]
    indirect = _bilinear(light.floor_indirect, light.half_extent, floor[centre][:, 0],
                         floor[centre][:, 2])
    want = (sun + indirect) / (sun + np.pi * l_sky)
    got = enclosure["refraction"][centre] / seed["refraction"][centre]
    assert np.max(np.abs(got / want - 1.0)) < 0.01
    assert np.median(got) > 1.15  # the trapped light is really there: 1.2x the first hit


def test_seed_adds_nothing_and_only_receivers_under_water_change(gl, rendered):
    # seed is what the pipeline renders when the variant is not named, bit for bit
    named, _ = rendered("pool", 64, variants={"trapping": "seed"})
    default, _ = rendered("pool", 64)
    for stem in default:
        assert np.array_equal(named[stem], default[stem]), stem
    # the deck and everything else seen straight in the air above the still level keep their
    # radiance (a wave's trough bares the walls a little below it, which the shading, like the
    # caustics', counts as under water)
    enclosure, _ = rendered("pool", 64, variants={"trapping": "enclosure"})
    dry = ((default["water_mask"] < 0.5) & (default["solid_mask"] > 0.5)
           & (default["position"][..., 1] > load_scene("pool").water.level))
    assert dry.sum() > 200
    assert np.array_equal(default["final"][dry], enclosure["final"][dry])
    wet = default["water_mask"] > 0.5
    assert np.median(enclosure["refraction"][wet] / np.maximum(default["refraction"][wet],
                                                                1e-6)) > 1.05


def test_enclosure_renders_are_deterministic(gl):
    from realtime.render import render_buffers

    scene = load_scene("pool")
    first, _ = render_buffers(scene, size=(40, 40), variants={"trapping": "enclosure"},
                              warm_frames=1)
    second, _ = render_buffers(scene, size=(40, 40), variants={"trapping": "enclosure"},
                               warm_frames=1)
    for stem in first:
        assert np.array_equal(first[stem], second[stem]), stem


PROBE = """#version 450 core
#include "lib/patterns.glsl"
#include "lib/lighting.glsl"
uniform vec2 pool_half;
#include <variant:trapping>
in vec3 in_p;
in vec3 in_n;
out vec3 out_indirect;
uniform int material;
void main() {
    // what the shading adds, plus the ambient term it replaces: the lookup itself
    out_indirect = underwater_indirect(material, in_p, in_n)
                 + PI * mat_phong[material].z * sky_radiance;
}
"""


@pytest.mark.parametrize("name", ["pond", "pool"])
def test_the_lookup_reads_every_block_where_the_model_put_it(gl, name):
    # at every patch centre of the floor and of the four walls the shader's lookup (texel
    # centres: no interpolation) returns that patch's indirect irradiance
    import dataclasses

    from realtime.gpu_scene import scene_uniforms
    from realtime.passes.trapped_light import trapped_light_atlas
    from realtime.trapping import _patches, patch_size_for
    from tests.realtime.glsl_probe import transform

    scene = load_scene(name)
    if name == "pond":  # a pool that is not square
        scene = dataclasses.replace(scene, pool=dataclasses.replace(scene.pool,
                                                                    size=(5.0, 11.0)))
    light = trapped_light(scene)
    patches = _patches(scene, patch_size_for(scene))
    want = np.concatenate([light.floor_indirect.reshape(-1, 3)]
                          + [w.reshape(-1, 3) for w in light.walls_indirect])
    atlas, table = trapped_light_atlas(light)
    texture = gl.texture((atlas.shape[1], atlas.shape[0]), 3, atlas.tobytes(), dtype="f4")
    texture.use(location=0)
    names = sorted(scene.materials)
    uniforms = {**scene_uniforms(scene, names), "trapped_block": table, "trapped_light": 0,
                "trapped_heights": (light.floor, light.level),
                "material": names.index(scene.pool.floor_material)}
    inputs = np.concatenate([patches.centre, patches.normal], axis=1)
    try:
        got = transform(gl, PROBE, {"trapping": "enclosure"}, uniforms, inputs, "3f 3f",
                        ("in_p", "in_n"), ("out_indirect",), floats=3)
    finally:
        texture.release()
    np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-6)
    assert np.ptp(want[:, 0]) > 0.01 * want[:, 0].max()  # the blocks really differ
