"""Shared meshes: consistent winding, unit normals, texture coordinates in metres, patterns."""

import numpy as np
import pytest

from scene import load_scene
from scene.geometry import solid_meshes, water_mesh
from scene.model import Material, Pattern
from scene.patterns import albedo_at, pattern_mask
from scene.waves import surface_height


@pytest.mark.parametrize("name", ["pool", "pond", "ocean"])
def test_meshes_face_their_normals(name):
    scene = load_scene(name)
    meshes = solid_meshes(scene) + [water_mesh(scene.water, scene.pool, 32)]
    for mesh in meshes:
        assert mesh.faces.min() >= 0 and mesh.faces.max() < len(mesh.positions)
        np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-12)
        p = mesh.positions[mesh.faces]
        cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        keep = np.linalg.norm(cross, axis=1) > 1e-12
        facing = np.sum(cross[keep] * mesh.normals[mesh.faces].mean(1)[keep], axis=1)
        assert np.all(facing > 0), mesh.name


def test_water_mesh_lies_on_the_wave_model():
    scene = load_scene("pool")
    mesh = water_mesh(scene.water, scene.pool, 40)
    x, y, z = mesh.positions.T
    np.testing.assert_allclose(y, surface_height(scene.water, x, z))
    assert x.min() == -scene.pool.size[0] / 2 and z.max() == scene.pool.size[1] / 2
    np.testing.assert_array_equal(mesh.uvs, mesh.positions[:, [0, 2]])


def test_pool_floor_uvs_are_metres():
    floor = solid_meshes(load_scene("pool"))[0]
    extent = floor.uvs.max(0) - floor.uvs.min(0)
    np.testing.assert_allclose(extent, [8.0, 8.0])


def test_tile_pattern_has_grout_on_tile_boundaries():
    material = Material(albedo=(0.2, 0.4, 0.6),
                        pattern=Pattern(kind="tiles", tile_size=0.5, grout_width=0.04,
                                        second_albedo=(0.9, 0.9, 0.9)))
    assert pattern_mask(material, 0.25, 0.25) == 0.0  # tile centre
    assert pattern_mask(material, 0.5, 0.25) == 1.0  # on a boundary
    assert pattern_mask(material, 0.519, 0.25) == 1.0 and pattern_mask(material, 0.521, 0.3) == 0
    u = np.linspace(0, 5, 5001)
    assert pattern_mask(material, u, 0.25).mean() == pytest.approx(0.04 / 0.5, abs=0.002)
    np.testing.assert_allclose(albedo_at(material, 0.25, 0.25), [0.2, 0.4, 0.6])


def test_checker_alternates():
    material = Material(pattern=Pattern(kind="checker", tile_size=1.0))
    assert pattern_mask(material, 0.5, 0.5) == 0 and pattern_mask(material, 1.5, 0.5) == 1
    assert pattern_mask(material, -0.5, 0.5) == 1
