"""A receiver lit in one photon half only: its emitter's texture is all zero in the other half,
and the view must stay finite where a path meets it.

The reference renders the view in two halves, each with its own light-traced emission swapped
into one hybrid scene, so a part lit in either half has an area emitter in both. Mitsuba gives
an emitter whose bitmap is all zero no sampling density (texel value / texture sum = 0 / 0):
``pdf_emitter_direction`` of a hit on it is NaN. The smallest case is one vertex of
``WaterPathIntegrator``: a path leaves a diffuse floor (which sampled an emitter, so the next
hit is weighted by multiple importance sampling) and meets a wall whose emission texture is
all zero. The pool with a pier post (``tests/pier_post.py``) makes that case in a full render.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from tests.pier_post import pier_post_scene

pytestmark = pytest.mark.mitsuba


def quad(mi, name: str, corners, normal, props):
    """Two triangles over the four ``corners`` (in order round the quad), uvs on the unit
    square, the vertex normals ``normal``."""
    from reference.mitsuba_scene import make_mesh

    positions = np.asarray(corners, np.float64)
    normals = np.tile(np.asarray(normal, np.float64), (4, 1))
    uvs = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    return make_mesh(mi, name, positions, normals, uvs, faces, props)


def floor_and_wall(wall_radiance: float):
    """A diffuse floor (y = 0, |x|, |z| <= 1), a diffuse wall at x = 1 facing it whose area
    emitter has a 4 x 4 bitmap of ``wall_radiance`` (the reference's emission texture), and a
    small water quad out of the way; returns (scene, water shape)."""
    from reference.backend import activate

    mi = activate()
    from reference.mitsuba_scene import bitmap

    def diffuse(emitter=None):
        props = mi.Properties()
        props["bsdf"] = mi.load_dict({"type": "diffuse"})
        if emitter is not None:
            props["emitter"] = mi.load_dict(emitter)
        return props

    texture = np.full((4, 4, 3), wall_radiance)
    floor = quad(mi, "floor", [[-1, 0, -1], [-1, 0, 1], [1, 0, 1], [1, 0, -1]], [0, 1, 0],
                 diffuse())
    wall = quad(mi, "wall", [[1, 0, -1], [1, 0, 1], [1, 2, 1], [1, 2, -1]], [-1, 0, 0],
                diffuse({"type": "area", "radiance": bitmap(mi, texture, "bilinear")}))
    water = quad(mi, "water", [[-9, 5, -9], [-9, 5, -8], [-8, 5, -8], [-8, 5, -9]], [0, 1, 0],
                 diffuse())
    scene = mi.load_dict({"type": "scene", "floor": floor, "wall": wall, "water": water})
    return scene, water


@pytest.mark.parametrize("wall_radiance", [0.0, 0.7])
def test_a_vertex_on_an_emitter_with_an_all_zero_texture_is_finite(wall_radiance):
    from reference.backend import activate

    mi = activate()
    import drjit as dr

    from reference.water_path import WaterPathIntegrator
    from scene.model import Water

    scene, water = floor_and_wall(wall_radiance)
    integrator = WaterPathIntegrator(water, Water(), max_depth=8)
    floor_hit = scene.ray_intersect(mi.Ray3f(mi.Point3f(0.0, 1.0, 0.0),
                                             mi.Vector3f(0.0, -1.0, 0.0)))
    d = mi.Vector3f(1.0, 1.0, 0.0) / math.sqrt(2.0)  # from the floor's centre to the wall's
    ray = floor_hit.spawn_ray(d)
    wall_hit = scene.ray_intersect(ray)
    assert bool(wall_hit.is_valid()[0]) and abs(float(wall_hit.p.x[0]) - 1.0) < 1e-5
    ds = mi.DirectionSample3f(scene, si=wall_hit, ref=floor_hit)
    em_pdf = float(scene.pdf_emitter_direction(floor_hit, ds)[0])
    # where the non-finite value is born: the density of an emitter that emits nothing
    assert math.isnan(em_pdf) == (wall_radiance == 0.0)

    bsdf_pdf = (1.0 / math.sqrt(2.0)) / math.pi  # the floor's cosine-weighted sample of d
    path = (mi.Color3f(0.0), mi.Color3f(1.0), mi.UInt32(1), floor_hit, mi.Float(bsdf_pdf),
            mi.Bool(False), mi.Bool(False), mi.Ray3f(ray), mi.Bool(True))
    sampler = mi.load_dict({"type": "independent"})
    sampler.seed(3, 1)
    radiance = integrator._vertex(scene, sampler, wall_hit, path, "sample")[0]
    dr.eval(radiance)
    value = np.array([float(c[0]) for c in (radiance.x, radiance.y, radiance.z)])
    assert np.isfinite(value).all()
    # what the wall emits towards the floor, weighted against its own emitter sampling (the
    # wall's own emitter sample at this vertex is turned away from it: no more light)
    expected = 0.0 if wall_radiance == 0.0 else wall_radiance * bsdf_pdf / (bsdf_pdf + em_pdf)
    np.testing.assert_allclose(value, expected, rtol=1e-5)


def test_paths_off_a_floor_beside_an_unlit_emitter_are_finite():
    from reference.backend import activate

    mi = activate()
    import drjit as dr

    from reference.water_path import WaterPathIntegrator
    from scene.model import Water

    scene, water = floor_and_wall(0.0)
    integrator = WaterPathIntegrator(water, Water(), max_depth=8)
    n = 4096
    sampler = mi.load_dict({"type": "independent"})
    sampler.seed(11, n)
    xz = sampler.next_2d() * 1.8 - 0.9
    rays = mi.Ray3f(mi.Point3f(xz.x, 1.5, xz.y), mi.Vector3f(0.0, -1.0, 0.0))
    radiance = integrator.radiance(scene, sampler, rays, False)
    dr.eval(radiance)
    values = np.stack([np.asarray(c, np.float64) for c in (radiance.x, radiance.y, radiance.z)])
    assert np.isfinite(values).all()
    assert (values == 0.0).all()  # the only emitter emits nothing


@pytest.mark.slow
def test_the_pool_with_a_pier_post_renders_finite(tmp_path):
    from reference import render_reference
    from reference.quality import preset

    quality = dataclasses.replace(preset("preview"), photons=1 << 21, water_resolution=128,
                                  albedo_texels_per_metre=16.0)
    meta = render_reference(pier_post_scene(), tmp_path, size=(32, 32), quality=quality)
    assert meta["non_finite_samples_dropped"] == 0
    assert (tmp_path / "final.exr").exists()
