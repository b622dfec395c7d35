"""Shared meshes: consistent winding, unit normals, texture coordinates in metres, patterns."""

import numpy as np
import pytest

from scene import load_scene
from scene.geometry import pool_extent, pool_meshes, solid_meshes, water_mesh
from scene.model import Material, Pattern
from scene.patterns import albedo_at, filtered_pattern_mask, pattern_mask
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


SCENES = ["flat", "pond", "pool", "ocean"]


def _welded_triangles(meshes):
    """Every triangle of ``meshes`` as vertex ids shared by coincident positions."""
    positions = np.concatenate([m.positions for m in meshes])
    offsets = np.cumsum([0] + [len(m.positions) for m in meshes[:-1]])
    faces = np.concatenate([m.faces + o for m, o in zip(meshes, offsets, strict=True)])
    welded, ids = np.unique(np.round(positions, 9), axis=0, return_inverse=True)
    return welded, ids.ravel()[faces]


def _inside_block(pool, p):
    """Closed form of the pool's solid: the ground block minus the cavity."""
    ox, oz, bottom = pool_extent(pool)
    hx, hz = pool.size[0] / 2, pool.size[1] / 2
    x, y, z = p.T
    block = (np.abs(x) < ox) & (np.abs(z) < oz) & (y > bottom) & (y < pool.rim)
    cavity = (np.abs(x) < hx) & (np.abs(z) < hz) & (y > pool.floor)
    return block & ~cavity


@pytest.mark.parametrize("name", SCENES)
def test_pool_is_a_closed_solid(name):
    pool = load_scene(name).pool
    meshes = pool_meshes(pool)
    positions, faces = _welded_triangles(meshes)
    # each directed edge once and its reverse once: closed, and consistently wound
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    directed, count = np.unique(edges, axis=0, return_counts=True)
    assert np.all(count == 1)
    reverse = {tuple(e) for e in directed[:, ::-1]}
    assert reverse == {tuple(e) for e in directed}
    # divergence theorem: the enclosed volume is the block's minus the cavity's
    p = positions[faces]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    volume = np.sum(np.einsum("ij,ij->i", p[:, 0], cross)) / 6.0
    ox, oz, bottom = pool_extent(pool)
    block = 4 * ox * oz * (pool.rim - bottom)
    cavity = pool.size[0] * pool.size[1] * (pool.rim - pool.floor)
    assert volume == pytest.approx(block - cavity, rel=1e-9)
    np.testing.assert_allclose(cross.sum(0), 0.0, atol=1e-9 * np.abs(cross).sum())
    assert ox - pool.size[0] / 2 == pytest.approx(max(pool.deck_width, pool.wall_thickness))


@pytest.mark.parametrize("name", SCENES)
def test_pool_normals_point_out_of_the_solid(name):
    pool = load_scene(name).pool
    for mesh in pool_meshes(pool):
        p = mesh.positions[mesh.faces]
        centre, normal = p.mean(1), mesh.normals[mesh.faces].mean(1)
        assert not _inside_block(pool, centre + 1e-3 * normal).any(), mesh.name
        assert _inside_block(pool, centre - 1e-3 * normal).all(), mesh.name


def test_pool_keeps_todays_part_names_and_metre_uvs():
    scene = load_scene("ocean")
    names = [m.name for m in pool_meshes(scene.pool)]
    assert names[:9] == ["floor", "wall_west", "wall_east", "wall_north", "wall_south",
                         "deck_west", "deck_east", "deck_north", "deck_south"]
    deck = {m.name: m for m in pool_meshes(scene.pool)}["deck_north"]
    np.testing.assert_allclose(deck.uvs.max(0), [80.0, scene.pool.wall_thickness])


def _hits(origins, direction, triangles):
    """(n,) whether each ray origin + t direction, t > 0, meets any of the (m, 3, 3) triangles."""
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    e1, e2 = b - a, c - a
    h = np.cross(direction, e2)
    det = np.einsum("ij,ij->i", e1, h)
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = origins[:, None, :] - a[None]
    u = np.einsum("nmj,mj->nm", s, h) * inv
    q = np.cross(s, e1[None])
    v = (q @ direction) * inv
    t = np.einsum("nmj,mj->nm", q, e2) * inv
    return np.any(ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-6), axis=1)


@pytest.mark.parametrize("culling", ["back", "front"])
def test_ocean_floor_keeps_its_occluder_under_either_culling(culling):
    """The sun is low over the north wall: a shadow map drawn with either culling (seen from
    the sun, back faces turn away from it) must still hold a face between it and the floor."""
    scene = load_scene("ocean")
    pool, sun = scene.pool, np.asarray(scene.sun.direction)
    hx, hz = pool.size[0] / 2, pool.size[1] / 2
    xs, zs = np.meshgrid(np.linspace(-0.9 * hx, 0.9 * hx, 7), np.linspace(-hz, hz, 41)[1:-1])
    floor = np.stack([xs.ravel(), np.full(xs.size, pool.floor), zs.ravel()], -1)
    # a floor point is in the wall's shadow when its ray to the sun leaves the cavity below
    # the rim: here, across the north wall
    rise = (pool.rim - pool.floor) / sun[1]
    shadowed = floor[floor[:, 2] + rise * sun[2] < -hz]
    assert len(shadowed) > 50
    triangles, facing = [], []
    for mesh in pool_meshes(pool):
        triangles.append(mesh.positions[mesh.faces])
        facing.append(mesh.normals[mesh.faces].mean(1) @ sun > 0)
    triangles, facing = np.concatenate(triangles), np.concatenate(facing)
    kept = facing if culling == "back" else ~facing
    assert _hits(shadowed + 1e-4 * np.array([0, 1, 0]), sun, triangles[kept]).all()


@pytest.mark.parametrize("kind", ["tiles", "checker"])
def test_filtered_pattern_is_the_box_average_of_the_pattern(kind):
    material = Material(albedo=(0.6, 0.6, 0.6),
                        pattern=Pattern(kind=kind, tile_size=0.5, grout_width=0.03,
                                        second_albedo=(0.2, 0.2, 0.2)))
    rng = np.random.default_rng(4)
    u, v = rng.uniform(-3.0, 3.0, (2, 40))
    wu, wv = rng.uniform(0.01, 0.8, (2, 40))
    got = filtered_pattern_mask(material, u, v, wu, wv)
    n = 600  # midpoint rule over the box: error about 1 / n of a pulse edge
    t = (np.arange(n) + 0.5) / n - 0.5
    brute = [pattern_mask(material, u[i] + t[:, None] * wu[i], v[i] + t[None, :] * wv[i]).mean()
             for i in range(len(u))]
    np.testing.assert_allclose(got, brute, atol=3e-3)
    # a footprint of whole periods sees the area fraction; a vanishing one the point value
    whole = filtered_pattern_mask(material, u, v, 4 * 0.5 * np.ones(40), 6 * 0.5 * np.ones(40))
    area = 0.5 if kind == "checker" else 1.0 - (1.0 - 0.03 / 0.5) ** 2
    np.testing.assert_allclose(whole, area, atol=1e-9)
    np.testing.assert_array_equal(filtered_pattern_mask(material, u, v, 0.0, 0.0),
                                  pattern_mask(material, u, v))
